# Skeleton preset: Mixamo and the rigs that copy its names (Hips, Spine/Spine1/Spine2, Neck,
# Head, HeadTop_End, LeftShoulder/LeftArm/LeftForeArm/LeftHand with finger chains,
# LeftUpLeg/LeftLeg/LeftFoot/LeftToeBase/LeftToe_End), with or without a namespace prefix such
# as "mixamorig:" (names are matched without it). Rest pose: facing +Z, Y up, arms in a T-pose;
# lengths usually in centimetres.
name: mixamo
description: Mixamo-style rig (Hips/Spine/Spine1/Spine2/Neck/Head, LeftUpLeg/LeftLeg/LeftFoot)
forward_axis: +z
# Spine1 folds into the middle trunk (Spine to Spine2), so the model's thoracic joint is Spine2.
joints:
  lumbar: Spine
  thoracic: Spine2
  neck: Neck
  left_hip: LeftUpLeg
  left_knee: LeftLeg
  left_ankle: LeftFoot
  right_hip: RightUpLeg
  right_knee: RightLeg
  right_ankle: RightFoot
  left_shoulder: LeftArm
  left_elbow: LeftForeArm
  left_wrist: LeftHand
  right_shoulder: RightArm
  right_elbow: RightForeArm
  right_wrist: RightHand
landmarks:
  head_vertex: [HeadTop_End, Head/end]
  left_toe_base: LeftToeBase
  left_toe_tip: [LeftToe_End, LeftToeBase/end]
  right_toe_base: RightToeBase
  right_toe_tip: [RightToe_End, RightToeBase/end]
  left_hand_tip: [LeftHandMiddle4, LeftHandMiddle3/end, LeftHandIndex4, LeftHand/end]
  right_hand_tip: [RightHandMiddle4, RightHandMiddle3/end, RightHandIndex4, RightHand/end]
segment_frames: {}
