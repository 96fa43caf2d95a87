$schema: "https://json-schema.org/draft/2020-12/schema"
description: One row of the cases sheet (config/cases.tsv). Every column is documented in config/README.md.
type: object
additionalProperties: false
properties:
  case_id:
    type: string
    description: Unique name of the case; letters, digits, '_' and '-', at most 64 characters (it names files and directories).
    pattern: "^[A-Za-z0-9_-]+$"
    minLength: 1
    maxLength: 64
  pose_file:
    type: string
    description: Pose track, relative to the working directory (usually under data/raw/).
  format:
    type: string
    description: Format of the pose file (opensim - an IK motion .mot of the model in model_file; trc - an OpenSim marker file; keypoints - a CSV or .npz of 3-D keypoints; trc and keypoints are fitted by inverse kinematics).
    enum: [bvh, csv, opensim, trc, keypoints]
  skeleton_preset:
    type: string
    description: Skeleton preset naming the BVH joints (a file in the presets directories), or for trc and keypoints cases the keypoint set (smpl24, halpe26, coco17, h36m17, opencap_video, bmc_running or a user set), or auto to pick it from the hierarchy or the keypoint names; ignored for csv and opensim.
    default: auto
  model_file:
    type: string
    description: OpenSim model (.osim) of an opensim case, relative to the working directory.
  body_map:
    type: string
    description: Map from the OpenSim model's bodies to the 16 segments (a packaged map name or a YAML file); empty picks a packaged map from the body names.
  force_file:
    type: string
    description: Measured ground reaction force - an OpenSim external-loads .mot (with external_loads_file) or a .c3d with force platforms.
  external_loads_file:
    type: string
    description: OpenSim ExternalLoads .xml naming the body each force of force_file acts on.
  force_plate_feet:
    type: string
    description: Foot on each force platform of a .c3d force_file, e.g. 1:right,2:left; empty assigns each platform to the nearest foot.
    pattern: "^[0-9]+:(left|right)(,[0-9]+:(left|right))*$"
  reference_moments_file:
    type: string
    description: OpenSim inverse-dynamics result (.sto) to compare the measured-load moments with.
  metres_per_unit:
    type: number
    description: Length of one file unit in metres (bvh, keypoints; a trc file's header Units decide).
    exclusiveMinimum: 0
    maximum: 100
    default: 1.0
  up_axis:
    type: string
    description: Vertical axis of the file (bvh, trc, keypoints).
    enum: ["+x", "-x", "+y", "-y", "+z", "-z"]
    default: "+y"
  frame_rate_hz:
    type: number
    description: Overrides the frame rate of the file (Hz); empty keeps the file's.
    exclusiveMinimum: 0
    maximum: 100000
  drop_first_frame:
    type: boolean
    description: Frame 0 is an artificial T-pose to drop.
    default: false
  body_mass_kg:
    type: number
    description: Body mass (kg); an opensim case may leave it empty to take the model's mass.
    minimum: 20
    maximum: 250
  height_m:
    type: number
    description: Body height (m).
    minimum: 1.0
    maximum: 2.5
  sex:
    type: string
    description: Selects the male or female anthropometric table.
    enum: [male, female]
  injured_side:
    type: string
    description: Side of the injured (analysed) leg.
    enum: [left, right]
  ic_time_s:
    type: number
    description: Initial contact of the injured foot, in the pose file's time (s); empty to detect.
    minimum: 0
  contact_end_s:
    type: number
    description: End of the injured foot's first contact, in the pose file's time (s); empty to detect.
    minimum: 0
  cop_method:
    type: string
    description: Centre-of-pressure method of this case; empty takes config grf.cop_method.
    enum: [foot_point, angular_momentum, sole_weighted, contact_points]
  paper_reference:
    type: string
    description: The reference paper's case (Table 1) this case corresponds to, for side-by-side values.
    enum: [L1, L2, L3]
  truth_file:
    type: string
    description: Ground truth of a synthetic case (truth.parquet), relative to the working directory.
  quality:
    type: string
    description: Input quality whose pose error the uncertainty draws use (amplitudes in config groundtruth.qualities); empty - the groundtruth section's quality of a shipped truth case, else lab at a frame_rate_hz of 100 Hz or more, video otherwise.
    enum: [lab, markerless, video]
  smoothing_cutoff_hz:
    type: number
    description: Butterworth cutoff of this case (Hz), overriding config kinematics.smoothing.butterworth.cutoff_hz (e.g. lower for video-rate input).
    exclusiveMinimum: 0
  window_start_s:
    type: number
    description: Start of the analysis window in the pose file's time (s); empty for the whole track.
    minimum: 0
  window_end_s:
    type: number
    description: End of the analysis window (s); empty for the whole track.
    exclusiveMinimum: 0
  source:
    type: string
    description: Where the data come from, and notes (free text).
    default: ""
required: [case_id, pose_file, format, height_m, sex, injured_side]
allOf:
  - if:
      properties:
        format:
          const: opensim
    then:
      required: [model_file]
    else:
      required: [body_mass_kg]
