# Skeleton preset: CMU motion-capture database, BVH conversion with the names
# LeftUpLeg/LeftLeg/LeftFoot, LowerBack/Spine/Spine1/Neck/Neck1/Head, LeftShoulder (clavicle)/
# LeftArm/LeftForeArm/LeftHand. Rest pose (all channels zero): facing +Z, Y up, arms in a T-pose,
# legs abducted by about 20 degrees. Hand variants: LeftFingerBase/LeftHandIndex1/LThumb, or
# LFingers/LThumb, or no finger joints; toe variants: LeftToeBase, LeftToe, or none (the foot's
# end site). A landmark none of the candidates finds is estimated (see pose.estimate_landmark).
name: cmu
description: CMU mocap BVH, name set LeftUpLeg/LeftLeg/LeftFoot/LowerBack/Spine/Spine1
# Direction the skeleton faces in its rest pose, in file axes.
forward_axis: +z
# Model joint -> BVH joint whose position is the joint centre. The pelvis origin is the
# mid-point of the two hip centres. BVH joints not listed (LHipJoint, Spine, Neck, Head, the
# clavicles, fingers, toes) fold into the segment that contains them.
joints:
  lumbar: LowerBack
  thoracic: Spine1
  neck: Neck1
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
# Distal end points: a BVH joint, or <joint>/end for its end site. A list gives candidates,
# the first present in the file is used.
landmarks:
  head_vertex: Head/end
  left_toe_base: [LeftToeBase, LeftToe]
  left_toe_tip: [LeftToeBase/end, LeftToe/end, LeftFoot/end]
  right_toe_base: [RightToeBase, RightToe]
  right_toe_tip: [RightToeBase/end, RightToe/end, RightFoot/end]
  left_hand_tip: [LeftHandIndex1/end, LeftFingerBase/end, LFingers/end, LeftFingers/end,
                  LeftHand/end]
  right_hand_tip: [RightHandIndex1/end, RightFingerBase/end, RFingers/end, RightFingers/end,
                   RightHand/end]
# Segment -> BVH joint whose rotation orients the segment. Default: the BVH joint at the
# segment's proximal joint centre (the root for the pelvis).
segment_frames: {}
