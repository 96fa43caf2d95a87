"""Snakemake script of rule simulate: tracking simulation -> simulation.parquet."""

from aclmoments import engines, io, runlog
from aclmoments.simulation import (
    TRANSIENT_S,
    gains_from_config,
    moments_table,
    simulate_case,
    tracking_rms_rows,
)

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, config_sim = sm.params.case, sm.params.simulation
kin, kin_meta = io.read_table(sm.input.kinematics)
grf, grf_meta = io.read_table(sm.input.grf)
ic = grf_meta["diagnostics"].get("ic_time_s")
mj, _, cmap = engines.load_model(sm.input.model)
gains = gains_from_config(config_sim)
result, keep = simulate_case(mj, cmap, kin, grf, ic, gains, config_sim["timestep_s"])
table, window = moments_table(result, keep, config_sim["moment_smoothing_window_s"])
contact = grf[f"{case['injured_side']}_contact"].to_numpy(bool)[: len(keep)]
rows = tracking_rms_rows(case["case_id"], result, keep, contact)
worst = max(rows, key=lambda r: r["rms_run_deg"])
log.info(
    "case %s: simulated %d steps of %.4g s; worst tracking RMS %.4f deg (%s)",
    case["case_id"],
    result.n_steps,
    result.timestep_s,
    worst["rms_run_deg"],
    worst["coordinate"],
)
io.write_table(
    table,
    sm.output.simulation,
    case_id=case["case_id"],
    stage="simulation",
    frame=kin_meta.get("frame", io.WORLD_FRAME)
    + "; moments: motor + damping torque on the hinge, proximal on distal",
    params={**config_sim, "smoothing_window_samples": window, "case": case},
    extra={
        "tracking_rms": rows,
        "ic_time_s": ic,
        "transient_s": TRANSIENT_S,
        "n_steps": result.n_steps,
    },
    code=sm.params.code,
)
