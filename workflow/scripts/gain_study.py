"""Snakemake script of rule gain_study: sweep of Kp and Kv, table and heat map."""

from pathlib import Path

import pandas as pd

from aclmoments import engines, figures, io, runlog, tables
from aclmoments.gain_study import gain_sweep

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
sim = sm.params.simulation
truths = dict(zip(sm.params.truth_cases, sm.input.truth, strict=True))
rows = []
for k, case in enumerate(sm.params.cases):
    mj, _, cmap = engines.load_model(sm.input.model[k])
    kin, _ = io.read_table(sm.input.kinematics[k])
    grf, grf_meta = io.read_table(sm.input.grf[k])
    truth = io.read_table(truths[case["case_id"]])[0] if case["case_id"] in truths else None
    rows += gain_sweep(
        mj,
        cmap,
        case["case_id"],
        case["injured_side"],
        kin,
        grf,
        grf_meta["diagnostics"].get("ic_time_s"),
        kp_per_s=sim["sweep_kp_per_s"],
        kv_Nm_s_per_rad=sim["sweep_kv_Nm_s_per_rad"],
        damping_Nm_s_per_rad=sim["damping_Nm_s_per_rad"],
        timestep_s=sim["timestep_s"],
        truth=truth,
    )
study = pd.DataFrame(rows)
io.write_table_set(
    study,
    Path(sm.output.table).with_suffix(""),
    stage="gain_study",
    caption=tables.CAPTIONS["gain_study"],
    code=sm.params.code,
)
io.save_figure(figures.plot_gain_heatmap(study), sm.output.heatmap)
