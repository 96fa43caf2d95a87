"""Snakemake script of rule estimator_residuals: every validation draw's published knee and
ankle moments minus the truth's (% BW x height) against time after the given IC."""

import pandas as pd

from aclmoments import calibration as cal
from aclmoments import io, runlog
from aclmoments import uncertainty as unc
from aclmoments.conventions import moment_tag

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
conventions = sm.params.conventions
tag = moment_tag(conventions["moment_convention"])
window = tuple(sm.params.window_s)
truths = {}
curves = []
for draw, ne_path, truth_path in zip(
    sm.params.draws, sm.input.newton_euler, sm.input.truth, strict=True
):
    side = draw["injured_side"]
    key = (truth_path, side)
    if key not in truths:
        truth, _ = io.read_table(truth_path)
        published = unc.published_truth(
            truth, side, conventions, draw["body_mass_kg"], draw["height_m"]
        )
        truths[key] = published
    published = truths[key]
    moments, _ = io.read_table(ne_path)
    # Timed from the IC the estimator was given, as the bands of a real case are.
    curve = cal.residual_curves(moments, published, float(draw["ic_time_s"]), side, tag, window)
    for k in ("case_id", "design", "quality", "draw"):
        curve[k] = draw[k]
    curves.append(curve)
table = pd.concat(curves, ignore_index=True).rename(columns={"case_id": "draw_id"})
caption = (
    "Error curves of the estimator: every validation draw's published knee and ankle moment "
    f"({conventions['moment_convention']}, inverse dynamics) minus the truth's, in % of body "
    "weight times height, on 5 ms steps of time after the given IC "
    "(aclmoments.calibration). Copied to uncertainty.calibration_file, they give the "
    "calibrated bands."
)
io.write_table(table, sm.output.residuals, case_id=None, stage="estimator_residuals",
               frame="time after the given IC", extra={"caption": caption},
               code=sm.params.code)  # fmt: skip
summary = (
    table.assign(window=pd.cut(table["time_from_ic_s"], [-1, 0, 0.1, 0.15, 10]))
    .groupby(["quality", "axis", "window"], observed=True)["residual_pct_BWh"]
    .agg(mean="mean", sd="std", p05=lambda s: s.quantile(0.05), p95=lambda s: s.quantile(0.95))
    .reset_index()
)
io.write_text_atomic(
    f"{caption}\n\n{summary.to_markdown(index=False, floatfmt='.3g')}\n", sm.output.md
)
log.info("%d draws, %d residual samples", table["draw_id"].nunique(), len(table))
