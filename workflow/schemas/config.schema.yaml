$schema: "https://json-schema.org/draft/2020-12/schema"
description: Workflow configuration (config/config.yaml). Every key is documented in config/README.md.
type: object
additionalProperties: false
properties:
  cases:
    type: string
    description: Path of the cases sheet (TSV), relative to the working directory.
    default: config/cases.tsv
  preset_dirs:
    type: array
    description: Extra directories searched for skeleton presets and keypoint sets (*.yaml) before the packaged ones.
    items: {type: string}
    default: []
  import:
    type: object
    description: Pose-track import.
    additionalProperties: false
    default: {}
    properties:
      fold_warn_m:
        type: number
        description: Warn when folded BVH joints move a joint centre or end point of a rigid segment by more than this (m).
        exclusiveMinimum: 0
        default: 0.02
      keypoints:
        type: object
        description: Inverse kinematics of trc and keypoints cases (aclmoments.estimation.keypoint_import).
        additionalProperties: false
        default: {}
        properties:
          max_gap_s:
            type: number
            description: Longest run of missing samples of a keypoint that is filled by interpolation (s); a longer run stops the case.
            minimum: 0
            default: 0.1
          ik_max_iterations:
            type: integer
            description: Levenberg-Marquardt iterations per frame at most (the first frame of a pass gets four times as many).
            minimum: 1
            default: 50
          ik_tolerance:
            type: number
            description: A frame has converged when no coordinate changes by more than this in an iteration (rad or m).
            exclusiveMinimum: 0
            default: 0.001
          regularisation_m_per_rad:
            type: number
            description: Weight of the pull of unobserved coordinates to neutral (m/rad - one radian costs as much as a keypoint this far from its place).
            exclusiveMinimum: 0
            default: 0.01
          observability_tolerance:
            type: number
            description: A direction of the coordinates whose singular value of the column-scaled keypoint Jacobian is below this fraction of the largest counts as unobserved (its coordinates are regularised).
            exclusiveMinimum: 0
            maximum: 1
            default: 0.01
          outlier_factor:
            type: number
            description: A keypoint whose fit residual in a frame exceeds this many times its median over the frames (and outlier_min_mm) is left out of that frame's fit (logged and flagged).
            exclusiveMinimum: 1
            default: 4
          outlier_min_mm:
            type: number
            description: Smallest residual that counts as an outlier (mm).
            exclusiveMinimum: 0
            default: 30
          residual_warn_mm:
            type: number
            description: QC gate ik_residual warns when the RMS fit residual of the worst keypoint exceeds this (mm).
            exclusiveMinimum: 0
            default: 30
          residual_fail_mm:
            type: number
            description: QC gate ik_residual fails the import beyond this (mm).
            exclusiveMinimum: 0
            default: 100
  kinematics:
    type: object
    description: Smoothing and differentiation of the pose track.
    additionalProperties: false
    default: {}
    properties:
      analysis_rate_hz:
        type: number
        description: Sample rate of kinematics.parquet and every later stage (Hz).
        exclusiveMinimum: 0
        maximum: 20000
        default: 1000
      smoothing:
        type: object
        additionalProperties: false
        default: {}
        properties:
          method:
            type: string
            description: One filter for all signals of a case.
            enum: [butterworth, wma, gcv_spline, none]
            default: butterworth
          butterworth:
            type: object
            additionalProperties: false
            default: {}
            properties:
              order:
                type: integer
                description: Order of the single-pass filter (the zero-lag result has twice this order).
                minimum: 1
                maximum: 8
                default: 2
              cutoff_hz:
                type: number
                description: Cutoff (-3 dB of the combined forward-backward response), Hz.
                exclusiveMinimum: 0
                default: 10.0
              cutoff_selection:
                type: string
                description: "'fixed' uses cutoff_hz; 'winter' chooses one cutoff per case by residual analysis."
                enum: [fixed, winter]
                default: fixed
          winter:
            type: object
            additionalProperties: false
            default: {}
            properties:
              min_cutoff_hz: {type: number, exclusiveMinimum: 0, default: 1.0, description: Lowest cutoff tried (Hz).}
              max_cutoff_hz: {type: number, exclusiveMinimum: 0, default: 20.0, description: Highest cutoff tried (Hz), at most 0.45 of the pose rate.}
              step_hz: {type: number, exclusiveMinimum: 0, default: 0.5, description: Step of the cutoff grid (Hz).}
          wma:
            type: object
            additionalProperties: false
            default: {}
            properties:
              window_s:
                type: number
                description: Width of the weighted moving average (s), rounded to an odd number of samples.
                exclusiveMinimum: 0
                default: 0.05
              weights:
                type: string
                enum: [triangular, uniform]
                default: triangular
  body_model:
    type: object
    description: The 16-segment model files.
    additionalProperties: false
    default: {}
    properties:
      inertia_source:
        type: string
        description: Moments of inertia from de Leva's radii of gyration or from the Hanavan-style solids.
        enum: [de_leva, solids]
        default: de_leva
      timestep_s:
        type: number
        description: Simulation time step written into the MJCF files (s).
        exclusiveMinimum: 0
        maximum: 0.01
        default: 0.001
      contact_friction:
        type: number
        description: Sliding friction coefficient of the foot-ground contact (contact variant).
        minimum: 0
        default: 1.0
      contact_radius_m:
        type: number
        description: Radius of the four contact spheres under each foot (contact variant), m.
        exclusiveMinimum: 0
        maximum: 0.1
        default: 0.02
  grf:
    type: object
    description: Ground reaction force, contact phases and centre of pressure.
    additionalProperties: false
    default: {}
    properties:
      height_threshold_m:
        type: number
        description: A sole point within this height of the ground can be in contact (m).
        exclusiveMinimum: 0
        default: 0.06
      speed_threshold_m_s:
        type: number
        description: A sole point slower than this can be in contact (m/s).
        exclusiveMinimum: 0
        default: 1.0
      min_contact_s:
        type: number
        description: Shorter detected contacts are dropped (s).
        minimum: 0
        default: 0.03
      min_gap_s:
        type: number
        description: Shorter gaps between detected contacts are filled (s).
        minimum: 0
        default: 0.02
      ground_height_m:
        type: ["number", "null"]
        description: Height of the ground (m); null takes the lowest sole point of the trial.
        default: null
      cop_method:
        type: string
        description: Default centre-of-pressure method; a case can choose its own.
        enum: [foot_point, angular_momentum, sole_weighted, contact_points]
        default: angular_momentum
      cop_start_fraction:
        type: number
        description: foot_point method, COP at contact start along heel (0) to toe (1).
        minimum: 0
        maximum: 1
        default: 0.0
      cop_end_fraction:
        type: number
        description: foot_point method, COP at contact end along heel (0) to toe (1).
        minimum: 0
        maximum: 1
        default: 1.0
      forefoot_lift_m:
        type: number
        description: the prior COP progression of the angular_momentum and contact_points methods, a contact that begins with the heel at least this much above its flat posture (heel over forefoot height, less its median over the contact) is borne on the forefoot until the heel comes down (m); 0 turns this off.
        minimum: 0
        default: 0.03
      min_vertical_force_bw:
        type: number
        description: angular_momentum method, below this vertical force (body weights) fall back to foot_point.
        minimum: 0
        default: 0.1
      estimator:
        type: string
        description: GRF estimate - consistent (regularised least-squares fit of the COM trajectory, ballistic in flight, F_z >= 0) or newton_filtered (the paper's M (a_G - g) of the filtered kinematics).
        enum: [consistent, newton_filtered]
        default: consistent
      consistent_knot_s:
        type: number
        description: consistent estimator, spacing of the force knots (s).
        exclusiveMinimum: 0
        default: 0.005
      consistent_smoothing:
        type: [number, string]
        description: consistent estimator, weight of the force roughness penalty (m^2 per BW^2 per fitted pose frame), or "gcv" (chosen per case by generalised cross-validation), or "discrepancy" (chosen per case so that the fit leaves residuals at the COM noise measured in flight).
        pattern: "^(gcv|discrepancy)$"
        minimum: 0
        default: 1.0e-2
      consistent_smoothing_fallback:
        type: number
        description: consistent estimator with consistent_smoothing discrepancy, the weight of a case whose record has too little flight to measure the noise (m^2 per BW^2 per fitted pose frame; flagged in the GRF metadata).
        minimum: 0
        default: 1.0e-2
      lean_weight:
        type: number
        description: consistent estimator, weight of the lean prior on the horizontal force (m^2 per BW^2 per fitted pose frame; 0 - none). The prior is a force from the support point through the COM (no rate of angular momentum about the COM).
        minimum: 0
        default: 1.0e-3
      consistent_impact_s:
        type: number
        description: consistent estimator, the roughness penalty is relieved over this long after the start of each loaded interval (s; the impact transient).
        minimum: 0
        default: 0.04
      consistent_impact_relief:
        type: number
        description: consistent estimator, factor on the roughness penalty inside the impact window (1 - no relief).
        exclusiveMinimum: 0
        maximum: 1
        default: 0.01
      double_support:
        type: string
        description: How double support shares the total force - contact_points (a non-negative least-squares split over the sole points of both feet, each inside its friction cone, weighted by the point's height above the lowest sole point and balancing the rate of angular momentum to its flight noise), lever (each foot's contact weight over its horizontal distance to the COM, ramped in and out over share_ramp_s) or ramp (a linear transfer over the double-support interval).
        enum: [contact_points, lever, ramp]
        default: contact_points
      contact_height_scale_m:
        type: number
        description: contact_points split (and COP method), a sole point this much higher than the lowest sole point in contact has its load's prior SD cut by a factor e (m).
        exclusiveMinimum: 0
        default: 0.01
      contact_cop_prior_sd_m:
        type: number
        description: contact_points split (and COP method), the SD of each loaded foot's COP about the heel-to-toe progression of the foot_point method (cop_start_fraction to cop_end_fraction over the contact) where the rate of angular momentum does not decide it (m); 0 leaves the COP to the heights of the sole points alone.
        minimum: 0
        default: 0.03
      share_ramp_s:
        type: number
        description: lever rule, a foot's weight rises over this long after its contact starts and falls over this long before it ends (s).
        exclusiveMinimum: 0
        default: 0.02
      ic_lead_frames:
        type: number
        description: The injured foot's stance (and the fit's loaded interval) starts this many pose frames before IC - the contact began after the last frame seen in flight.
        minimum: 0
        default: 1.0
      by_quality:
        type: object
        description: Overrides of grf keys per input quality (the cases sheet's quality column), e.g. video - {lean_weight - 0.01}.
        additionalProperties:
          type: object
        default: {video: {lean_weight: 1.0e-2, forefoot_lift_m: 0.04}}
      cop_prior_sd_m:
        type: number
        description: angular_momentum method with cop_offset_order null, SD of the foot-point COP as a prior (m); the COP is the precision-weighted mean of the foot point and the angular-momentum COP, whose SD is the flight noise of the rate of angular momentum over F_z (0 - the angular-momentum COP alone).
        minimum: 0
        default: 0.1
      cop_offset_order:
        type: ["integer", "null"]
        description: angular_momentum method in single support, the order of the polynomial in time (per contact and horizontal axis) by which the COP departs from the foot-point progression, fitted to the angular-momentum COP over the whole contact (precision F_z^2 over the flight noise of the rate of angular momentum squared); null - the per-sample average with the foot point of cop_prior_sd_m.
        minimum: 0
        maximum: 5
        default: 2
      cop_offset_prior_sd_m:
        type: number
        description: angular_momentum method with cop_offset_order, the prior SD of each coefficient of the COP's offset from the foot-point progression (m).
        exclusiveMinimum: 0
        default: 0.015
      free_moment_limit_m:
        type: number
        description: angular_momentum method, the free moment is kept within this many metres times the vertical force (torsional friction of the sole; clipped samples flagged).
        minimum: 0
        default: 0.01
      takeoff:
        type: string
        description: consistent estimator, how the injured foot's stance ends - force (the force and height rule, refined on the fitted force) or fit (the candidate end with the best generalised cross-validation score of the fit).
        enum: [force, fit]
        default: force
      takeoff_rise_s:
        type: number
        description: While the other foot is down, the injured foot's stance ends only where its lowest sole point leaves the contact band (height_threshold_m) within this long after the end (s); a foot that stays on the ground stays in stance.
        exclusiveMinimum: 0
        default: 0.1
      stance_end_force_bw:
        type: number
        description: The injured foot's stance ends where the averaged Newton vertical force stays below this (body weights).
        minimum: 0
        default: 0.05
      stance_force_window_s:
        type: number
        description: Width of the centred average of the Newton vertical force for the stance end (s).
        exclusiveMinimum: 0
        default: 0.05
      stance_rise_m:
        type: number
        description: The stance also ends where the foot's lowest sole point rises this far above the ground (m).
        exclusiveMinimum: 0
        default: 0.15
      friction_mu:
        type: number
        description: Friction coefficient of the cone |F_h| <= mu F_z that the GRF is kept in (clipped samples flagged).
        exclusiveMinimum: 0
        default: 1.0
      ic_peak_window_s:
        type: number
        description: Tables flag a peak this close to initial contact (s).
        minimum: 0
        default: 0.02
      method:
        type: string
        description: measured - a case with a force_file takes its moments from the measured force (the Newton's-law estimate is still computed and scored); estimate - always the estimate.
        enum: [measured, estimate]
        default: measured
      measured_cutoff_hz:
        type: ["number", "null"]
        description: Low-pass cutoff of the measured force (Hz); null takes the case's kinematics cutoff.
        exclusiveMinimum: 0
        default: null
      contact_threshold_N:
        type: number
        description: A measured vertical force above this is contact (N); below it the load is zero.
        minimum: 0
        default: 20.0
  qc:
    type: object
    description: Quality gates (results/tables/qc.md; the gates and their thresholds are in the README).
    additionalProperties: false
    default: {}
    properties:
      strict:
        type: boolean
        description: Stop the run at the first case with a failed physics gate (off - flag the case in qc.md and on its figures, and go on).
        default: false
  gates:
    type: object
    description: Consistency gates of the initial contact and of a measured force (loads stage), and the repair of glitches of light segments (import); README "Quality gates".
    additionalProperties: false
    default: {}
    properties:
      ic_sole_height_m:
        type: number
        description: At the initial contact the injured foot's lowest sole point lies at most this far above the ground (the 5th percentile of both feet's lowest sole point), else the case is refused (m; shipped cases 0.00-0.07 m).
        exclusiveMinimum: 0
        default: 0.1
      ic_speed_ratio_max:
        type: number
        description: At the initial contact the foot is slowing - the mean speed of its lowest sole point over the 50 ms after IC over that over the 50 ms before stays below this, else the case is refused (ratio; shipped cases 0.16-0.83).
        exclusiveMinimum: 0
        default: 1.0
      by_quality:
        type: object
        description: Overrides of the ic_ gates per input quality (the cases sheet's quality column) - a video track's feet float and sink by centimetres and its 50 Hz speeds are noisy (validation draws, 20 per quality - lab heights at IC 0.005-0.05 m and speed ratios 0.25-0.58, video 0.00-0.14 m and 0.24-1.35; the injured side swapped on drop_landing_lab - 0.34 m and 0.93).
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            ic_sole_height_m:
              type: number
              exclusiveMinimum: 0
            ic_speed_ratio_max:
              type: number
              exclusiveMinimum: 0
        default: {video: {ic_sole_height_m: 0.2, ic_speed_ratio_max: 2.0}}
      plate_cop_distance_m:
        type: number
        description: A measured foot's centre of pressure lies within this of that foot's sole outline while loaded (force-weighted mean), else the case is refused (m; bmc_running 0.0003 m, swapped 0.45 m).
        exclusiveMinimum: 0
        default: 0.05
      impulse_warn_fraction:
        type: number
        description: Warn when the measured impulse with gravity differs from the motion's momentum change over the injured foot's measured stance by more than this fraction of the measured impulse (bmc_running 0.02).
        exclusiveMinimum: 0
        default: 0.1
      impulse_fail_fraction:
        type: number
        description: Refuse the case beyond this fraction (see impulse_warn_fraction).
        exclusiveMinimum: 0
        default: 0.3
      glitch_max_frames:
        type: integer
        description: A jump beyond the angular-velocity bound that returns within this many pose frames is a glitch; glitches of a segment whose effect on the knee and ankle moments stays below glitch_max_effect_pct_bwh are interpolated (frames).
        minimum: 0
        default: 3
      glitch_max_effect_pct_bwh:
        type: number
        description: Largest bound on a glitch's effect on the knee and ankle moments for which it is repaired - the displaced segments' weight times their displacement, over body weight times height (% BW x height); heavier glitches and glitches of segments below a knee or ankle refuse the case.
        minimum: 0
        default: 1.0
  figures:
    type: object
    description: Figure files.
    additionalProperties: false
    default: {}
    properties:
      svg:
        type: boolean
        description: Write every figure also as SVG (text kept as text, editable) beside its PNG, which makes a figure job a quarter to a half longer; off - PNG only.
        default: false
  newton_euler:
    type: object
    description: Inverse-dynamics cross-check.
    additionalProperties: false
    default: {}
    properties:
      engine_tolerance:
        type: number
        description: Largest allowed difference between Pinocchio and MuJoCo joint moments (relative, and N m).
        exclusiveMinimum: 0
        default: 1.0e-6
      cop_shift_m:
        type: number
        description: COP sensitivity band of the moments - the COP moved this far antero-posterior and medio-lateral (m).
        minimum: 0
        default: 0.02
  conventions:
    type: object
    description: Sign convention and projection frame of the published knee and ankle moments.
    additionalProperties: false
    default: {}
    properties:
      moment_convention:
        type: string
        description: external (ACL literature - external knee abduction moment + = valgus loading, external internal-rotation moment + = internal-rotation loading) or internal (proximal on distal, + increases the angle).
        enum: [external, internal]
        default: external
      moment_frame:
        type: string
        description: jcs (Grood and Suntay joint coordinate system axes) or distal (the distal segment's axes).
        enum: [jcs, distal]
        default: jcs
  benchmark:
    type: object
    description: The workflow benchmark (snakemake --cores 2 benchmark, outside the default run).
    additionalProperties: false
    default: {}
    properties:
      scale_cases:
        type: array
        description: Numbers of copies of the sample case in the scale runs.
        items: {type: integer, minimum: 1}
        minItems: 2
        default: [10, 50, 200]
      sample_case:
        type: string
        description: The case whose copies the scale runs use and on which the stages are timed.
        default: cmu_127_13
      repeats:
        type: integer
        description: Repeats of each timing of a stage against its engine (the fastest counts).
        minimum: 1
        default: 15
      trial_lengths_s:
        type: array
        description: Lengths (s) of the synthetic running trials on which the GRF estimate is timed.
        items: {type: number, exclusiveMinimum: 0}
        default: [5, 20, 60]
      trial_rate_hz:
        type: number
        description: Pose frame rate (Hz) of those trials.
        exclusiveMinimum: 0
        default: 120
      trial_search_s:
        type: array
        description: Lengths (s) of the trials also timed with the GCV weight and the take-off search.
        items: {type: number, exclusiveMinimum: 0}
        default: [5, 20]
      long_case_s:
        type: number
        description: Length (s) to which the sample case (a BVH case) is looped for a whole build of one long trial (0 skips it).
        minimum: 0
        default: 60
  simulation:
    type: object
    description: MuJoCo tracking simulation with net-muscle-torque motors at knees and ankles.
    additionalProperties: false
    default: {}
    properties:
      kp_per_s:
        type: number
        description: Kp of T = Kv (Kp (desired - angle) - angular velocity), 1/s.
        exclusiveMinimum: 0
        default: 2000.0
      kv_Nm_s_per_rad:
        type: number
        description: Kv of the control law, N m s/rad.
        exclusiveMinimum: 0
        default: 10000.0
      damping_Nm_s_per_rad:
        type: number
        description: Linear torsional damping of the motor joints, N m s/rad.
        minimum: 0
        default: 1.0
      overrides:
        type: object
        description: "Per-coordinate gains, e.g. {right_knee_flexion: {kp_per_s: 3000}}."
        default: {}
      timestep_s:
        type: number
        description: Integration step (s); the kinematics' sample interval divided by a whole number.
        exclusiveMinimum: 0
        maximum: 0.005
        default: 0.001
      moment_smoothing_window_s:
        type: number
        description: Width of the weighted-average (triangular) filter of the moments (s).
        exclusiveMinimum: 0
        default: 0.02
      sweep_kp_per_s:
        type: array
        description: Kp values of the gain study (1/s).
        items: {type: number, exclusiveMinimum: 0}
        default: [250.0, 500.0, 1000.0, 2000.0, 4000.0]
      sweep_kv_Nm_s_per_rad:
        type: array
        description: Kv values of the gain study (N m s/rad).
        items: {type: number, exclusiveMinimum: 0}
        default: [1000.0, 3000.0, 10000.0, 30000.0]
  validation:
    type: object
    description: The validation draws (snakemake --cores 2 validation).
    additionalProperties: false
    default: {}
    properties:
      designs:
        type: array
        description: Designs (in src/aclmoments/data/groundtruth_designs.yaml) to validate on.
        items: {type: string}
        default: [L1, L2, L3, lab_cut, drop_landing, stick_landing, bilateral_drop, other_foot_midstance, heel_strike_cut, forefoot_landing]
      qualities:
        type: array
        description: Input qualities (keys of groundtruth.qualities) to validate at.
        items: {type: string}
        default: [lab, video]
      draws:
        type: integer
        description: Pose files per design and quality, each with its own seed.
        minimum: 1
        default: 20
      first_seed:
        type: integer
        description: Seed of draw 0 (draw k has first_seed + k).
        minimum: 0
        default: 1000
      cutoff_hz:
        type: object
        description: Smoothing cutoff per quality (Hz); qualities not listed use the kinematics.smoothing settings.
        additionalProperties: {type: number, exclusiveMinimum: 0}
        default: {video: 6.0}
  uncertainty:
    type: object
    description: Uncertainty bands of the knee and ankle moments (aclmoments.studies.uncertainty; config/README.md).
    additionalProperties: false
    default: {}
    properties:
      draws:
        type: integer
        description: Perturbed re-runs per case with every error source.
        minimum: 2
        default: 20
      batch_size:
        type: integer
        description: Draws per job.
        minimum: 1
        default: 20
      share_draws:
        type: integer
        description: Draws per one-source batch of the variance shares.
        minimum: 2
        default: 8
      body_variants:
        type: integer
        description: Body models per case; draw k uses variant k mod body_variants.
        minimum: 1
        default: 5
      seed:
        type: integer
        description: Seed of the draws (with the case id, the batch stream and the draw index).
        minimum: 0
        default: 20240
      body_mass_sd_percent:
        type: number
        description: Standard deviation of the body mass error (%).
        minimum: 0
        maximum: 30
        default: 5.0
      ic_frames:
        type: integer
        description: Initial contact moved by up to this many pose frames either way.
        minimum: 0
        default: 1
      cop_shift_m:
        type: number
        description: COP of the injured foot moved uniformly within +- this antero-posterior and medio-lateral (m).
        minimum: 0
        default: 0.02
      cutoff_factor:
        type: array
        description: Range of the factor on the Butterworth cutoff (uniform).
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 2
        default: [0.75, 1.25]
      window_s:
        type: array
        description: Window after IC stored in the draw and band files (s).
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [-0.05, 0.3]
      coverage_window_s:
        type: array
        description: Window after the truth's IC over which the coverage is computed (s).
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: [0.0, 0.15]
      coverage_target:
        type: number
        description: Fraction of the truth's samples that should lie inside the 90 % band (the tables count the cases and designs that reach it; calibration_widening transfer widens the calibrated bands to it).
        minimum: 0
        maximum: 1
        default: 0.85
      calibration_file:
        type: ["string", "null"]
        description: Residual curves of the validation draws (the estimator's measured error, results/tables/estimator_residuals.parquet of the validation target, copied) that give the calibrated bands; null - no calibrated bands.
        default: data/calibration/estimator_residuals.parquet
      calibration_pool_s:
        type: number
        description: Calibrated bands - the error percentiles at each time after IC pool the validation draws' errors within this many seconds of it (0 - that time only).
        minimum: 0
        default: 0.025
      calibration_widening:
        description: Calibrated bands - the factor that spreads the error percentiles about their median, or transfer - the smallest factor (at least 1) with which every design of the calibration file, held out in turn, has the others' band hold coverage_target of its errors over coverage_window_s.
        type: [number, string]
        pattern: "^transfer$"
        minimum: 1
        default: transfer
  groundtruth:
    type: object
    description: The ground-truth generator (snakemake --cores 2 groundtruth).
    additionalProperties: false
    default: {}
    properties:
      mass_mismatch_percent:
        type: number
        description: Segment masses of every truth body off de Leva's by up to this percentage (renormalised to the body mass).
        minimum: 0
        maximum: 50
        default: 15.0
      length_mismatch_m:
        type: number
        description: Segment lengths (and hip centres) of every truth body off de Leva's proportions by up to this (m).
        minimum: 0
        maximum: 0.1
        default: 0.015
      qualities:
        type: object
        description: "Input qualities: name -> {rate_hz, drift_deg, drift_m, drift_time_s, frame_noise_deg, frame_noise_m, jitter_s, skeleton_error_m} (aclmoments.groundtruth.degrade.Quality)."
        additionalProperties:
          type: object
          required: [rate_hz]
          additionalProperties: false
          properties:
            rate_hz: {type: number, exclusiveMinimum: 0}
            drift_deg: {type: number, minimum: 0}
            drift_m: {type: number, minimum: 0}
            drift_time_s: {type: number, exclusiveMinimum: 0}
            frame_noise_deg: {type: number, minimum: 0}
            frame_noise_m: {type: number, minimum: 0}
            jitter_s: {type: number, minimum: 0}
            skeleton_error_m: {type: number, minimum: 0}
        default:
          lab: {rate_hz: 200.0, drift_deg: 1.0, drift_m: 0.003, drift_time_s: 0.2, frame_noise_deg: 0.3, frame_noise_m: 0.001, jitter_s: 0.0, skeleton_error_m: 0.01}
          markerless: {rate_hz: 60.0, drift_deg: 4.0, drift_m: 0.01, drift_time_s: 0.3, frame_noise_deg: 1.0, frame_noise_m: 0.003, jitter_s: 0.0, skeleton_error_m: 0.02}
          video: {rate_hz: 50.0, drift_deg: 3.0, drift_m: 0.02, drift_time_s: 0.25, frame_noise_deg: 2.0, frame_noise_m: 0.01, jitter_s: 0.004, skeleton_error_m: 0.02}
      cases:
        type: array
        description: "Cases to write: {case_id, design (in src/aclmoments/data/groundtruth_designs.yaml), quality, draw (seed of the pose error), paper_reference}."
        items:
          type: object
          required: [case_id, design, quality]
          additionalProperties: false
          properties:
            case_id: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
            design: {type: string}
            quality: {type: string}
            draw: {type: integer, minimum: 0, default: 0}
            paper_reference: {type: string, enum: [L1, L2, L3]}
        default:
          - {case_id: lab_cut_lab, design: lab_cut, quality: lab, draw: 0}
          - {case_id: lab_cut_video, design: lab_cut, quality: video, draw: 0}
          - {case_id: L1, design: L1, quality: video, draw: 0, paper_reference: L1}
          - {case_id: L2, design: L2, quality: video, draw: 0, paper_reference: L2}
          - {case_id: L3, design: L3, quality: video, draw: 0, paper_reference: L3}
          - {case_id: drop_landing_lab, design: drop_landing, quality: lab, draw: 0}
          - {case_id: stick_landing_lab, design: stick_landing, quality: lab, draw: 0}
