"""Snakemake script of rule dynamics: the body model (anthropometry.parquet and .csv, model.xml,
model_contact.xml, both engines checked), its COM kinematics (com.parquet), the loads
(grf.parquet; with a measured force also the estimate and its moments) and the Newton-Euler
inverse dynamics (newton_euler.parquet) with the loads it applied (applied_loads.parquet)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.pipeline import body, dynamics, loads, settings
from aclmoments.pipeline.tables import StageTable, write_all

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, out, code = sm.params.case, sm.output, sm.params.code
pose, kin = StageTable.from_file(sm.input.pose), StageTable.from_file(sm.input.kinematics)
mass = body.case_body_mass_kg(case, pose)
model = body.body_model(
    case, kin.meta.get("skeleton") or {}, mass, settings.BodySettings.from_params(sm.params)
)
com = body.com(model, kin)
load_settings = settings.LoadSettings.from_params(sm.params)
id_settings = settings.DynamicsSettings.from_params(sm.params)
measured = None
if load_settings.measured:
    files = {"force_file": sm.input.force, "external_loads_file": sm.input.get("external_loads")}
    measured = loads.read_force(case, files, model, kin, load_settings)
applied = loads.loads(case, model, kin, com, pose, load_settings, id_settings, measured=measured)
tables = {"anthropometry": model.anthropometry, "com": applied.com, "grf": applied.grf}
tables.update(applied.estimated)
tables.update(dynamics.inverse_dynamics(case, model, kin, com, applied, id_settings, mass))
write_all(tables, out, case_id=case["case_id"], code=code)
csv = model.anthropometry.data.to_csv(index=False, float_format="%.10g")
io.write_text_atomic(csv, out.anthropometry_csv)
io.write_text_atomic(model.model_xml, out.model)
io.write_text_atomic(model.contact_model_xml, out.contact_model)
