"""Snakemake script of rule qc_table: results/tables/qc.{parquet,csv,md} across cases."""

import pandas as pd

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs import qc

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
tables = [io.read_table(path)[0] for path in sm.input.qc]
table = pd.concat(tables, ignore_index=True) if tables else qc.rows_frame([])
io.write_table(
    table,
    sm.output.qc,
    case_id="all",
    stage="qc",
    frame="",
    params={},
    allow_nan=True,
    code=sm.params.code,
)
io.write_text_atomic(table.to_csv(index=False, float_format="%.6g"), sm.output.qc_csv)
io.write_text_atomic(qc.markdown_table(table), sm.output.qc_md)
log.info(
    "quality gates of %d cases: %d failed",
    table["case_id"].nunique(),
    int((table["status"] == "fail").sum()),
)
