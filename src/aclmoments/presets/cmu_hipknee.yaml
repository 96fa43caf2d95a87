# Skeleton preset: CMU motion-capture database, BVH conversion with the names
# LeftHip/LeftKnee/LeftAnkle/LeftToe, lowerback/Chest/Chest2/lowerneck/Neck/Head,
# LeftCollar/LeftShoulder/LeftElbow/LeftWrist. Rest pose: facing +Z, Y up, arms hanging.
name: cmu_hipknee
description: CMU mocap BVH, name set LeftHip/LeftKnee/LeftAnkle/lowerback/Chest/Chest2
forward_axis: +z
joints:
  lumbar: lowerback
  thoracic: Chest2
  neck: Neck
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
  head_vertex: Head/end
  left_toe_base: LeftToe
  left_toe_tip: LeftToe/end
  right_toe_base: RightToe
  right_toe_tip: RightToe/end
  left_hand_tip: [LFingers/end, lhand/end, LeftWrist/end]
  right_hand_tip: [RFingers/end, rhand/end, RightWrist/end]
segment_frames: {}
