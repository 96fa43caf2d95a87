# Map from the OpenSim lower-body models gait2392 and gait2354 (Delp et al. 1990 legs, a torso
# that carries head and arms) onto the 16 segments. The arms are absent: they hang rigidly from
# the upper trunk with de Leva's (1996) proportions. "{side}" expands to left/right, "{s}" to l/r.
name: opensim_gait2392
description: gait2392 / gait2354 (legs and one torso with head and arms)
segments:
  pelvis: pelvis
  middle_trunk: torso
  upper_trunk: torso
  head: torso
  "{side}_thigh": femur_{s}
  "{side}_shank": tibia_{s}
  "{side}_foot": calcn_{s}
  "{side}_upper_arm": null
  "{side}_forearm": null
  "{side}_hand": null
joint_centres:
  lumbar: torso
  "{side}_hip": femur_{s}
  "{side}_knee": tibia_{s}
  "{side}_ankle": talus_{s}
landmarks:
  "{side}_toe_base": toes_{s}
