# OpenCap's video keypoints (OpenPose body-25 names as OpenCap writes them into its marker .trc:
# Neck, RShoulder, ..., midHip, RHip, RKnee, RAnkle, RBigToe, RSmallToe, RHeel; the face points
# are not in OpenCap's files). Without hand or face points the wrists and the neck are
# regularised to neutral. Offsets are in the segment's frame of the upright rest pose (x anterior, y left, z up), in units
# of the segment's length (head: neck joint to vertex; foot: heel to toe tip); see config/README.md,
# 'Keypoint sets'.
name: opencap_video
description: OpenCap video keypoints (OpenPose body-25 without the face)
source: Uhlrich et al. 2023 (OpenCap), marker names of its .trc files
keypoints:
  LShoulder: {joint: left_shoulder}
  LElbow: {joint: left_elbow}
  LWrist: {joint: left_wrist}
  LHip: {joint: left_hip}
  LKnee: {joint: left_knee}
  LAnkle: {joint: left_ankle}
  RShoulder: {joint: right_shoulder}
  RElbow: {joint: right_elbow}
  RWrist: {joint: right_wrist}
  RHip: {joint: right_hip}
  RKnee: {joint: right_knee}
  RAnkle: {joint: right_ankle}
  Neck: {joint: neck}
  midHip: {point: pelvis_origin}
  LBigToe:
    point: left_toe
    offset: [0.0, -0.08, 0.0]
  LSmallToe:
    point: left_toe
    offset: [-0.12, 0.16, 0.0]
  LHeel: {point: left_heel}
  RBigToe:
    point: right_toe
    offset: [0.0, 0.08, 0.0]
  RSmallToe:
    point: right_toe
    offset: [-0.12, -0.16, 0.0]
  RHeel: {point: right_heel}
