"""Snakemake script of rule anthropometry: pose.parquet -> anthropometry.{parquet,csv}."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402
from aclmoments.io import read_table, write_text_atomic  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.anthropometry_case(
    sm.input.pose, sm.output.table, case=sm.params.case, inertia_source=sm.params.inertia_source
)
table, _ = read_table(sm.output.table)
write_text_atomic(table.to_csv(index=False, float_format="%.10g"), sm.output.csv)
