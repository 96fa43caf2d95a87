"""Snakemake script of rule validation_error_sources: the error sources of every validation
draw (aclmoments.studies.error_sources.error_sources_table) and their mean and SD over the
draws of each design and input quality (error_sources_over_draws)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.pipeline.tables import StageTable, write
from aclmoments.studies.error_sources import (
    case_inputs,
    error_sources_over_draws,
    error_sources_table,
    markdown_over_draws,
)

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, inp, out = sm.params, sm.input, sm.output
per_case = case_inputs(inp, len(p.cases))  # one case at a time
table = error_sources_table(p.cases, p.grf, per_case, tolerance=p.engine_tolerance)
write(table, out.draws, case_id=None, code=p.code)
summary = error_sources_over_draws(table.data, p.draws)
write(StageTable(summary, "validation_error_sources", "", {"draws": p.draws}, {}, allow_nan=True),
      out.table, case_id=None, code=p.code)  # fmt: skip
io.write_text_atomic(summary.to_csv(index=False, float_format="%.6g"), out.csv)
io.write_text_atomic(markdown_over_draws(summary), out.md)
