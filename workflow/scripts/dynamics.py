"""Snakemake script of rule dynamics: the body model (anthropometry.parquet and .csv, model.xml,
model_contact.xml, both engines checked), its COM kinematics (com.parquet), the ground reaction
force (grf.parquet) and the Newton-Euler inverse dynamics (newton_euler.parquet) of one case."""

from aclmoments import bodymodel, engines, io, runlog
from aclmoments.com import com_kinematics, com_positions, state_arrays
from aclmoments.conventions import moment_metadata, publish_moments
from aclmoments.forceplate import prepare_measured_loads
from aclmoments.grf import GrfSettings, compute_grf
from aclmoments.inputs import read_case_force
from aclmoments.inverse_dynamics import (
    cop_band_columns,
    cop_sensitivity,
    joint_moments_table,
    residual_summary,
)
from aclmoments.loads import FootLoads, load_bandwidth, matched_load_table
from aclmoments.measured import measured_grf_table, measured_stance
from aclmoments.opensim_io import body_mass_kg
from aclmoments.pose import coordinate_columns
from aclmoments.sole import sole_trajectories

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, body, out, code = sm.params.case, sm.params.body_model, sm.output, sm.params.code
cid = case["case_id"]
kin, kin_meta = io.read_table(sm.input.kinematics)
frame = kin_meta.get("frame", io.WORLD_FRAME)

# Body model: de Leva anthropometry on the case's skeleton (or height), MJCF, engine check.
skeleton = kin_meta.get("skeleton") or {}
# The sheet's body mass, or an OpenSim case's model mass when the sheet leaves it empty.
pose, pose_meta = io.read_table(sm.input.pose)
body_mass = body_mass_kg(case["body_mass_kg"], pose_meta["quality"])
table, geometry = bodymodel.case_anthropometry(
    skeleton, body_mass, case["height_m"], case["sex"], body["inertia_source"]
)
log.info(
    "case %s: 16 segments, total mass %.12g kg (body mass %s kg), lengths from %s",
    cid,
    float(table["mass_kg"].sum()),
    body_mass,
    "the skeleton" if skeleton else "body height",
)
model, contact_model = bodymodel.case_models(
    table,
    geometry,
    model_name=cid,
    timestep_s=body["timestep_s"],
    contact_friction=body["contact_friction"],
    contact_radius_m=body["contact_radius_m"],
)
mj, pm, cmap = engines.load_model_text(model)
worst = engines.compare_engines(mj, pm, cmap)
log.info("case %s: largest relative engine differences at 20 states: %s", cid, worst)
if max(worst.values()) > sm.params.model_tolerance:
    raise RuntimeError(f"case {cid}: MuJoCo and Pinocchio disagree on the model: {worst}")
io.write_table(
    table,
    out.anthropometry,
    case_id=cid,
    stage="anthropometry",
    frame="segment frames in the upright rest pose: x anterior, y left, z up",
    params={**case, "inertia_source": body["inertia_source"]},
    extra={"geometry": bodymodel.geometry_to_json(geometry)},
    code=code,
)
io.write_text_atomic(table.to_csv(index=False, float_format="%.10g"), out.anthropometry_csv)
io.write_text_atomic(model, out.model)
io.write_text_atomic(contact_model, out.contact_model)

# Whole-body and segment COM kinematics and angular momentum.
time_s = kin["time_s"].to_numpy()
q, v, a = state_arrays(kin)
com = com_kinematics(pm, cmap, engines.pinocchio_body_joints(mj, pm), time_s, q, v, a)
mass = float(sum(mj.body_mass))
io.write_table(
    com, out.com, case_id=cid, stage="com", frame=frame, extra={"total_mass_kg": mass}, code=code
)

# Ground reaction force, contact phases and centre of pressure.
settings = GrfSettings.from_config(sm.params.grf, case["cop_method"])
sole, _, _ = sole_trajectories(mj, cmap, q)
ic, end = case["ic_time_s"], case["contact_end_s"]

# ---- Measured force (1/2): a case with a force_file under grf.method "measured" -----------
measured = sm.params.get("measured")
if measured:
    side = case["injured_side"]
    files = {"force_file": sm.input.force, "external_loads_file": sm.input.get("external_loads")}
    # A C3D without force_plate_feet: each platform goes to the nearer ankle.
    ankles = None
    if str(files["force_file"]).lower().endswith(".c3d") and not case["force_plate_feet"]:
        sites, _ = engines.site_and_body_trajectories(
            mj, cmap, q, sites=tuple(f"{s}_ankle_centre" for s in ("left", "right")), bodies=()
        )
        ankles = {s: (time_s, sites[f"{s}_ankle_centre"]) for s in ("left", "right")}
    loads, force_info = read_case_force(
        {**case, **files},
        base_dir=".",
        threshold_N=measured["contact_threshold_N"],
        foot_points=ankles,
    )
    smoothing_info = kin_meta.get("smoothing_info") or {}
    cutoff = measured["measured_cutoff_hz"] or smoothing_info.get(
        "butterworth_cutoff_hz", measured.get("butterworth_cutoff_hz")
    )
    plate = prepare_measured_loads(
        loads,
        time_s,
        cutoff_hz=cutoff,
        order=measured["butterworth_order"],
        threshold_N=measured["contact_threshold_N"],
    )
    force_info["cutoff_hz"] = cutoff
    stance = measured_stance(plate, side)
    if ic is None and stance is not None:
        ic = stance[0]
    log.info("case %s: measured force %s, %s stance %s s", cid, force_info, side, stance)
