"""Snakemake script of rule uncertainty_draws: one batch of perturbed re-runs of a case's load
and inverse-dynamics chain (batch ``000``, ``001``, ...: draws with every error source;
``shares``: one batch per source with that source alone), and the deterministic chain as
draw -1."""

import time

from aclmoments import io, runlog
from aclmoments import uncertainty as unc

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, code, batch = sm.params.case, sm.params.code, sm.wildcards.batch
cid = case["case_id"]
pose, _ = io.read_table(sm.input.pose)
_, kin_meta = io.read_table(sm.input.kinematics)
skeleton = kin_meta.get("skeleton") or {}
measured = measured_info = None
if sm.input.get("grf"):
    measured, grf_meta = io.read_table(sm.input.grf)
    diagnostics = grf_meta["diagnostics"]
    measured_info = {
        k: diagnostics.get(k) for k in ("ic_time_s", "heading_anterior", "heading_medial")
    }
    body_mass = float(grf_meta["body_mass_kg"])
else:
    body_mass = float(case["body_mass_kg"])
inputs = unc.case_inputs(
    case,
    pose,
    kin_meta,
    smoothing=sm.params.smoothing,
    analysis_rate_hz=sm.params.analysis_rate_hz,
    grf=sm.params.grf,
    body_model=sm.params.body_model,
    conventions=sm.params.conventions,
    body_mass_kg=body_mass,
    measured_loads=measured,
    measured_info=measured_info,
)
settings = unc.UncertaintySettings.from_config(
    sm.params.uncertainty, sm.params.quality, sm.params.body_mismatch
)
start_cpu, start_wall = time.process_time(), time.perf_counter()
nominal = unc.run_draws(inputs, [unc.nominal_perturbation()])[0]
nominal_cpu = time.process_time() - start_cpu
pose_t = pose["time_s"].to_numpy(float)
n_segments = len(inputs.anthropometry[0])
if batch == "shares":
    groups = [
        (source, 1 + i, list(range(settings.share_draws)), (source,))
        for i, source in enumerate(unc.SOURCES)
    ]
else:
    groups = [("all", 0, list(sm.params.uncertainty["indices"]), unc.SOURCES)]
draw_tables, summaries = (
    [unc.draws_table([nominal], nominal.ic_time_s, settings.window_s)],
    [unc.summary_table([nominal], "nominal")],
)
draw_tables[0]["source"] = "nominal"
count = 0
for source, stream, indices, active in groups:
    perturbations = [
        unc.draw_perturbation(
            settings,
            pose_t,
            n_segments,
            bool(skeleton),
            unc.draw_seed(settings.seed, cid, stream, k),
            k,
            active,
        )
        for k in indices
    ]
    results = unc.run_draws(inputs, perturbations, nominal, settings.window_s)
    table = unc.draws_table(results, nominal.ic_time_s, settings.window_s)
    table["source"] = source
    draw_tables.append(table)
    summaries.append(unc.summary_table(results, source))
    count += len(results)
cpu = time.process_time() - start_cpu - nominal_cpu
wall = time.perf_counter() - start_wall
cost = {
    "draws": count,
    "cpu_s_per_draw": cpu / max(count, 1),
    "cpu_s_nominal": nominal_cpu,
    "wall_s": wall,
}
log.info("case %s batch %s: %d draws, %s", cid, batch, count, cost)
import pandas as pd  # noqa: E402

draws = pd.concat(draw_tables, ignore_index=True).sort_values(
    ["time_s", "source", "draw"], kind="stable"
)
params = {
    "uncertainty": sm.params.uncertainty,
    "quality": sm.params.quality,
    "body_mismatch": sm.params.body_mismatch,
    "case": case,
}
extra = {
    "batch": batch,
    "cost": cost,
    "nominal_ic_time_s": nominal.ic_time_s,
    "seeds": "numpy default_rng([seed, crc32(case_id), stream, draw]); stream 0: all sources, "
    f"1-{len(unc.SOURCES)}: {', '.join(unc.SOURCES)} alone; body models from "
    "default_rng([seed, crc32(case_id), 1000, draw % body_variants])",
    "moment_convention": sm.params.conventions["moment_convention"],
    "moment_frame": sm.params.conventions["moment_frame"],
}
io.write_table(
    draws.reset_index(drop=True),
    sm.output.draws,
    case_id=cid,
    stage="uncertainty_draws",
    frame="published knee and ankle moments (see moment_convention, moment_frame) and the "
    "injured foot's GRF in the heading frame; time_from_ic_s after the deterministic IC",
    params=params,
    extra=extra,
    code=code,
)
io.write_table(
    pd.concat(summaries, ignore_index=True),
    sm.output.summary,
    case_id=cid,
    stage="uncertainty_summary",
    frame="Table 1 values of each draw (deg, N, BW, s)",
    params=params,
    extra=extra,
    allow_nan=True,
    code=code,
)
