"""Snakemake script of rule import_pose: pose file -> results/{case}/pose.parquet."""

from aclmoments import io, runlog
from aclmoments.bvh import read_bvh
from aclmoments.pose import import_bvh, load_preset, read_angle_csv

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case = sm.params.case
log.info("case %s: importing %s (%s)", case["case_id"], sm.input.pose, case["format"])
if case["format"] == "bvh":
    track = import_bvh(
        read_bvh(sm.input.pose),
        load_preset(case["skeleton_preset"], tuple(sm.params.preset_dirs)),
        metres_per_unit=float(case["metres_per_unit"]),
        up_axis=case["up_axis"],
        frame_rate_hz=case["frame_rate_hz"],
        drop_first_frame=bool(case["drop_first_frame"]),
        fold_warn_m=sm.params.fold_warn_m,
    )
else:
    track = read_angle_csv(sm.input.pose, frame_rate_hz=case["frame_rate_hz"])
io.write_table(
    track.data,
    sm.output.pose,
    case_id=case["case_id"],
    stage="import",
    frame=io.WORLD_FRAME,
    params={**case, "fold_warn_m": sm.params.fold_warn_m},
    extra={"skeleton": track.skeleton, "quality": track.quality},
    code=sm.params.code,
)
log.info("case %s: %d frames written to %s", case["case_id"], len(track.data), sm.output.pose)
