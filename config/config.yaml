# Workflow configuration. Every key, its unit and its default: config/README.md.
# Keys left out take the defaults of workflow/schemas/config.schema.yaml.

# Cases sheet: one row per case (see config/README.md).
cases: config/cases.tsv

# Extra directories with skeleton presets (*.yaml); the packaged presets are always available.
preset_dirs: []

import:
  # Warn when folded BVH joints move a point of a rigid segment by more than this (m).
  fold_warn_m: 0.02
  # Inverse kinematics of trc and keypoints cases (config/README.md, "Keypoints and markers").
  keypoints:
    max_gap_s: 0.1              # longest gap of a keypoint filled by interpolation (s)
    ik_max_iterations: 50       # Levenberg-Marquardt iterations per frame
    ik_tolerance: 0.001         # largest coordinate change of a converged frame (rad or m)
    regularisation_m_per_rad: 0.01  # pull of unobserved coordinates to neutral (m/rad)
    observability_tolerance: 0.01   # relative singular value below which a direction is unobserved
    outlier_factor: 4           # a keypoint this many times its median residual in a frame is left out
    outlier_min_mm: 30          # ... and at least this far from its place (mm)
    residual_warn_mm: 30        # QC gate ik_residual: warn above this RMS residual (mm)
    residual_fail_mm: 100       # ... and fail the import above this (mm)

kinematics:
  # Sample rate of kinematics.parquet and every later stage (Hz).
  analysis_rate_hz: 1000
  smoothing:
    # butterworth | wma | gcv_spline | none; one filter for every signal of a case.
    method: butterworth
    butterworth:
      order: 2                # single-pass order; the zero-lag filter has twice this order
      cutoff_hz: 10.0         # -3 dB point of the combined forward-backward response (Hz)
      cutoff_selection: fixed # fixed | winter (one cutoff per case by residual analysis)
    winter:
      min_cutoff_hz: 1.0
      max_cutoff_hz: 20.0
      step_hz: 0.5
    wma:
      window_s: 0.05          # weighted moving average width (s)
      weights: triangular     # triangular | uniform

body_model:
  inertia_source: de_leva # de_leva | solids (Hanavan-style solids of the same mass)
  timestep_s: 0.001       # simulation time step written into the MJCF files (s)
  contact_friction: 1.0   # foot-ground friction of the contact variant
  contact_radius_m: 0.02  # contact spheres under heel, toe and forefoot (m)

grf:
  height_threshold_m: 0.06   # a sole point this close to the ground (m) ...
  speed_threshold_m_s: 1.0   # ... and slower than this (m/s) means contact
  min_contact_s: 0.03        # drop shorter contacts (s)
  min_gap_s: 0.02            # fill shorter gaps (s)
  ground_height_m: null      # null: the lowest sole point of the trial
  cop_method: angular_momentum # angular_momentum | foot_point | sole_weighted (a case may choose its own)
  cop_start_fraction: 0.0    # foot_point: COP at contact start, heel (0) to toe (1)
  cop_end_fraction: 1.0      # foot_point: COP at contact end
  forefoot_lift_m: 0.03      # the other methods' prior: a contact begun with the heel this much up is borne on the forefoot to heel-down (m; 0: off)
  min_vertical_force_bw: 0.1 # angular_momentum: fall back to foot_point below this force (BW)
  free_moment_limit_m: 0.01  # angular_momentum: |free moment| <= this x F_z (m); clipped samples are flagged
  cop_prior_sd_m: 0.1        # angular_momentum with cop_offset_order null: SD of the foot-point COP prior (m); 0: the angular-momentum COP alone
  cop_offset_order: 2        # angular_momentum: the COP's offset from the foot point, a polynomial of this order in time per contact fitted to the angular-momentum COP (config/README.md); null: cop_prior_sd_m
  cop_offset_prior_sd_m: 0.015 # ... the prior SD of each of its coefficients (m)
  double_support: contact_points # contact_points (split over both soles' points by height and angular momentum) | lever (weights by contact and distance to the COM) | ramp (linear transfer)
  share_ramp_s: 0.02         # lever: a foot's weight ramps in and out over this long (s)
  contact_height_scale_m: 0.01 # contact_points: a sole point this much above the lowest one in contact has its load's prior SD cut by e (m)
  contact_cop_prior_sd_m: 0.03 # contact_points: SD of a foot's COP about the foot_point progression where the angular momentum does not decide (m; 0: off)
  ic_lead_frames: 1.0        # the stance starts this many pose frames before IC (the contact began after the last flight frame)
  estimator: consistent      # consistent (fit of the COM path under the laws of motion) | newton_filtered (the paper's M (a - g))
  consistent_knot_s: 0.005   # consistent: force knot spacing (s)
  consistent_smoothing: 1.0e-2 # consistent: weight of the force roughness penalty (m^2 per BW^2 per fitted pose frame), or gcv, or discrepancy (config/README.md)
  consistent_smoothing_fallback: 1.0e-2 # consistent, discrepancy: the weight where the record has too little flight
  consistent_impact_s: 0.04  # consistent: the roughness penalty is relieved over this long after each contact starts (s) ...
  consistent_impact_relief: 0.01 # ... by this factor (the impact transient)
  lean_weight: 1.0e-3        # consistent: weight of the lean prior on the horizontal force (m^2 per BW^2 per fitted pose frame; 0: none)
  takeoff: force             # consistent: stance end by force and height, refined on the fit (force) | where the COM turns ballistic (fit; config/README.md)
  takeoff_rise_s: 0.1        # consistent: with the other foot down, a stance ends only where the foot leaves the contact band within this long (s)
  stance_end_force_bw: 0.05  # stance ends where the averaged Newton vertical force stays below this (BW) ...
  stance_force_window_s: 0.05 # ... averaged over this centred window (s) ...
  stance_rise_m: 0.15        # ... or where the foot's lowest sole point rises this far above the ground (m)
  friction_mu: 1.0           # friction cone |F_h| <= mu F_z; clipped samples are flagged
  ic_peak_window_s: 0.02     # tables flag peaks this close to IC (s)
  by_quality:                # overrides per input quality (cases sheet column quality)
    video: {lean_weight: 1.0e-2, forefoot_lift_m: 0.04} # noisier pose: more trust in the lean prior, a higher forefoot trigger (config/README.md)

