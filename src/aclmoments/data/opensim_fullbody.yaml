# Map from OpenSim full-body models onto the 16 segments: Rajagopal et al. 2015, LaiUhlrich 2022
# (as OpenCap writes it, LaiUhlrich2022_scaled.osim) and Hamner et al. 2010 share these body
# names. "{side}" expands to left/right and "{s}" to l/r.
name: opensim_fullbody
description: Rajagopal 2015, LaiUhlrich 2022 (OpenCap), Hamner 2010 full-body models
# Segment -> OpenSim body whose frame orients it. Segments that name the body of their parent
# segment ride rigidly on it (the single torso carries the middle and upper trunk and the head):
# their joint angles are zero and their joint centres come from anthropometry.
segments:
  pelvis: pelvis
  middle_trunk: torso
  upper_trunk: torso
  head: torso
  "{side}_thigh": femur_{s}
  "{side}_shank": tibia_{s}
  "{side}_foot": calcn_{s}
  "{side}_upper_arm": humerus_{s}
  "{side}_forearm": radius_{s}
  "{side}_hand": hand_{s}
# Model joint -> OpenSim body whose parent joint's child frame is the joint centre.
joint_centres:
  lumbar: torso
  "{side}_hip": femur_{s}
  "{side}_knee": tibia_{s}
  "{side}_ankle": talus_{s}
  "{side}_shoulder": humerus_{s}
  "{side}_elbow": ulna_{s}
  "{side}_wrist": hand_{s}
# Landmark -> OpenSim body whose parent joint's child frame is the landmark (others are
# estimated from anthropometry).
landmarks:
  "{side}_toe_base": toes_{s}
