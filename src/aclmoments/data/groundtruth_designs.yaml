# Designs of the ground-truth movements (aclmoments.groundtruth.design). Every design takes the
# values of `defaults` unless it sets its own (profiles merge key by key). Units: kg, m, m/s, s;
# angles in degrees; profiles are a number (constant) or [[time from initial contact (s),
# value], ...] knots joined by quintic smooth steps. The motion is solved so that only gravity
# and the contacts of the feet act on the body (aclmoments.groundtruth.motion, .solver): the six
# coordinates of the root and, for every foot whose pose is constrained, its leg's hip (3), knee
# flexion, ankle dorsiflexion and inversion follow from the designed GRF, COM, foot paths and
# COPs; the other angles are designed. Without `other_contact` only the injured foot touches the
# ground and the other leg follows its designed profiles in the air; with it, both legs are
# solved (18 unknowns) and both feet follow designed paths.
# vertical_grf_bw: list of profiles in body weights (summed), each starting at 0 and ending at 0
# inside the stance (or at any value when the foot stays down to the end); the last one is scaled
# so that the COM leaves the last contact (or ends the record) with
# com_vertical_velocity_to_m_s. grf_ratio_x / grf_ratio_y: horizontal force per vertical force
# beyond the leg force through the COM (x anterior, y left, for a right-side design; mirrored for
# the left); cop_fraction: nominal COP from heel (0) to toe (1); cop_lateral_fraction: nominal
# COP's lateral offset per half foot breadth.
# foot_pitch_deg: the foot's pitch (+ toes up: a heel strike rotating about the heel's edge;
# - heel up: a forefoot contact rotating about the toe's edge); while pitched, cop_fraction must
# stay at that edge (0 or 1); once the pitch reaches 0 it stays 0.
# take_off: false makes a stick landing (the stance lasts to the end of the record, stance_s is
# the record's time after IC); com_hold_hz / com_hold_m / com_hold_engage_s: a horizontal hold
# that moves the flat feet's COPs so that the COM comes to rest at com_hold_m ([anterior, toward
# the other foot's side] of the injured foot's mid-sole at rest).
# other_contact: the other foot's contact: touchdown_s and liftoff_s (null: stays down) from IC,
# position_m of its mid-sole at rest ([anterior, toward its side] of the injured foot's), its
# yaw, landing velocity, approach and swing (as the injured foot's), and its own load design
# (vertical_grf_bw in time from IC, grf ratios, COP, pitch): the split of the load between the
# feet is designed. See aclmoments.groundtruth.design.OtherContact.
# targets: the published values the design aims at (checked by the tests of the truth).
defaults:
  sex: male
  injured_side: right
  mass_mismatch_percent: 15.0
  length_mismatch_m: 0.015
  pre_ic_s: 0.11
  post_to_s: 0.08
  settle_s: 0.02
  foot_velocity_ic_m_s: [0.3, 0.0, -0.8]
  foot_start_offset_m: [0.0, 0.0, 0.06]
  foot_swing_reversal: 0.5
  foot_lift_m: 0.06
  balance_hz: 2.5
  balance_damping: 1.0
  cop_fraction: [[0.0, 0.3], [0.12, 0.5], [0.25, 0.8]]
  cop_lateral_fraction: 0.15
  profiles:
    pelvis_tilt: 10.0
    lumbar_flexion: 10.0
    thoracic_flexion: 5.0
    injured_shoulder_flexion: 10.0
    injured_shoulder_adduction: -25.0
    injured_elbow_flexion: 45.0
    other_shoulder_flexion: 10.0
    other_shoulder_adduction: -25.0
    other_elbow_flexion: 45.0
