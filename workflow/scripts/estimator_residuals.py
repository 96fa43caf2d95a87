"""Snakemake script of rule estimator_residuals: every validation draw's published knee and
ankle moments minus the truth's (% BW x height) against time after the given IC
(aclmoments.studies.calibration.estimator_residuals)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.studies import calibration as cal

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p = sm.params
truths = {path: io.read_table(path)[0] for path in sorted(set(sm.input.truth))}
moments = (io.read_table(path)[0] for path in sm.input.newton_euler)  # one at a time
table = cal.estimator_residuals(
    p.draws, moments, [truths[path] for path in sm.input.truth], p.conventions, p.window_s
)
caption = cal.residuals_caption(p.conventions)
io.write_table(table, sm.output.residuals, case_id=None, stage="estimator_residuals",
               frame="time after the given IC", extra={"caption": caption},
               code=p.code)  # fmt: skip
io.write_text_atomic(cal.residuals_markdown(table, caption), sm.output.md)
