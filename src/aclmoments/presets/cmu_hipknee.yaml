# Skeleton preset: CMU motion-capture database, BVH conversion with the names
# LeftHip/LeftKnee/LeftAnkle/LeftToe, lowerback/Chest/Chest2/lowerneck/Neck/Head,
# LeftCollar/LeftShoulder/LeftElbow/LeftWrist. Rest pose: facing +Z, Y up, arms hanging.
# Variants: a single chest joint (lowerback/Chest), LowerBack for lowerback, hands ending in
# LFingers, lhand, LeftFingers or the wrist's end site, toes LeftToe, LeftToeBase or none. A
# landmark none of the candidates finds is estimated (see pose.estimate_landmark).
name: cmu_hipknee
description: CMU mocap BVH, name set LeftHip/LeftKnee/LeftAnkle/lowerback/Chest/Chest2
forward_axis: +z
joints:
  lumbar: [lowerback, LowerBack]
  thoracic: [Chest2, Chest]
  neck: [Neck, lowerneck]
  left_hip: LeftHip
  left_knee: LeftKnee
  left_ankle: LeftAnkle
  right_hip: RightHip
  right_knee: RightKnee
  right_ankle: RightAnkle
  left_shoulder: LeftShoulder
  left_elbow: LeftElbow
  left_wrist: LeftWrist
  right_shoulder: RightShoulder
  right_elbow: RightElbow
  right_wrist: RightWrist
landmarks:
  head_vertex: [Head/end, head/end]
  left_toe_base: [LeftToe, LeftToeBase]
  left_toe_tip: [LeftToe/end, LeftToeBase/end, LeftAnkle/end]
  right_toe_base: [RightToe, RightToeBase]
  right_toe_tip: [RightToe/end, RightToeBase/end, RightAnkle/end]
  left_hand_tip: [LFingers/end, lhand/end, LeftFingers/end, LeftHand/end, LeftWrist/end]
  right_hand_tip: [RFingers/end, rhand/end, RightFingers/end, RightHand/end, RightWrist/end]
segment_frames: {}
