"""Snakemake script of rule calibration_check: how the calibrated bands transfer to a design
they have not seen, on every validation draw (leave-one-design-out;
aclmoments.studies.calibration.calibration_check)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.studies import calibration as cal

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, out = sm.params, sm.output
residuals, _ = io.read_table(sm.input.calibration)
table, caption, md = cal.calibration_check(
    residuals,
    sm.input.calibration,
    p.coverage_window_s,
    p.pool_s,
    p.coverage_target,
    p.widening,
)
io.write_table(
    table,
    out.calibration_check,
    case_id="all",
    stage="calibration_check",
    frame="",
    params={
        "caption": caption,
        "pool_s": p.pool_s,
        "coverage_target": p.coverage_target,
        "widening": p.widening,
    },
    code=p.code,
)
io.write_text_atomic(table.to_csv(index=False, float_format="%.6g"), out.calibration_check_csv)
io.write_text_atomic(md, out.calibration_check_md)
