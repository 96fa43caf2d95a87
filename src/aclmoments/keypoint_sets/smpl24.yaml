# SMPL's 24 joints (body-mesh recovery: SMPL, SMPL-X body joints; HMR, VIBE, 4DHumans...).
# Hips, knees, ankles, shoulders, elbows, wrists and spine1/spine2/neck stand for the model's
# joint centres; the foot joint lies near the ball of the foot, the hand joint at the knuckles
# (the model's hand tip); the pelvis, spine3 and collar joints are placed on their segments from
# the motion (calibrate). One foot point per foot leaves the ankle's axial rotation unobserved.
# Offsets are in the segment's frame of the upright rest pose (x anterior, y left, z up), in units
# of the segment's length (head: neck joint to vertex; foot: heel to toe tip); see config/README.md,
# 'Keypoint sets'.
name: smpl24
description: SMPL 24 joints
source: Loper et al. 2015 (SMPL), joint order of the SMPL body model
keypoints:
  pelvis: {segment: pelvis, calibrate: true}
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
  spine1: {joint: lumbar}
  spine2: {joint: thoracic}
  spine3: {segment: upper_trunk, calibrate: true}
  neck: {joint: neck}
  head:
    segment: head
    offset: [0.05, 0.0, 0.45]
  left_collar: {segment: upper_trunk, calibrate: true}
  left_foot:
    point: left_toe
    offset: [-0.25, 0.0, 0.1]
  left_hand: {point: left_hand_tip}
  right_collar: {segment: upper_trunk, calibrate: true}
  right_foot:
    point: right_toe
    offset: [-0.25, 0.0, 0.1]
  right_hand: {point: right_hand_tip}
