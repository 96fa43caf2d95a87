"""Snakemake script of rule kinematics: the pose file -> pose.parquet (the track as read, in
model coordinates) -> kinematics.parquet (smoothed and differentiated on the analysis grid)."""

from aclmoments import io, runlog
from aclmoments.bvh import read_bvh
from aclmoments.kinematics import case_kinematics
from aclmoments.pose import import_bvh, load_preset, read_angle_csv
from aclmoments.qc import check_bvh_values, check_import

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, code = sm.params.case, sm.params.code
log.info("case %s: importing %s (%s)", case["case_id"], sm.input.pose, case["format"])
gates = []  # import gates: a failed one stops the case here, before any output
if case["format"] == "bvh":
    motion = read_bvh(sm.input.pose)
    gates = check_bvh_values(case, motion, source=sm.input.pose)
    track = import_bvh(
        motion,
        load_preset(case["skeleton_preset"], tuple(sm.params.preset_dirs)),
        metres_per_unit=float(case["metres_per_unit"]),
        up_axis=case["up_axis"],
        frame_rate_hz=case["frame_rate_hz"],
        drop_first_frame=bool(case["drop_first_frame"]),
        fold_warn_m=sm.params.fold_warn_m,
    )
else:
    track = read_angle_csv(sm.input.pose, frame_rate_hz=case["frame_rate_hz"])
track.quality["gates"] = check_import(case, track, source=sm.input.pose, before=gates)
import_fields = ("format", "skeleton_preset", "metres_per_unit", "up_axis", "frame_rate_hz")
io.write_table(
    track.data,
    sm.output.pose,
    case_id=case["case_id"],
    stage="import",
    frame=io.WORLD_FRAME,
    params={
        **{k: case[k] for k in (*import_fields, "drop_first_frame")},
        "fold_warn_m": sm.params.fold_warn_m,
    },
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
