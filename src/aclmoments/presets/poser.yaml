# Skeleton preset: Poser standard figure (hip, abdomen, chest, neck, head, lCollar, lShldr,
# lForeArm, lHand, lThigh, lShin, lFoot, lToe and the r-counterparts). Rest pose: facing +Z,
# Y up, arms in a T-pose.
name: poser
description: Poser standard figure (hip/abdomen/chest/neck/head, lThigh/lShin/lFoot, lShldr)
forward_axis: +z
joints:
  lumbar: abdomen
  thoracic: chest
  neck: neck
  left_hip: lThigh
  left_knee: lShin
  left_ankle: lFoot
  right_hip: rThigh
  right_knee: rShin
  right_ankle: rFoot
  left_shoulder: lShldr
  left_elbow: lForeArm
  left_wrist: lHand
  right_shoulder: rShldr
  right_elbow: rForeArm
  right_wrist: rHand
landmarks:
  head_vertex: head/end
  left_toe_base: lToe
  left_toe_tip: lToe/end
  right_toe_base: rToe
  right_toe_tip: rToe/end
  left_hand_tip: [lMid3/end, lIndex3/end, lHand/end]
  right_hand_tip: [rMid3/end, rIndex3/end, rHand/end]
# Poser's neck is a bone of its own; the model's head segment (head and neck) takes the head's
# orientation.
segment_frames:
  head: head
