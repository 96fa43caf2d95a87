"""Snakemake script of rule gain_study: sweep of Kp and Kv, table and heat map
(aclmoments.studies.gain_study.gain_study)."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs import figures, tables
from aclmoments.physics import engines
from aclmoments.studies.gain_study import gain_study

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, inp = sm.params, sm.input
truths = dict(zip(p.truth_cases, inp.truth, strict=True))
per_case = (  # read one case at a time
    {
        "model": engines.load_model(inp.model[k]),
        "kinematics": io.read_table(inp.kinematics[k])[0],
        "grf": io.read_table(inp.grf[k]),
        "truth": io.read_table(truths[c["case_id"]])[0] if c["case_id"] in truths else None,
    }
    for k, c in enumerate(p.cases)
)
study = gain_study(p.cases, per_case, p.simulation)
io.write_table_set(
    study,
    Path(sm.output.table).with_suffix(""),
    stage="gain_study",
    caption=tables.CAPTIONS["gain_study"],
    code=p.code,
)
io.save_figure(figures.plot_gain_heatmap(study), sm.output.heatmap)
