"""Snakemake script of rule input_quality: lab against video quality against the truth."""

from pathlib import Path

from aclmoments import figures, io, runlog, tables
from aclmoments.accuracy import truth_ic_time_s
from aclmoments.comparison import input_quality_rows

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
truth, _ = io.read_table(sm.input.truth)
side = sm.params.cases[0]["injured_side"]
ic = truth_ic_time_s(truth, side)
curves = {"truth": (truth["time_s"].to_numpy() - ic, truth)}
rows = []
for case, path in zip(sm.params.cases, sm.input.simulation, strict=True):
    sim, _ = io.read_table(path)
    curves[case["case_id"]] = (sim["time_s"].to_numpy() - ic, sim)
    rows += input_quality_rows(case["case_id"], sim, truth, ic, side)
fig = figures.plot_input_quality(curves, side)
io.save_figure(fig, sm.output.png, sm.output.svg)
io.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="input_quality",
    caption=tables.CAPTIONS["input_quality"],
    code=sm.params.code,
)
