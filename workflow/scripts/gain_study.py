"""Snakemake script of rule gain_study: sweep of Kp and Kv, table and heat map."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, runlog, stages, tables  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
study = stages.gain_study(
    sm.params.cases, sm.input.model, sm.input.kinematics, sm.input.grf, sm.params.simulation
)
tables.write_table_set(
    study.to_dict("records"),
    Path(sm.output.table).with_suffix(""),
    stage="gain_study",
    caption="Gain study: largest tracking RMS (deg) per case and Kp, Kv pair, and the knee and "
    "ankle moment RMS error against the truth (N m, 0-150 ms after IC) where a case has one.",
)
figures.save_figure(figures.plot_gain_heatmap(study), sm.output.heatmap)
