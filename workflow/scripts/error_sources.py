"""Snakemake script of rule error_sources: the accuracy errors of the ground-truth cases taken
apart by source (each variant swaps one input of the inverse dynamics for the truth)."""

import numpy as np
import pandas as pd

from aclmoments import engines, io, runlog
from aclmoments.error_sources import Case, caption, case_variants, markdown
from aclmoments.grf import GrfSettings

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
rows, reproduction = [], {}
for k, fields in enumerate(sm.params.cases):
    case = Case.from_fields(fields)
    kin, kin_meta = io.read_table(sm.input.kinematics[k])
    grf, _ = io.read_table(sm.input.grf[k])
    truth, _ = io.read_table(sm.input.truth[k])
    settings = GrfSettings.from_config(sm.params.grf[k], fields["cop_method"])
    model = engines.load_model(sm.input.model[k])
    case_rows, moments = case_variants(
        model, kin, kin_meta, grf, truth, case, settings, tolerance=sm.params.engine_tolerance
    )
    rows += case_rows
    # The recomputed estimate against the pipeline's own inverse dynamics (newton_euler.parquet).
    published, _ = io.read_table(sm.input.newton_euler[k])
    cols = [c for c in moments["estimate"] if c.endswith("_Nm") and c in published]
    diff = np.abs(moments["estimate"][cols].to_numpy() - published[cols].to_numpy())
    reproduction[case.case_id] = float(diff.max())
    log.info("case %s: %d variants; estimate vs newton_euler.parquet: max |diff| %.3g N m",
             case.case_id, len(case_rows), reproduction[case.case_id])  # fmt: skip
table = pd.DataFrame(rows)
io.write_table(
    table,
    sm.output.table,
    case_id=None,
    stage="error_sources",
    frame="",
    params={"cases": sm.params.cases, "grf": sm.params.grf},
    extra={
        "caption": caption(),
        "estimate_vs_newton_euler_max_abs_Nm": reproduction,
    },
    allow_nan=True,
    code=sm.params.code,
)
io.write_text_atomic(table.to_csv(index=False, float_format="%.6g"), sm.output.csv)
io.write_text_atomic(markdown(table), sm.output.md)