qc:
  strict: false              # true: stop the run at the first failed quality gate (README, "Quality gates")

gates:                       # consistency gates and glitch repair (README, "Quality gates")
  ic_sole_height_m: 0.1      # at IC the injured foot's lowest sole point is at most this above the ground (m)
  ic_speed_ratio_max: 1.0    # ... and slowing: its speed after IC over its speed before stays below this
  by_quality:                # the ic_ gates per input quality (a video track's feet float and sink by centimetres)
    video: {ic_sole_height_m: 0.2, ic_speed_ratio_max: 2.0}
  plate_cop_distance_m: 0.05 # a plate's COP lies within this of the sole of the foot it loads (m)
  impulse_warn_fraction: 0.1 # measured impulse against the momentum change: warn beyond this fraction ...
  impulse_fail_fraction: 0.3 # ... and refuse beyond this
  glitch_max_frames: 3       # a jump beyond the angular-velocity bound that returns within this many frames is a glitch ...
  glitch_max_effect_pct_bwh: 1.0 # ... repaired (interpolated) when its effect on knee and ankle moments is below this (% BW x height)
figures:
  svg: false                 # true: every figure also as SVG beside its PNG (config/README.md)

newton_euler:
  engine_tolerance: 1.0e-6   # Pinocchio vs MuJoCo joint moments: relative, and N m
  cop_shift_m: 0.02          # COP sensitivity band: moments with the COP moved this far AP and ML (m)

conventions:
  moment_convention: external  # external (ACL literature: external knee abduction + = valgus loading) | internal
  moment_frame: jcs            # jcs (Grood and Suntay joint coordinate system) | distal (the distal segment's frame)

simulation:
  kp_per_s: 2000.0               # T = Kv (Kp (desired - angle) - angular velocity)
  kv_Nm_s_per_rad: 10000.0
  damping_Nm_s_per_rad: 1.0      # linear torsional damping
  overrides: {}                  # per coordinate, e.g. {right_knee_flexion: {kp_per_s: 3000}}
  timestep_s: 0.001              # integration step (s)
  moment_smoothing_window_s: 0.02  # weighted-average filter of the moments (s)
  sweep_kp_per_s: [250.0, 500.0, 1000.0, 2000.0, 4000.0]       # gain study (snakemake gain_study)
  sweep_kv_Nm_s_per_rad: [1000.0, 3000.0, 10000.0, 30000.0]

