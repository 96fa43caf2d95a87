"""Snakemake script of rule grf: model, kinematics and COM -> grf.parquet."""

from aclmoments import engines, io, runlog
from aclmoments.com import state_arrays
from aclmoments.grf import GrfSettings, compute_grf, sole_trajectories

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case = sm.params.case
kin, kin_meta = io.read_table(sm.input.kinematics)
com, _ = io.read_table(sm.input.com)
mj, _, cmap = engines.load_model(sm.input.model)
settings = GrfSettings.from_config(sm.params.grf, case["cop_method"])
sole, _, mass = sole_trajectories(mj, cmap, state_arrays(kin)[0])
table, info = compute_grf(
    kin["time_s"].to_numpy(),
    com,
    sole,
    mass,
    case["injured_side"],
    settings,
    ic_time_s=case["ic_time_s"],
    contact_end_s=case["contact_end_s"],
)
log.info("case %s: GRF diagnostics %s", case["case_id"], info)
io.write_table(
    table,
    sm.output.grf,
    case_id=case["case_id"],
    stage="grf",
    frame=kin_meta.get("frame", io.WORLD_FRAME),
    params={"settings": settings.__dict__, "case": case},
    extra={"diagnostics": info, "body_mass_kg": mass},
    code=sm.params.code,
)
