"""Snakemake script of rule plot_body: stick figures of the model and the COM path."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, runlog, stages  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
kin, _ = read_table(sm.input.kinematics)
com, _ = read_table(sm.input.com)
times, labels = stages.figure_instants(kin["time_s"].to_numpy(), case["ic_time_s"])
sites = stages.model_sites(sm.input.model, kin, times)
for path in (sm.output.png, sm.output.svg):
    fig = figures.plot_stick_figures(
        sites,
        times,
        labels,
        com,
        case_id=stages.display_name(case),
        injured_side=case["injured_side"],
    )
    figures.save_figure(fig, path)
