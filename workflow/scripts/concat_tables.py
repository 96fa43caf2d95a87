"""Snakemake script: concatenate per-case tables (Parquet) into one table set."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, tables  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
rows = []
for path in sm.input:
    table, meta = read_table(path)
    rows += table.to_dict("records")
stem = Path(sm.output.table).with_suffix("")
tables.write_table_set(rows, stem, stage=stem.name, caption=meta.get("caption", stem.name))
