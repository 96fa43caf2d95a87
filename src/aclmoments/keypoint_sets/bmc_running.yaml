# The marker set of the BMC running trial (data/raw/bmc_running/motion_capture_run.trc; BMClab,
# Marcos Duarte, CC BY 4.0): pelvis ASIS/PSIS, virtual femoral condyles (LFCv/MFCv) and malleoli
# (LMALv/MMALv), heel, toe and fifth metatarsal, thigh, shank and upper-arm clusters,
# elbow epicondyles and centres, forearm, acromion, anterior/posterior shoulder (ASHv/PSHv), C7
# and clavicle. Joint centres: hips by Harrington et al.'s (2007) regression from the pelvis
# markers, knees, ankles, shoulders and wrists at the mid-points of their marker pairs, the
# neck between C7 and the clavicle. Cluster and acromion markers are placed on their segments
# from the motion (calibrate). The pelvis offsets put the ASIS and PSIS at one height in the
# neutral pelvis (the anatomical frame of the ASIS-PSIS plane). The foot and malleolus markers
# lie where this trial puts them: the foot markers relative to the ankle centre in the left
# and right feet's flat stance (0.45-0.56 s, 0.08-0.16 s; the neutral foot is the foot flat on
# the floor), the malleoli relative to the condyle axis (median over the frames: the left malleolar axis is
# turned 25 deg outward (tibial torsion), the right 5 deg inward). Offsets are in the segment's frame of the upright rest pose (x anterior, y left, z up), in units
# of the segment's length (head: neck joint to vertex; foot: heel to toe tip); see config/README.md,
# 'Keypoint sets'.
name: bmc_running
description: BMC running trial marker set (lab markers, Harrington hip centres)
source: BMClab/BMC data/opensim/Mod&Sim2018, commit fa66686, CC BY 4.0
keypoints:
  LASI:
    segment: pelvis
    offset: [0.37, 0.8, 0.56]
  RASI:
    segment: pelvis
    offset: [0.37, -0.8, 0.56]
  LPSI:
    segment: pelvis
    offset: [-0.88, 0.29, 0.56]
  RPSI:
    segment: pelvis
    offset: [-0.88, -0.29, 0.56]
  L_hip_centre:
    joint: left_hip
    hip_regression: {left_asis: LASI, right_asis: RASI, left_psis: LPSI, right_psis: RPSI}
  L_knee_centre:
    joint: left_knee
    mean: [LLFCv, LMFCv]
  L_ankle_centre:
    joint: left_ankle
    mean: [LLMALv, LMMALv]
  L_shoulder_centre:
    joint: left_shoulder
    mean: [LASHv, LPSHv]
  LEJC: {joint: left_elbow}
  L_wrist_centre:
    joint: left_wrist
    mean: [LFAradius, LFAulna]
  LLFCv:
    segment: left_thigh
    offset: [0.0, 0.16, -1.0]
  LMFCv:
    segment: left_thigh
    offset: [0.0, -0.16, -1.0]
  LLMALv:
    segment: left_shank
    offset: [-0.043, 0.093, -1.018]
  LMMALv:
    segment: left_shank
    offset: [0.043, -0.093, -0.982]
  LLEL:
    segment: left_upper_arm
    offset: [0.0, 0.15, -1.0]
  LMEL:
    segment: left_upper_arm
    offset: [0.0, -0.15, -1.0]
  LCAL:
    segment: left_foot
    offset: [-0.413, 0.056, -0.055]
  LTOE:
    segment: left_foot
    offset: [0.385, 0.056, -0.107]
  LMT5:
    segment: left_foot
    offset: [0.271, 0.247, -0.131]
  LTH1: {segment: left_thigh, calibrate: true}
  LTB1: {segment: left_shank, calibrate: true}
  LUA1: {segment: left_upper_arm, calibrate: true}
  LTH2: {segment: left_thigh, calibrate: true}
  LTB2: {segment: left_shank, calibrate: true}
  LUA2: {segment: left_upper_arm, calibrate: true}
  LTH3: {segment: left_thigh, calibrate: true}
  LTB3: {segment: left_shank, calibrate: true}
  LUA3: {segment: left_upper_arm, calibrate: true}
  LFAsuperior: {segment: left_forearm, calibrate: true}
  LACR: {segment: upper_trunk, calibrate: true}
  R_hip_centre:
    joint: right_hip
    hip_regression: {left_asis: LASI, right_asis: RASI, left_psis: LPSI, right_psis: RPSI}
  R_knee_centre:
    joint: right_knee
    mean: [RLFCv, RMFCv]
  R_ankle_centre:
    joint: right_ankle
    mean: [RLMALv, RMMALv]
  R_shoulder_centre:
    joint: right_shoulder
    mean: [RASHv, RPSHv]
  REJC: {joint: right_elbow}
  R_wrist_centre:
    joint: right_wrist
    mean: [RFAradius, RFAulna]
  RLFCv:
    segment: right_thigh
    offset: [0.0, -0.16, -1.0]
  RMFCv:
    segment: right_thigh
    offset: [0.0, 0.16, -1.0]
  RLMALv:
    segment: right_shank
    offset: [0.01, -0.108, -1.01]
  RMMALv:
    segment: right_shank
    offset: [-0.01, 0.108, -0.99]
  RLEL:
    segment: right_upper_arm
    offset: [0.0, -0.15, -1.0]
  RMEL:
    segment: right_upper_arm
    offset: [0.0, 0.15, -1.0]
  RCAL:
    segment: right_foot
    offset: [-0.361, 0.06, -0.035]
  RTOE:
    segment: right_foot
    offset: [0.462, 0.06, -0.099]
  RMT5:
    segment: right_foot
    offset: [0.311, -0.119, -0.105]
  RTH1: {segment: right_thigh, calibrate: true}
  RTB1: {segment: right_shank, calibrate: true}
  RUA1: {segment: right_upper_arm, calibrate: true}
  RTH2: {segment: right_thigh, calibrate: true}
  RTB2: {segment: right_shank, calibrate: true}
  RUA2: {segment: right_upper_arm, calibrate: true}
  RTH3: {segment: right_thigh, calibrate: true}
  RTB3: {segment: right_shank, calibrate: true}
  RUA3: {segment: right_upper_arm, calibrate: true}
  RFAsuperior: {segment: right_forearm, calibrate: true}
  RACR: {segment: upper_trunk, calibrate: true}
  neck_centre:
    joint: neck
    mean: [C7, CLAV]
  C7:
    segment: upper_trunk
    offset: [-0.45, 0.0, 1.2]
  CLAV:
    segment: upper_trunk
    offset: [0.45, 0.0, 0.8]
