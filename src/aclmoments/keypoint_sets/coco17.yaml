# COCO 17 body keypoints (MS COCO, lifted to 3-D, e.g. by MotionBERT or VideoPose3D).
# The hips of COCO lie near, not at, the hip joint centres; the neck joint has no keypoint
# (the shoulders carry the upper trunk). Without foot points the ankle's three angles are
# regularised to neutral. Offsets are in the segment's frame of the upright rest pose (x anterior, y left, z up), in units
# of the segment's length (head: neck joint to vertex; foot: heel to toe tip); see config/README.md,
# 'Keypoint sets'.
name: coco17
description: 'COCO 17 keypoints: face, shoulders, elbows, wrists, hips, knees, ankles'
source: Lin et al. 2014 (MS COCO keypoints), names as in MMPose
keypoints:
  nose:
    segment: head
    offset: [0.4, 0.0, 0.6]
  left_eye:
    segment: head
    offset: [0.33, 0.13, 0.7]
  left_ear:
    segment: head
    offset: [0.0, 0.3, 0.62]
  right_eye:
    segment: head
    offset: [0.33, -0.13, 0.7]
  right_ear:
    segment: head
    offset: [0.0, -0.3, 0.62]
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