# ---- end of measured force (1/2) ----------------------------------------------------------
# The COM of the raw pose frames: what the consistent estimator fits.
raw_com = (
    pose["time_s"].to_numpy(float),
    com_positions(pm, cmap, pose[coordinate_columns()].to_numpy(float)),
)
grf, info = compute_grf(
    time_s,
    com,
    sole,
    mass,
    case["injured_side"],
    settings,
    ic_time_s=ic,
    contact_end_s=end,
    raw_com=raw_com,
)
log.info("case %s: GRF diagnostics %s", cid, info)
# The loads of inverse dynamics and simulation get the kinematics' bandwidth (the measured
# force was filtered at the kinematics' cutoff when it was read).
bandwidth = load_bandwidth(
    kin_meta.get("smoothing_info") or {},
    already_matched="the measured force was filtered when read" if measured else None,
)
estimate_bandwidth = load_bandwidth(kin_meta.get("smoothing_info") or {})
weight = mass * 9.81
log.info("case %s: loads of inverse dynamics and simulation: %s", cid, bandwidth)

# ---- Measured force (2/2): the estimate and its moments kept, the measured load used ------
if measured:
    if case["ic_time_s"] is None and stance is not None:
        info["ic_source"] = "measured force (first measured contact of the injured foot)"
    estimated_moments, estimated_agreement = joint_moments_table(
        mj,
        pm,
        cmap,
        time_s,
        q,
        v,
        a,
        FootLoads.from_table(matched_load_table(grf, estimate_bandwidth, weight)),
        tolerance=sm.params.engine_tolerance,
    )
    for table_, path, stage, extra in (
        (
            grf,
            out.grf_estimated,
            "grf_estimated",
            {"diagnostics": info, "body_mass_kg": mass, "load_bandwidth": estimate_bandwidth},
        ),
        (
            estimated_moments,
            out.newton_euler_estimated,
            "newton_euler_estimated",
            {"engine_agreement": estimated_agreement},
        ),
    ):
        io.write_table(
            table_,
            path,
            case_id=cid,
            stage=stage,
            frame=frame + "; the Newton's-law estimate of the GRF (not the measured force)",
            params={"settings": settings.__dict__, "case": case},
            extra=extra,
            code=code,
        )
    grf, info = measured_grf_table(grf, info, plate, mass_kg=mass, injured_side=side)
    info["measured_force"] = force_info
    log.info("case %s: grf.parquet from the measured force; estimate in %s", cid, out.grf_estimated)
# ---- end of measured force (2/2) ----------------------------------------------------------
io.write_table(
    grf,
    out.grf,
    case_id=cid,
    stage="grf",
    frame=frame,
    params={"settings": settings.__dict__, "case": case},
    extra={"diagnostics": info, "body_mass_kg": mass, "load_bandwidth": bandwidth},
    code=code,
)
applied_table = matched_load_table(grf, bandwidth, weight)
applied = FootLoads.from_table(applied_table)

# Newton-Euler inverse dynamics (Pinocchio, checked against MuJoCo) and the root residuals.
tolerance = sm.params.engine_tolerance
moments, agreement = joint_moments_table(
    mj, pm, cmap, time_s, q, v, a, applied, tolerance=tolerance
)
log.info("case %s: Pinocchio vs MuJoCo inverse dynamics: %s", cid, agreement)
residuals = residual_summary(moments, applied_table, float(com["com_z_m"].mean()))
# Published knee and ankle moments (convention, frame, N m/kg, % BW x height) and their
# sensitivity to the COP (moved +-cop_shift_m antero-posterior and medio-lateral).
conv = sm.params.conventions
publish = dict(
    joints=tuple(f"{s}_{j}" for s in ("left", "right") for j in ("knee", "ankle")),
    convention=conv["moment_convention"],
    frame=conv["moment_frame"],
    angles=kin,
    body_mass_kg=float(body_mass),
    height_m=float(case["height_m"]),
)
published = publish_moments(moments, **publish)
shifts = cop_sensitivity(
    mj,
    pm,
    cmap,
    q,
    v,
    a,
    applied,
    case["injured_side"],
    info["heading_anterior"],
    info["heading_medial"],
    sm.params.cop_shift_m,
)
band = cop_band_columns(shifts, cmap.names, published, **publish)
moments = moments.join(published).join(band)
log.info("case %s: root residuals over contact: %s", cid, residuals)
io.write_table(
    moments,
    out.newton_euler,
    case_id=cid,
    stage="newton_euler",
    frame=frame + "; {coordinate}_Nm: generalised forces of the hinges (internal moments, "
    "proximal on distal, joint coordinate system); {coordinate}_ext_Nm / _int_Nm: the "
    "published moments (see moment_convention, moment_frame); residual: world frame, moment "
    "about the pelvis origin",
    params={"tolerance": tolerance, "cop_shift_m": sm.params.cop_shift_m, **conv},
    extra={
        "load_bandwidth": bandwidth,
        "engine_agreement": agreement,
        "residuals": residuals,
        **moment_metadata(conv["moment_convention"], conv["moment_frame"]),
        "cop_band": f"_cop_min/_cop_max: COP moved +-{sm.params.cop_shift_m} m AP and ML",
    },
    code=code,
)
