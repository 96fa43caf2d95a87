"""Snakemake script of rule kinematics: pose.parquet -> kinematics.parquet."""

from aclmoments import io, runlog
from aclmoments.kinematics import case_kinematics

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case = sm.params.case
pose, pose_meta = io.read_table(sm.input.pose)
kin, info, window = case_kinematics(
    pose,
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
    frame=pose_meta.get("frame", io.WORLD_FRAME),
    params={
        "analysis_rate_hz": sm.params.analysis_rate_hz,
        "smoothing": sm.params.smoothing,
        "case_cutoff_hz": case["smoothing_cutoff_hz"],
        "window_s": list(window) if window else None,
    },
    extra={"smoothing_info": info, "skeleton": pose_meta.get("skeleton", {})},
    code=sm.params.code,
)
