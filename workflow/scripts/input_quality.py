"""Snakemake script of rule input_quality: lab against video quality against the truth."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages, tables  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
rows = stages.input_quality(
    sm.params.cases,
    sm.input.simulation,
    sm.input.truth,
    figure_paths=(sm.output.png, sm.output.svg),
)
tables.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="input_quality",
    caption="Input quality: per case and knee/ankle coordinate, the time shift of the simulated "
    "moment against the truth (ms, positive: late), its high-frequency noise (N m, what a 21 ms "
    "triangular average removes; the truth's own beside), RMS error and correlation over 0-150 "
    "ms after IC.",
)
