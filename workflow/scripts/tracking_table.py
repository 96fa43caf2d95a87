"""Snakemake script of rule tracking_table: tracking RMS of every case with the paper's."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, tables  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
rows = []
for path in sm.input:
    _, meta = read_table(path)
    rows += [tables.with_paper_tracking_rms(row) for row in meta["tracking_rms"]]
tables.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="tracking_rms",
    caption="Tracking RMS (desired minus actual angle, deg) of the knee and ankle motors, over "
    "the injured foot's contact and over the whole run (start-up transient excluded), with "
    "the paper's ranges (lab trial: ankle 0.1007-0.3707, knee 0.0719-0.414; injuries "
    "0.022-1.32 deg).",
)
