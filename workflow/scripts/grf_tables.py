"""Snakemake script of rule grf_tables: Table 1 (kinematics summary) and GRF quality."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, tables  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
summary, quality = [], []
for case, kin_path, grf_path in zip(
    sm.params.cases, sm.input.kinematics, sm.input.grf, strict=True
):
    kin, _ = read_table(kin_path)
    grf, meta = read_table(grf_path)
    summary.append(tables.kinematics_summary_row(case, kin, grf, meta["diagnostics"]))
    quality.append(tables.grf_quality_row(case, meta["diagnostics"]))
tables.write_table_set(
    summary,
    Path(sm.output.summary).with_suffix(""),
    stage="kinematics_summary",
    caption="Kinematics summary (the paper's Table 1): knee angles over the injured foot's "
    "first contact (deg), maximum vertical GRF (N, BW) and AP/ML GRF at its time (N), as the "
    "workflow estimates them; truth_* columns: the known values of synthetic cases; paper_* "
    "columns: the paper's Table 1 for the cases matched to L1-L3.",
)
tables.write_table_set(
    quality,
    Path(sm.output.quality).with_suffix(""),
    stage="grf_quality",
    caption="GRF quality: kinematic error M (a_com - g) in flight, and flags.",
)
