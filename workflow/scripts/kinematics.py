"""Snakemake script of rule kinematics: the pose file (BVH, CSV, or an OpenSim model and its
motion) -> pose.parquet (the track as read, in model coordinates) -> kinematics.parquet
(smoothed and differentiated on the analysis grid)."""

from aclmoments import io, runlog
from aclmoments.bvh import read_bvh
from aclmoments.inputs import read_case_pose
from aclmoments.kinematics import case_kinematics
from aclmoments.qc import check_bvh_values, check_import

#: Columns of the case's parameters that the smoothing and the import gates read (the rest
#: are the import's).
KINEMATICS_FIELDS = (
    "smoothing_cutoff_hz", "window_start_s", "window_end_s", "height_m", "ic_time_s",
    "contact_end_s",
)  # fmt: skip

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, code = sm.params.case, sm.params.code
log.info("case %s: importing %s (%s)", case["case_id"], sm.input.pose, case["format"])
gates = []  # import gates: a failed one stops the case here, before any output
if case["format"] == "bvh":
    gates = check_bvh_values(case, read_bvh(sm.input.pose), source=sm.input.pose)
# The files come from the rule's inputs; the sheet's columns from its parameters.
files = {"pose_file": sm.input.pose}
if case["format"] == "opensim":
    files["model_file"] = sm.input.opensim[0]
track = read_case_pose(
    {**case, **files},
    base_dir=".",
    preset_dirs=tuple(sm.params.preset_dirs),
    fold_warn_m=sm.params.fold_warn_m,
)
track.quality["gates"] = check_import(case, track, source=sm.input.pose, before=gates)
import_fields = [k for k in case if k not in ("case_id", *KINEMATICS_FIELDS)]
io.write_table(
    track.data,
    sm.output.pose,
    case_id=case["case_id"],
    stage="import",
    frame=io.WORLD_FRAME,
    params={**{k: case[k] for k in import_fields}, "fold_warn_m": sm.params.fold_warn_m},
    extra={"skeleton": track.skeleton, "quality": track.quality},
    code=code,
)
log.info("case %s: %d frames imported", case["case_id"], len(track.data))

kin, info, window = case_kinematics(
    track.data,
    analysis_rate_hz=sm.params.analysis_rate_hz,
    smoothing=sm.params.smoothing,
    cutoff_hz=case["smoothing_cutoff_hz"],
    window_start_s=case["window_start_s"],
    window_end_s=case["window_end_s"],
)
log.info("case %s: %s", case["case_id"], info)
io.write_table(
    kin,
    sm.output.kinematics,
    case_id=case["case_id"],
    stage="kinematics",
    frame=io.WORLD_FRAME,
    params={
        "analysis_rate_hz": sm.params.analysis_rate_hz,
        "smoothing": sm.params.smoothing,
        "case_cutoff_hz": case["smoothing_cutoff_hz"],
        "window_s": list(window) if window else None,
    },
    extra={"smoothing_info": info, "skeleton": track.skeleton},
    code=code,
)
