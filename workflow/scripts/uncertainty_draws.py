"""Snakemake script of rule uncertainty_draws: one batch of perturbed re-runs of a case's load
and inverse-dynamics chain (batch ``000``, ``001``, ...: every error source; ``shares``: each
source alone) and the deterministic chain as draw -1 (aclmoments.studies.uncertainty.run_batch)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.pipeline.tables import write_all
from aclmoments.studies import uncertainty as unc

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, case = sm.params, sm.params.case
pose, _ = io.read_table(sm.input.pose)
_, kin_meta = io.read_table(sm.input.kinematics)
measured, grf_meta = io.read_table(sm.input.grf) if sm.input.get("grf") else (None, None)
body_mass, measured_info = unc.measured_loads_info(case, grf_meta)
inputs = unc.case_inputs(
    case,
    pose,
    kin_meta,
    smoothing=p.smoothing,
    analysis_rate_hz=p.analysis_rate_hz,
    grf=p.grf,
    body_model=p.body_model,
    conventions=p.conventions,
    body_mass_kg=body_mass,
    measured_loads=measured,
    measured_info=measured_info,
)
settings = unc.UncertaintySettings.from_config(p.uncertainty, p.quality, p.body_mismatch)
params = {k: p[k] for k in ("uncertainty", "quality", "body_mismatch", "case")}
indices = p.uncertainty.get("indices", [])  # the shares batch has none
tables = unc.run_batch(inputs, settings, sm.wildcards.batch, indices, params)
write_all(tables, sm.output, case_id=case["case_id"], code=p.code)
