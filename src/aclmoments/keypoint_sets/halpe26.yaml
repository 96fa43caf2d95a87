# Halpe 26 keypoints (Halpe-FullBody body part: COCO 17 plus head top, neck, mid-hip, big and small
# toes and heels; AlphaPose, MMPose, RTMPose), lifted to 3-D. Offsets are in the segment's frame of the upright rest pose (x anterior, y left, z up), in units
# of the segment's length (head: neck joint to vertex; foot: heel to toe tip); see config/README.md,
# 'Keypoint sets'.
name: halpe26
description: 'Halpe 26 keypoints: COCO 17 plus head, neck, mid-hip, toes and heels'
source: Fang et al. 2022 (AlphaPose, Halpe-FullBody), names as in MMPose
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
  head: {point: head_vertex}
  neck: {joint: neck}
  hip: {point: pelvis_origin}
  left_big_toe:
    point: left_toe
    offset: [0.0, -0.08, 0.0]
  left_small_toe:
    point: left_toe
    offset: [-0.12, 0.16, 0.0]
  left_heel: {point: left_heel}
  right_big_toe:
    point: right_toe
    offset: [0.0, 0.08, 0.0]
  right_small_toe:
    point: right_toe
    offset: [-0.12, -0.16, 0.0]
  right_heel: {point: right_heel}
