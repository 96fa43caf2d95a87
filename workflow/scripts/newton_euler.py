"""Snakemake script of rule newton_euler: inverse dynamics -> newton_euler.parquet."""

from aclmoments import engines, io, runlog
from aclmoments.com import state_arrays
from aclmoments.inverse_dynamics import joint_moments_table, residual_summary
from aclmoments.loads import FootLoads

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case = sm.params.case
kin, kin_meta = io.read_table(sm.input.kinematics)
grf, _ = io.read_table(sm.input.grf)
com, _ = io.read_table(sm.input.com)
mj, pm, cmap = engines.load_model(sm.input.model)
table, agreement = joint_moments_table(
    mj,
    pm,
    cmap,
    kin["time_s"].to_numpy(),
    *state_arrays(kin),
    FootLoads.from_table(grf),
    tolerance=sm.params.tolerance,
)
log.info("case %s: Pinocchio vs MuJoCo inverse dynamics: %s", case["case_id"], agreement)
residuals = residual_summary(table, grf, float(com["com_z_m"].mean()))
log.info("case %s: root residuals over contact: %s", case["case_id"], residuals)
io.write_table(
    table,
    sm.output.newton_euler,
    case_id=case["case_id"],
    stage="newton_euler",
    frame=kin_meta.get("frame", io.WORLD_FRAME)
    + "; joint moments: generalised forces of the hinges, proximal on distal; "
    "residual: world frame, moment about the pelvis origin",
    params={"tolerance": sm.params.tolerance, "case": case},
    extra={"engine_agreement": agreement, "residuals": residuals},
    code=sm.params.code,
)
