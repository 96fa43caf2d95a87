"""Snakemake script of rule input_quality: lab against video quality against the truth
(aclmoments.studies.accuracy.input_quality)."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs import figures, tables
from aclmoments.studies.accuracy import input_quality

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
truth, _ = io.read_table(sm.input.truth)
simulations = [io.read_table(path) for path in sm.input.simulation]
rows, curves, style = input_quality(sm.params.cases, simulations, truth)
svg = sm.output.get("svg")  # with figures.svg only
io.save_figure(figures.plot_input_quality(curves, **style), *filter(None, (sm.output.png, svg)))
io.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="input_quality",
    caption=tables.CAPTIONS["input_quality"],
    code=sm.params.code,
)
