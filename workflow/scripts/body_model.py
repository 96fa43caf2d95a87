"""Snakemake script of rule body_model: pose.parquet -> anthropometry.{parquet,csv}, model.xml
and model_contact.xml; the rule stops if MuJoCo and Pinocchio disagree on the model."""

from aclmoments import bodymodel, engines, io, runlog

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, body = sm.params.case, sm.params.body_model
_, pose_meta = io.read_table(sm.input.pose)
skeleton = pose_meta.get("skeleton") or {}
table, geometry = bodymodel.case_anthropometry(
    skeleton, case["body_mass_kg"], case["height_m"], case["sex"], body["inertia_source"]
)
log.info(
    "case %s: 16 segments, total mass %.12g kg (body mass %s kg), lengths from %s",
    case["case_id"],
    float(table["mass_kg"].sum()),
    case["body_mass_kg"],
    "the skeleton" if skeleton else "body height",
)
model, contact_model = bodymodel.case_models(
    table,
    geometry,
    model_name=case["case_id"],
    timestep_s=body["timestep_s"],
    contact_friction=body["contact_friction"],
    contact_radius_m=body["contact_radius_m"],
)
worst = engines.compare_engines(*engines.load_model_text(model))
log.info("case %s: largest relative engine differences at 20 states: %s", case["case_id"], worst)
if max(worst.values()) > sm.params.engine_tolerance:
    raise RuntimeError(f"case {case['case_id']}: MuJoCo and Pinocchio disagree: {worst}")
io.write_table(
    table,
    sm.output.table,
    case_id=case["case_id"],
    stage="anthropometry",
    frame="segment frames in the upright rest pose: x anterior, y left, z up",
    params={**case, "inertia_source": body["inertia_source"]},
    extra={"geometry": bodymodel.geometry_to_json(geometry)},
    code=sm.params.code,
)
io.write_text_atomic(table.to_csv(index=False, float_format="%.10g"), sm.output.csv)
io.write_text_atomic(model, sm.output.model)
io.write_text_atomic(contact_model, sm.output.contact_model)
