"""Snakemake script of rule simulate: the tracking simulation (simulation.parquet), its
comparison with the inverse dynamics (sim_vs_id.parquet) and the OpenSim exports of one case."""

from pathlib import Path

import pandas as pd

from aclmoments import engines, io, runlog
from aclmoments.comparison import KNEE_ANKLE, sim_vs_id_rows
from aclmoments.conventions import moment_metadata, moment_tag, publish_moments
from aclmoments.loads import matched_load_table
from aclmoments.opensim_export import case_storage_files
from aclmoments.simulation import (
    TRANSIENT_S,
    gains_from_config,
    moments_table,
    simulate_case,
    tracking_rms_rows,
)

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, config_sim, out, code = sm.params.case, sm.params.simulation, sm.output, sm.params.code
cid = case["case_id"]
kin, kin_meta = io.read_table(sm.input.kinematics)
grf, grf_meta = io.read_table(sm.input.grf)
ne, _ = io.read_table(sm.input.newton_euler)
ic = grf_meta["diagnostics"].get("ic_time_s")
# The sheet's body mass, else (an OpenSim case without one) the model's, as the dynamics used.
mass = case["body_mass_kg"] or grf_meta["body_mass_kg"]
mj, _, cmap = engines.load_model(sm.input.model)

# Tracking simulation: knee and ankle motors, every other joint prescribed.
gains = gains_from_config(config_sim)
# The loads as the inverse dynamics applied them: at the kinematics' bandwidth.
applied = matched_load_table(grf, grf_meta["load_bandwidth"], grf_meta["body_mass_kg"] * 9.81)
result, keep = simulate_case(mj, cmap, kin, applied, ic, gains, config_sim["timestep_s"])
sim, window = moments_table(result, keep, config_sim["moment_smoothing_window_s"])
# Published knee and ankle moments: net and smoothed, in the configured convention and frame.
conv = sm.params.conventions
publish = dict(
    joints=tuple(f"{s}_{j}" for s in ("left", "right") for j in ("knee", "ankle")),
    convention=conv["moment_convention"],
    frame=conv["moment_frame"],
    angles=pd.DataFrame({f"{c}_rad": sim[f"{c}_actual_rad"] for c in KNEE_ANKLE}),
    body_mass_kg=float(mass),
    height_m=float(case["height_m"]),
)
sim = sim.join(publish_moments(sim, **publish)).join(
    publish_moments(sim, **publish, source_suffix="_smoothed_Nm", infix="_smoothed")
)
tag = moment_tag(conv["moment_convention"])
contact = grf[f"{case['injured_side']}_contact"].to_numpy(bool)[: len(keep)]
rows = tracking_rms_rows(cid, result, keep, contact)
worst = max(rows, key=lambda r: r["rms_run_deg"])
log.info(
    "case %s: simulated %d steps of %.4g s; worst tracking RMS %.4f deg (%s)",
    cid,
    result.n_steps,
    result.timestep_s,
    worst["rms_run_deg"],
    worst["coordinate"],
)
io.write_table(
    sim,
    out.simulation,
    case_id=cid,
    stage="simulation",
    frame=kin_meta.get("frame", io.WORLD_FRAME)
    + "; {coordinate}_Nm: motor + damping torque on the hinge (internal, proximal on distal, "
    "joint coordinate system); {coordinate}_ext_Nm / _int_Nm: the published moments (see "
    "moment_convention, moment_frame)",
    params={**config_sim, "smoothing_window_samples": window, "case": case, **conv},
    extra={
        **moment_metadata(conv["moment_convention"], conv["moment_frame"]),
        "tracking_rms": rows,
        "ic_time_s": ic,
        "transient_s": TRANSIENT_S,
        "n_steps": result.n_steps,
    },
    code=code,
)

# Simulation against inverse dynamics: peaks, RMS difference and correlation after IC.
io.write_table(
    pd.DataFrame(sim_vs_id_rows(cid, sim, ne, ic, mass, suffix=f"_{tag}_Nm")),
    out.sim_vs_id,
    case_id=cid,
    stage="sim_vs_id",
    frame=f"moments: {conv['moment_convention']}, projection {conv['moment_frame']}",
    params={**case, **conv},
    extra=moment_metadata(conv["moment_convention"], conv["moment_frame"]),
    allow_nan=True,
    code=code,
)

# OpenSim Storage files of the coordinates, the GRF and both sets of joint moments.
net = ["time_s"] + [f"{coord}_Nm" for coord in KNEE_ANKLE]
files = case_storage_files(
    case_id=cid,
    kinematics=kin,
    grf=grf,
    moments={"inverse_dynamics": ne, "simulation": sim[net]},
)
for name, text in files.items():
    io.write_text_atomic(text, Path(out.opensim_coordinates).parent / name)
