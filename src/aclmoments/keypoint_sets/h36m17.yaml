# Human3.6M's 17 joints (3-D pose lifting benchmarks: VideoPose3D, MotionBERT): pelvis (the
# mid-hip root), spine, thorax, neck/nose, head top and the limbs. Offsets are in the segment's frame of the upright rest pose (x anterior, y left, z up), in units
# of the segment's length (head: neck joint to vertex; foot: heel to toe tip); see config/README.md,
# 'Keypoint sets'.
name: h36m17
description: Human3.6M 17 joints
source: Ionescu et al. 2014 (Human3.6M)
keypoints:
  pelvis: {point: pelvis_origin}
  spine: {joint: thoracic}
  thorax: {joint: neck}
  neck_nose:
    segment: head
    offset: [0.3, 0.0, 0.45]
  head_top: {point: head_vertex}
  left_shoulder: {joint: left_shoulder}
  left_elbow: {joint: left_elbow}
  left_wrist: {joint: left_wrist}
  left_hip: {joint: left_hip}
  left_knee: {joint: left_knee}
  left_ankle: {joint: left_ankle}
  right_shoulder: {joint: right_shoulder}
  right_elbow: {joint: right_elbow}
  right_wrist: {joint: right_wrist}
  right_hip: {joint: right_hip}
  right_knee: {joint: right_knee}
  right_ankle: {joint: right_ankle}
