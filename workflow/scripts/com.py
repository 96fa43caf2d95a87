"""Snakemake script of rule com: model.xml + kinematics.parquet -> com.parquet."""

from aclmoments import engines, io, runlog
from aclmoments.com import com_kinematics, state_arrays

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
kin, kin_meta = io.read_table(sm.input.kinematics)
mj, pm, cmap = engines.load_model(sm.input.model)
q, v, a = state_arrays(kin)
table = com_kinematics(
    pm, cmap, engines.pinocchio_body_joints(mj, pm), kin["time_s"].to_numpy(), q, v, a
)
io.write_table(
    table,
    sm.output.com,
    case_id=case["case_id"],
    stage="com",
    frame=kin_meta.get("frame", io.WORLD_FRAME),
    params=case,
    extra={"total_mass_kg": float(sum(mj.body_mass))},
    code=sm.params.code,
)
