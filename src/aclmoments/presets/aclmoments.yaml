# Skeleton preset of the BVH files this project writes (aclmoments.formats.bvh_export): one BVH joint
# per model joint, named after it, root "pelvis" at the mid-hip point; rest pose = the model's
# q = 0 pose (arms hanging); facing +Z, Y up; lengths in centimetres (metres_per_unit 0.01).
name: aclmoments
description: BVH files written by aclmoments (joint names = model joint names)
forward_axis: +z
joints:
  lumbar: lumbar
  thoracic: thoracic
  neck: neck
  left_hip: left_hip
  left_knee: left_knee
  left_ankle: left_ankle
  right_hip: right_hip
  right_knee: right_knee
  right_ankle: right_ankle
  left_shoulder: left_shoulder
  left_elbow: left_elbow
  left_wrist: left_wrist
  right_shoulder: right_shoulder
  right_elbow: right_elbow
  right_wrist: right_wrist
landmarks:
  head_vertex: neck/end
  left_toe_tip: left_ankle/end
  right_toe_tip: right_ankle/end
  left_hand_tip: left_wrist/end
  right_hand_tip: right_wrist/end
segment_frames: {}
