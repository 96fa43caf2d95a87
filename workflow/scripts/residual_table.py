"""Snakemake script of rule residual_table: residuals and engine agreement of every case."""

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
    agreement = {f"engines_{k}": v for k, v in meta["engine_agreement"].items()}
    rows.append({"case_id": meta["case_id"], **meta["residuals"], **agreement})
tables.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="residuals",
    caption="Root residual wrench of the inverse dynamics over ground contact (peak and RMS "
    "of its norm; thresholds 5 % of the peak GRF and 1 % of COM height times the peak GRF), "
    "and the largest difference between the Pinocchio and MuJoCo joint moments.",
)
