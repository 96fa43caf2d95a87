"""Snakemake script of rule error_sources: the accuracy errors of the ground-truth cases taken
apart by source (each variant swaps one input of the inverse dynamics for the truth;
aclmoments.studies.error_sources.error_sources_table)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.pipeline.tables import write
from aclmoments.studies.error_sources import case_inputs, error_sources_table, markdown

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, inp, out = sm.params, sm.input, sm.output
per_case = case_inputs(inp, len(p.cases))  # one case at a time
table = error_sources_table(p.cases, p.grf, per_case, tolerance=p.engine_tolerance)
write(table, out.table, case_id=None, code=p.code)
io.write_text_atomic(table.data.to_csv(index=False, float_format="%.6g"), out.csv)
io.write_text_atomic(markdown(table.data), out.md)
