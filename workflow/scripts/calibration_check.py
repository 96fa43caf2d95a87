"""Snakemake script of rule calibration_check: how the calibrated bands transfer to a design
they have not seen, on every validation draw (leave-one-design-out)."""

from aclmoments import calibration as cal
from aclmoments import io, runlog

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
p = sm.params
residuals, _ = io.read_table(sm.input.calibration)
table = cal.leave_one_design_out_coverage(
    residuals, tuple(p.coverage_window_s), p.pool_s, p.coverage_target
)
w0, w1 = (1000 * t for t in p.coverage_window_s)
caption = (
    "Leave-one-design-out check of the calibrated bands (aclmoments.calibration) on every "
    f"validation draw of {sm.input.calibration}: per input quality, knee or ankle axis and "
    "design, the 90 % band made of the other designs' error curves (percentiles pooled over "
    f"+-{1000 * p.pool_s:g} ms, uncertainty.calibration_pool_s) against each draw of the "
    f"design; a draw's coverage is the fraction of its samples {w0:g}-{w1:g} ms after IC "
    "whose error lies inside the band. Columns: the draws' mean and lowest coverage, the "
    f"fraction of draws with coverage >= {p.coverage_target:g}, the mean band width "
    "(% body weight x height)."
)
io.write_table(
    table,
    sm.output.calibration_check,
    case_id="all",
    stage="calibration_check",
    frame="",
    params={"caption": caption, "pool_s": p.pool_s, "coverage_target": p.coverage_target},
    code=p.code,
)
io.write_text_atomic(
    table.to_csv(index=False, float_format="%.6g"), sm.output.calibration_check_csv
)
meets = table["mean_coverage"] >= p.coverage_target
summary = (
    f"**{int(meets.sum())} of {len(table)}** quality-axis-design triples reach a mean "
    f"coverage of {p.coverage_target:g} (median {table['mean_coverage'].median():.0%}; "
    f"mean band width {table['band_width_pct_BWh'].mean():.2f} % BW x h)."
)
short = table[~meets].sort_values("mean_coverage")
lines = [f"- {r.quality} {r.axis}, {r.design}: {r.mean_coverage:.0%}" for r in short.itertuples()]
md = table.to_markdown(index=False, floatfmt=".3g")
below = "\n".join(["**Below the target:**", *lines]) if lines else "Every triple meets it."
io.write_text_atomic(f"{caption}\n\n{md}\n\n{summary}\n\n{below}\n", sm.output.calibration_check_md)
log.info("calibration check: %s", summary)