benchmark:                       # snakemake --cores 2 benchmark (not part of the default run)
  scale_cases: [10, 50, 200]     # scale runs: this many copies of the sample case
  sample_case: cmu_127_13        # copied in the scale runs; its stages are timed
  repeats: 15                    # timings of the stages: the fastest of this many
  trial_lengths_s: [5, 20, 60]   # the GRF estimate timed on synthetic running trials this long
  trial_rate_hz: 120             # their pose frame rate
  trial_search_s: [5, 20]        # also timed with the GCV weight and the take-off search
  long_case_s: 60                # the sample case looped to this long (s) and built whole (0: skip)

uncertainty:                     # bands of the knee and ankle moments (aclmoments.studies.uncertainty)
  draws: 20                      # perturbed re-runs per case with every error source (200 for a paper)
  batch_size: 20                 # draws per job (a cluster runs the batches in parallel)
  share_draws: 8                 # draws per one-source batch of the variance shares
  body_variants: 5               # body models per case; draw k uses variant k mod this
  seed: 20240                    # draw k of case c: default_rng([seed, crc32(c), stream, k])
  body_mass_sd_percent: 5.0      # SD of the body mass error (%, normal, limited to 3 SD)
  ic_frames: 1                   # IC moved by -ic_frames..+ic_frames pose frames (uniform)
  cop_shift_m: 0.02              # injured foot's COP moved uniformly in +- this AP and ML (m)
  cutoff_factor: [0.75, 1.25]    # Butterworth cutoff scaled uniformly in this range
  window_s: [-0.05, 0.3]         # stored window after IC (s)
  coverage_window_s: [0.0, 0.15] # coverage of the truth over this window after IC (s)
  coverage_target: 0.85          # fraction of the truth's samples inside the 90 % band
  calibration_file: data/calibration/estimator_residuals.parquet # the validation draws' error curves (config/README.md); null: no calibrated bands
  calibration_pool_s: 0.025      # calibrated bands: the error percentiles at a time pool the draws' errors this close to it (s)
  calibration_widening: transfer # calibrated bands: widened about their median so that every design held out in turn reaches coverage_target (config/README.md), or a factor

groundtruth:                     # snakemake --cores 2 groundtruth (not part of the default run)
  mass_mismatch_percent: 15.0    # truth body's segment masses off de Leva's by up to this (%)
  length_mismatch_m: 0.015       # truth body's segment lengths off de Leva's proportions by up to this (m)
  qualities:                     # pose error of a capture (see aclmoments.groundtruth.degrade)
    lab: {rate_hz: 200.0, drift_deg: 1.0, drift_m: 0.003, drift_time_s: 0.2, frame_noise_deg: 0.3, frame_noise_m: 0.001, jitter_s: 0.0, skeleton_error_m: 0.01}
    markerless: {rate_hz: 60.0, drift_deg: 4.0, drift_m: 0.01, drift_time_s: 0.3, frame_noise_deg: 1.0, frame_noise_m: 0.003, jitter_s: 0.0, skeleton_error_m: 0.02}
    video: {rate_hz: 50.0, drift_deg: 3.0, drift_m: 0.02, drift_time_s: 0.25, frame_noise_deg: 2.0, frame_noise_m: 0.01, jitter_s: 0.004, skeleton_error_m: 0.02}
  cases:                         # the shipped cases (copied to data/raw/<design>/)
    - {case_id: lab_cut_lab, design: lab_cut, quality: lab, draw: 0}
    - {case_id: lab_cut_video, design: lab_cut, quality: video, draw: 0}
    - {case_id: L1, design: L1, quality: video, draw: 0, paper_reference: L1}
    - {case_id: L2, design: L2, quality: video, draw: 0, paper_reference: L2}
    - {case_id: L3, design: L3, quality: video, draw: 0, paper_reference: L3}
    - {case_id: drop_landing_lab, design: drop_landing, quality: lab, draw: 0}
    - {case_id: stick_landing_lab, design: stick_landing, quality: lab, draw: 0}

validation:                      # snakemake --cores 2 validation (not part of the default run)
  designs: [L1, L2, L3, lab_cut, drop_landing, stick_landing, bilateral_drop, other_foot_midstance, heel_strike_cut, forefoot_landing]
  qualities: [lab, video]
  draws: 20                      # pose files per design and quality, each with its own seed
  first_seed: 1000               # draw k has seed first_seed + k (the shipped cases use 0)
  cutoff_hz: {video: 6.0}        # smoothing cutoff per quality (Hz); others: kinematics.smoothing
