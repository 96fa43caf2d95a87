# Designs of the ground-truth cases (aclmoments.groundtruth). Every case takes the values of
# `defaults` unless it sets its own (profiles are merged key by key). Units: m, m/s, s, N, N/m,
# degrees; profile knots are [time from initial contact in s, degrees]; limb profiles are named
# injured_<joint>_<axis> / other_<joint>_<axis>. For L1-L3 the five fields
# descent_speed_m_s, leg_stiffness_N_m, foot_ahead_m, foot_lateral_m and knee_flexion_ic_deg
# were set by aclmoments.groundtruth.tune_design against `targets` (the paper's Table 1) and
# written back by save_tuned; rerun both after changing a design:
#   d, summary = tune_design(load_design("L1")); save_tuned("L1", d)
# The horizontal forces weigh less in the search: a force along the leg within 60 % of the
# friction cone cannot reach the paper's AP and ML values of L2 and L3.
defaults:
  sex: male
  injured_side: right
  flight_s: 0.15
  stance_s: 0.4
  end_at_takeoff: true
  cop_fraction: 0.45
  foot_yaw_deg: -8.0
  foot_arrest_s: 0.03
  leg_damping_s_m: 1.0
  leg_preload_N: 200.0
  friction: 1.5
  solref: [0.005, 1.0]
  damping_ratio: 1.0
  gains_hz: {injured_leg: 12.0, other_leg: 8.0, trunk: 8.0, arms: 6.0, assist: 6.0}
  profiles:
    pelvis_tilt: 10.0
    lumbar_flexion: 10.0
    thoracic_flexion: 5.0
    other_hip_flexion: 40.0
    other_knee_flexion: 110.0
    other_ankle_dorsiflexion: -10.0
    injured_shoulder_flexion: 10.0
    injured_shoulder_adduction: -25.0
    injured_elbow_flexion: 45.0
    other_shoulder_flexion: 10.0
    other_shoulder_adduction: -25.0
    other_elbow_flexion: 45.0
cases:
  L1:
    description: >-
      Table 1 situation L1: single-leg landing of a heavy player after a jump, right leg,
      moderate approach speed, the knee going from varus to valgus during the contact.
    body_mass_kg: 91.0
    height_m: 1.85
    approach_speed_m_s: 2.5
    descent_speed_m_s: 1.59719
    knee_flexion_ic_deg: 42.2757
    foot_ahead_m: 0.203359
    foot_lateral_m: 0.132508
    leg_stiffness_N_m: 20240
    profiles:
      injured_knee_valgus: [[0.0, -7.0], [0.15, 8.0]]
      injured_knee_int_rotation: [[0.0, -3.0], [0.12, 1.0]]
    targets:
      max_vertical_grf_N: 3396.0
      knee_flexion_min_deg: 42.0
      knee_flexion_max_deg: 73.0
      ap_grf_at_max_N: -460.0
      ml_grf_at_max_N: 517.0
    source: "synthetic: forward simulation after Table 1 situation L1 of the reference paper"
  L2:
    description: >-
      Table 1 situation L2: hard deceleration of a running player onto the right leg, the
      foot planted far ahead and lateral of the body.
    body_mass_kg: 67.0
    height_m: 1.75
    approach_speed_m_s: 4.0
    descent_speed_m_s: 0.1035
    knee_flexion_ic_deg: 42.4865
    foot_ahead_m: 0.506398
    foot_lateral_m: 0.368417
    leg_stiffness_N_m: 12923.3
    foot_arrest_s: 0.02
    profiles:
      pelvis_tilt: 0.0
      lumbar_flexion: 0.0
      pelvis_list: -5.0
      other_hip_flexion: 10.0
      other_knee_flexion: 135.0
      injured_knee_valgus: [[0.0, 0.0], [0.1, 1.0]]
      injured_knee_int_rotation: [[0.0, 1.0], [0.1, 4.0]]
    targets:
      max_vertical_grf_N: 1653.0
      knee_flexion_min_deg: 36.0
      knee_flexion_max_deg: 73.0
      ap_grf_at_max_N: -1288.0
      ml_grf_at_max_N: 1034.0
    source: "synthetic: forward simulation after Table 1 situation L2 of the reference paper"
  L3:
    description: >-
      Table 1 situation L3: braking step of a fast running player onto the right leg, the foot
      planted ahead and medial of the body (lateral force).
    body_mass_kg: 76.0
    height_m: 1.80
    approach_speed_m_s: 4.5
    descent_speed_m_s: 0.141164
    knee_flexion_ic_deg: 42.2131
    foot_ahead_m: 0.485829
    foot_lateral_m: -0.210069
    leg_stiffness_N_m: 18237.4
    foot_arrest_s: 0.02
    profiles:
      pelvis_tilt: 0.0
      lumbar_flexion: 0.0
      other_hip_flexion: 10.0
      other_knee_flexion: 135.0
      injured_knee_valgus: -4.0
      injured_knee_int_rotation: 0.0
    targets:
      max_vertical_grf_N: 2530.0
      knee_flexion_min_deg: 33.0
      knee_flexion_max_deg: 66.0
      ap_grf_at_max_N: -1930.0
      ml_grf_at_max_N: -1307.0
    source: "synthetic: forward simulation after Table 1 situation L3 of the reference paper"
  lab_cut:
    description: >-
      Plant-and-cut: run-in at 4 m/s, plant of the right foot ahead and lateral of the body,
      side-step cut to the left with push-off.
    body_mass_kg: 75.0
    height_m: 1.80
    approach_speed_m_s: 4.0
    # Chosen by a random search of simulations (the cut has no published targets): direction
    # change about 37 degrees, ankle inversion below 27 degrees, few contact dropouts.
    descent_speed_m_s: 0.662
    knee_flexion_ic_deg: 38.817
    foot_ahead_m: 0.558
    foot_lateral_m: 0.26
    leg_stiffness_N_m: 26551.9
    leg_damping_s_m: 0.361
    foot_yaw_deg: 3.258
    foot_arrest_s: 0.02
    friction: 2.0
    push_off_m: 0.047
    push_off_start_s: 0.08
    push_off_end_s: 0.18
    profiles:
      pelvis_rotation: [[0.0, 0.0], [0.2, 35.0]]
      pelvis_tilt: 8.0
      pelvis_list: -8.0
      lumbar_lateral_bending: 10.0
      thoracic_lateral_bending: 5.0
      other_hip_flexion: 10.0
      other_knee_flexion: 135.0
      injured_ankle_int_rotation: -11.817
      injured_knee_valgus: [[0.0, 1.0], [0.1, 5.0]]
      injured_knee_int_rotation: [[0.0, 0.0], [0.1, 4.0]]
    targets:
      max_vertical_grf_N: 3300.0
      knee_flexion_min_deg: 40.0
      knee_flexion_max_deg: 80.0
      heading_change_deg: 37.0
    source: "synthetic: forward simulation of a plant-and-cut movement"
