"""Snakemake script of rules validation_table and accuracy_shipped: every draw (case) scored
against its truth, and the mean and SD over draws per design, quality and metric."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.studies.validation import (
    analysis_cutoff_hz,
    score_draws,
    summarise_draws,
    summary_markdown,
)

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
draws = sm.params.draws
tables = {
    key: [io.read_table(path)[0] for path in sm.input[key]]
    for key in ("grf", "newton_euler", "simulation", "truth")
}
cutoffs = [analysis_cutoff_hz(io.read_meta(path)) for path in sm.input.kinematics]
rows = score_draws(draws, tables, cutoffs)
meta = {"caption": "Accuracy of every draw against its truth (see aclmoments.studies.validation)"}
io.write_table(rows, sm.output.draws, case_id=None, stage="accuracy_draws", frame="",
               extra=meta, allow_nan=True, code=sm.params.code)  # fmt: skip
io.write_text_atomic(rows.to_csv(index=False, float_format="%.6g"), sm.output.draws_csv)
summary = summarise_draws(rows, keys=("design", "quality", "source"))
io.write_table(summary, sm.output.table, case_id=None, stage="accuracy", frame="",
               allow_nan=True, code=sm.params.code)  # fmt: skip
io.write_text_atomic(summary.to_csv(index=False, float_format="%.6g"), sm.output.csv)
io.write_text_atomic(summary_markdown(summary), sm.output.md)
log.info("%d draws scored", len(rows))