designs:
  L1:
    description: >-
      Table 1 situation L1: single-leg landing of a heavy player after a jump, right leg,
      moderate approach speed, the knee going from varus to valgus during the contact.
    body_mass_kg: 91.0
    height_m: 1.85
    body_seed: 1
    stance_s: 0.25
    com_velocity_ic_m_s: [1.2, 0, -1.6]
    foot_velocity_ic_m_s: [0.4, 0.0, -1.0]
    com_vertical_velocity_to_m_s: -0.467
    foot_ahead_m: 0.145
    foot_lateral_m: 0.0687
    com_height_ic_m: 0.927
    vertical_grf_bw:
      - [[0, 0], [0.0181, 3.491], [0.07, 0]]
      - [[0, 0], [0.1, 1.6], [0.25, 0]]
    grf_ratio_x: 0.0114
    grf_ratio_y: 0.0
    profiles:
      other_hip_flexion: 40.0
      other_knee_flexion: 90.0
      other_ankle_dorsiflexion: -10.0
      injured_knee_valgus: [[0.0, -2.0], [0.1, 10.0]]
      injured_knee_int_rotation: [[0.0, -3.0], [0.12, 1.0]]
      pelvis_rotation: -10
      lumbar_lateral_bending: -25
      thoracic_lateral_bending: -10
      pelvis_list: -8
      thoracic_flexion: 5
      pelvis_tilt: 31.01
      lumbar_flexion: 17.07
    targets:
      max_vertical_grf_N: 3396.0
      knee_flexion_min_deg: 42.0
      knee_flexion_max_deg: 73.0
    source: "synthetic: designed after Table 1 situation L1 of the reference paper"
    cop_lateral_fraction: 0.6
    post_to_s: 0.06
    foot_yaw_deg: 11.07
    cop_fraction: [[0.0, 0.503], [0.1, 0.603], [0.25, 0.8]]
  L2:
    description: >-
      Table 1 situation L2: hard deceleration of a running player onto the right leg, the foot
      planted far ahead and lateral of the body.
    body_mass_kg: 67.0
    height_m: 1.75
    body_seed: 2
    stance_s: 0.221
    com_velocity_ic_m_s: [2.5, 0.0, -0.5]
    grf_ratio_x: 0.0669
    foot_velocity_ic_m_s: [0.5, 0.0, -0.5]
    com_vertical_velocity_to_m_s: 0.173
    foot_ahead_m: 0.413
    foot_lateral_m: 0.177
    com_height_ic_m: 0.82
    foot_yaw_deg: 3.892
    vertical_grf_bw:
      - [[0.0, 0.0], [0.0374, 1.8], [0.09, 0.0]]
      - [[0.0, 0.0], [0.12, 1.6], [0.221, 0.0]]
    cop_lateral_fraction: 0.6
    profiles:
      other_ankle_dorsiflexion: -10.0
      pelvis_rotation: -10
      pelvis_tilt: 21.8
      pelvis_list: -8
      lumbar_flexion: 23.72
      lumbar_lateral_bending: -25
      thoracic_lateral_bending: -10
      other_hip_flexion: 10.0
      other_knee_flexion: 100.0
      injured_knee_valgus: [[0.0, 0.0], [0.15, 1.0]]
      injured_knee_int_rotation: [[0.0, 1.0], [0.15, 4.0]]
      thoracic_flexion: 5
    targets:
      max_vertical_grf_N: 1653.0
      knee_flexion_min_deg: 36.0
      knee_flexion_max_deg: 73.0
    source: "synthetic: designed after Table 1 situation L2 of the reference paper"
    cop_fraction: [[0.0, 0.522], [0.1, 0.622], [0.221, 0.8]]
  L3:
    description: >-
      Table 1 situation L3: braking step of a fast running player onto the right leg, the foot
      planted ahead and medial of the body (lateral force).
    body_mass_kg: 76.0
    height_m: 1.8
    body_seed: 3
    stance_s: 0.2
    com_velocity_ic_m_s: [1.965, 0, -1.0]
    foot_velocity_ic_m_s: [0.4, 0.0, -1.0]
    com_vertical_velocity_to_m_s: 0.3
    foot_ahead_m: 0.318
    foot_lateral_m: -0.0609
    grf_ratio_x: -0.0205
    com_height_ic_m: 0.922
    foot_yaw_deg: 17.67
    vertical_grf_bw:
      - [[0, 0], [0.019, 2.911], [0.07, 0]]
      - [[0, 0], [0.1, 1.6], [0.2, 0]]
    cop_lateral_fraction: 0.6
    profiles:
      other_ankle_dorsiflexion: -10.0
      pelvis_rotation: -10
      pelvis_tilt: 16.8
      lumbar_flexion: 25.0
      lumbar_lateral_bending: -25
      other_hip_flexion: 30.0
      other_knee_flexion: 100.0
      injured_knee_valgus: -4.0
      thoracic_lateral_bending: -10
      pelvis_list: -8
      thoracic_flexion: 5
    targets:
      max_vertical_grf_N: 2530.0
      knee_flexion_min_deg: 33.0
      knee_flexion_max_deg: 66.0
    source: "synthetic: designed after Table 1 situation L3 of the reference paper"
    post_to_s: 0.06
    grf_ratio_y: 0.0
    cop_fraction: [[0.0, 0.369], [0.1, 0.469], [0.2, 0.8]]
  lab_cut:
    description: >-
      Plant-and-cut: run-in at 4 m/s, plant of the right foot ahead and lateral of the body,
      side-step cut to the left with push-off.
    body_mass_kg: 75.0
    height_m: 1.8
    body_seed: 4
    stance_s: 0.161
    com_velocity_ic_m_s: [1.374, 0, -0.8]
    foot_velocity_ic_m_s: [0.4, 0.0, -1.0]
    com_vertical_velocity_to_m_s: -0.347
    foot_ahead_m: 0.295
    foot_lateral_m: 0.13
    foot_swing_reversal: 0.8
    com_height_ic_m: 0.946
    foot_yaw_deg: 9.642
    vertical_grf_bw:
      - [[0, 0], [0.0444, 1.845], [0.07, 0]]
      - [[0, 0], [0.1, 1.8], [0.161, 0]]
    cop_lateral_fraction: 0.6
    grf_ratio_y: 0.0
    profiles:
      other_ankle_dorsiflexion: -10.0
      pelvis_rotation: -10
      pelvis_tilt: 15.03
      lumbar_flexion: 2.349
      lumbar_lateral_bending: -25
      other_hip_flexion: 30.0
      other_knee_flexion: 90.0
      injured_knee_valgus: [[0.0, 0.0], [0.1, 6.0]]
      thoracic_lateral_bending: -10
      pelvis_list: -8
      thoracic_flexion: 5
    source: "synthetic: designed plant-and-cut movement (lab-trial analogue of the reference paper's validation)"
    post_to_s: 0.06
    cop_fraction: [[0.0, 0.549], [0.1, 0.649], [0.161, 0.8]]
    grf_ratio_x: -0.0175
  drop_landing:
    description: >-
      Single-leg drop landing from a 30 cm box onto the right leg with a small forward velocity,
      the player then stepping off the leg.
    body_mass_kg: 70.0
    height_m: 1.78
    body_seed: 5
    stance_s: 0.292
    com_velocity_ic_m_s: [0.331, 0.0, -2.4]
    foot_velocity_ic_m_s: [0.1, 0, -2.0]
    com_vertical_velocity_to_m_s: -0.1
    foot_ahead_m: 0.2
    foot_lateral_m: -0.0207
    com_height_ic_m: 0.896
    foot_yaw_deg: 8.409
    vertical_grf_bw:
      - [[0.0, 0.0], [0.0476, 2.518], [0.1, 0.0]]
      - [[0.0, 0.0], [0.12, 1.8], [0.292, 0.0]]
    cop_lateral_fraction: 0.5
    profiles:
      other_ankle_dorsiflexion: -10.0
      pelvis_rotation: -10
      pelvis_tilt: 35.0
      lumbar_flexion: 9.589
      lumbar_lateral_bending: -25
      other_hip_flexion: 50
      other_knee_flexion: 115
      injured_knee_valgus: [[0.0, 0.0], [0.12, 6.0]]
      thoracic_lateral_bending: -10
      pelvis_list: -8
      thoracic_flexion: 5
    source: "synthetic: designed single-leg drop landing"
    settle_s: 0.015
    foot_start_offset_m: [0, 0, 0]
    grf_ratio_x: -0.062
    cop_fraction: [[0.0, 0.37], [0.1, 0.47], [0.292, 0.8]]
    balance_hz: 1.8
  stick_landing:
    description: >-
      Single-leg hop-and-stick onto the right leg (the landing of ACL screening that ends
      standing): no take-off, the player comes to rest on the flexed right leg and the left foot
      touches down late on its toes (heel up) beside it, taking about a tenth of the body
      weight to the end of the record.
    body_mass_kg: 72.0
    height_m: 1.8
    body_seed: 7
    take_off: false
    stance_s: 0.7
    com_velocity_ic_m_s: [0.5, -0.25, -1.5]
    foot_velocity_ic_m_s: [0.1, 0.0, -1.3]
    com_vertical_velocity_to_m_s: 0.0
    foot_ahead_m: 0.12
    foot_lateral_m: 0.08
    com_height_ic_m: 0.97
    foot_yaw_deg: 4.0
    settle_s: 0.015
    foot_start_offset_m: [0, 0, 0]
    vertical_grf_bw:
      - [[0.0, 0.0], [0.15, 1.0], [0.45, 1.0], [0.55, 0.88]]
      - [[0.0, 0.0], [0.045, 2.3], [0.25, 0.0]]
    grf_ratio_y: -0.05
    cop_fraction: [[0.0, 0.45], [0.1, 0.5], [0.3, 0.55]]
    cop_lateral_fraction: 0.9
    com_hold_hz: 1.2
    com_hold_m: [0.01, 0.02]
    com_hold_engage_s: 0.12
    balance_hz: 2.0
    other_contact:
      touchdown_s: 0.45
      position_m: [-0.05, 0.22]
      foot_yaw_deg: 5.0
      foot_velocity_td_m_s: [0.0, 0.0, -0.3]
      foot_start_offset_m: [0.0, 0.0, 0.05]
      foot_pitch_deg: -20.0
      vertical_grf_bw:
        - [[0.45, 0.0], [0.55, 0.12]]
      cop_fraction: 1.0
      cop_lateral_fraction: 0.0
    profiles:
      pelvis_tilt: 25.0
      lumbar_flexion: 10.0
      pelvis_rotation: -10
      pelvis_list: -8
      lumbar_lateral_bending: -25
      thoracic_lateral_bending: -10
      injured_knee_valgus: [[0.0, -4.0], [0.1, 12.0], [0.4, 6.0]]
      injured_knee_int_rotation: [[0.0, 0.0], [0.12, -6.0]]
    targets:
      max_vertical_grf_BW: 2.39
      knee_flexion_max_deg: 82.0
    source: >-
      synthetic: designed single-leg hop-and-stick (peak vertical GRF of 2-3.5 BW in
      single-leg landings; the knee going from varus to valgus loading during the impact)
  bilateral_drop:
    description: >-
      Drop vertical jump of a female player: drop from a 30 cm box onto both feet at once,
      knees collapsing into valgus, and a rebound jump off both feet (the bilateral landing
      of ACL screening); the load is shared between the feet over the whole contact.
    body_mass_kg: 62.0
    height_m: 1.68
    sex: female
    body_seed: 8
    stance_s: 0.42
    com_velocity_ic_m_s: [0.25, 0.0, -2.42]
    foot_velocity_ic_m_s: [0.1, 0.0, -2.0]
    com_vertical_velocity_to_m_s: 0.8
    foot_ahead_m: 0.08
    foot_lateral_m: 0.07
    com_height_ic_m: 0.88
    foot_yaw_deg: 6.0
    settle_s: 0.015
    foot_start_offset_m: [0, 0, 0.05]
    vertical_grf_bw:
      - [[0.0, 0.0], [0.04, 2.2], [0.1, 0.0]]
      - [[0.0, 0.0], [0.15, 0.9], [0.28, 1.0], [0.42, 0.0]]
    grf_ratio_y: -0.08
    cop_fraction: [[0.0, 0.5], [0.1, 0.45], [0.42, 0.8]]
    cop_lateral_fraction: 0.7
    com_hold_hz: 1.5
    com_hold_m: [0.0, 0.07]
    com_hold_engage_s: 0.1
    other_contact:
      touchdown_s: 0.0
      liftoff_s: 0.42
      position_m: [0.02, 0.14]
      foot_yaw_deg: -6.0
      foot_velocity_td_m_s: [0.1, 0.0, -2.0]
      settle_s: 0.015
      foot_start_offset_m: [0, 0, 0.05]
      foot_swing_reversal: 0.0
      swing_s: 0.08
      vertical_grf_bw:
        - [[0.0, 0.0], [0.04, 2.1], [0.1, 0.0]]
        - [[0.0, 0.0], [0.15, 0.9], [0.28, 1.0], [0.42, 0.0]]
      grf_ratio_y: 0.08
      cop_fraction: [[0.0, 0.5], [0.1, 0.45], [0.42, 0.8]]
      cop_lateral_fraction: 0.7
    profiles:
      pelvis_tilt: 30.0
      lumbar_flexion: 10.0
      injured_knee_valgus: [[0.0, 0.0], [0.12, 12.0]]
      other_knee_valgus: [[0.0, 0.0], [0.12, 10.0]]
      injured_knee_int_rotation: [[0.0, 0.0], [0.12, -6.0]]
      other_knee_int_rotation: [[0.0, 0.0], [0.12, -5.0]]
    targets:
      max_vertical_grf_BW: 2.34
      knee_flexion_max_deg: 97.0
    source: >-
      synthetic: designed drop vertical jump (30 cm box; per-limb peak vertical GRF of about
      2-2.5 BW and peak knee flexion of 90-100 deg as in the landings of Hewett et al. 2005,
      Am J Sports Med 33:492)
  other_foot_midstance:
    description: >-
      Single-leg landing of a running player onto the right leg; the left foot touches down
      beside it 100 ms into the stance, takes up to half a body weight and leaves again before
      the right foot pushes off.
    body_mass_kg: 80.0
    height_m: 1.83
    body_seed: 9
    stance_s: 0.28
    com_velocity_ic_m_s: [1.5, 0.0, -1.2]
    foot_velocity_ic_m_s: [0.4, 0.0, -1.0]
    com_vertical_velocity_to_m_s: 0.2
    foot_ahead_m: 0.25
    foot_lateral_m: 0.15
    com_height_ic_m: 0.95
    foot_yaw_deg: 6.0
    post_to_s: 0.07
    vertical_grf_bw:
      - [[0.0, 0.0], [0.03, 2.2], [0.08, 0.0]]
      - [[0.0, 0.0], [0.12, 1.5], [0.28, 0.0]]
    cop_fraction: [[0.0, 0.45], [0.1, 0.55], [0.28, 0.8]]
    cop_lateral_fraction: 0.5
    other_contact:
      touchdown_s: 0.1
      liftoff_s: 0.22
      position_m: [0.15, 0.32]
      foot_yaw_deg: -5.0
      foot_velocity_td_m_s: [0.2, 0.0, -0.6]
      foot_start_offset_m: [-0.1, 0.0, 0.1]
      foot_swing_reversal: 0.0
      swing_s: 0.08
      vertical_grf_bw:
        - [[0.1, 0.0], [0.16, 0.5], [0.22, 0.0]]
      cop_fraction: 0.5
      cop_lateral_fraction: 0.0
    profiles:
      pelvis_tilt: 20.0
      lumbar_flexion: 15.0
      pelvis_rotation: -10
      pelvis_list: -8
      lumbar_lateral_bending: -25
      thoracic_lateral_bending: -10
      injured_knee_valgus: [[0.0, -3.0], [0.12, 8.0]]
      injured_knee_int_rotation: [[0.0, -2.0], [0.12, 2.0]]
    targets:
      max_vertical_grf_BW: 2.54
      knee_flexion_max_deg: 64.0
    source: "synthetic: designed single-leg landing with a touch of the other foot mid-stance"
  heel_strike_cut:
    description: >-
      Plant-and-cut with a heel strike: the right foot lands dorsiflexed on its heel, rolls
      flat within 50 ms (the COP moving from the heel toward the toe) and pushes off into a
      side-step cut to the left.
    body_mass_kg: 75.0
    height_m: 1.8
    body_seed: 6
    stance_s: 0.2
    com_velocity_ic_m_s: [1.374, 0, -0.8]
    foot_velocity_ic_m_s: [0.4, 0.0, -1.0]
    com_vertical_velocity_to_m_s: -0.5
    foot_ahead_m: 0.295
    foot_lateral_m: 0.22
    foot_swing_reversal: 0.8
    com_height_ic_m: 0.946
    foot_yaw_deg: 9.642
    foot_pitch_deg: [[0.0, 12.0], [0.05, 0.0]]
    post_to_s: 0.06
    vertical_grf_bw:
      - [[0, 0], [0.0444, 1.4], [0.07, 0]]
      - [[0, 0], [0.1, 1.8], [0.2, 0]]
    grf_ratio_x: -0.0175
    grf_ratio_y: 0.0
    cop_fraction: [[0.0, 0.0], [0.05, 0.0], [0.1, 0.55], [0.2, 0.8]]
    cop_lateral_fraction: [[0.0, 0.2], [0.05, 0.2], [0.12, 0.6]]
    profiles:
      pelvis_rotation: -10
      pelvis_tilt: 15.03
      pelvis_list: -8
      lumbar_flexion: 2.349
      lumbar_lateral_bending: -25
      thoracic_lateral_bending: -10
      thoracic_flexion: 5
      other_hip_flexion: 30.0
      other_knee_flexion: 90.0
      other_ankle_dorsiflexion: -10.0
      injured_knee_valgus: [[0.0, 0.0], [0.1, 11.0]]
    targets:
      max_vertical_grf_BW: 2.21
      knee_flexion_min_deg: 8.0
      knee_flexion_max_deg: 54.0
    source: "synthetic: designed heel-strike plant-and-cut"
  forefoot_landing:
    description: >-
      Single-leg forefoot landing onto the right leg: the foot lands plantarflexed on its toes
      (the COP at the forefoot), the heel drops within 50 ms and the player hops on.
    body_mass_kg: 68.0
    height_m: 1.76
    body_seed: 10
    stance_s: 0.35
    com_velocity_ic_m_s: [0.8, 0.0, -1.3]
    foot_velocity_ic_m_s: [0.2, 0.0, -1.0]
    com_vertical_velocity_to_m_s: 0.0
    foot_ahead_m: 0.1
    foot_lateral_m: 0.09
    com_height_ic_m: 1.0
    foot_yaw_deg: 8.0
    foot_pitch_deg: [[0.0, -15.0], [0.05, 0.0]]
    settle_s: 0.015
    foot_start_offset_m: [0, 0, 0.02]
    vertical_grf_bw:
      - [[0.0, 0.0], [0.025, 0.8], [0.06, 0.0]]
      - [[0.0, 0.0], [0.12, 1.6], [0.35, 0.0]]
    cop_fraction: [[0.0, 1.0], [0.05, 1.0], [0.09, 0.65], [0.35, 0.8]]
    cop_lateral_fraction: [[0.0, 0.2], [0.05, 0.2], [0.12, 0.6]]
    profiles:
      pelvis_tilt: 20.0
      lumbar_flexion: 10.0
      pelvis_rotation: -10
      pelvis_list: -8
      lumbar_lateral_bending: -25
      thoracic_lateral_bending: -10
      other_hip_flexion: 80.0
      other_knee_flexion: 115.0
      other_ankle_dorsiflexion: -10.0
      injured_knee_valgus: [[0.0, -4.0], [0.1, 8.0]]
      injured_knee_int_rotation: [[0.0, -2.0], [0.12, 3.0]]
    targets:
      max_vertical_grf_BW: 2.62
      knee_flexion_max_deg: 71.0
    source: "synthetic: designed single-leg forefoot landing with heel drop"
