"""Snakemake script of rule uncertainty_tables: the paper's Table 1 and the peak knee and
ankle moments with 90 % intervals and variance shares (peaks_with_intervals), and the coverage
of the truth by the bands (uncertainty_coverage); aclmoments.studies.uncertainty_bands."""

import pandas as pd

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.studies import uncertainty_bands as ub

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, inp, out = sm.params, sm.input, sm.output
peaks = pd.concat([io.read_table(path)[0] for path in inp.peaks], ignore_index=True)
table1 = pd.concat([io.read_table(path)[0] for path in inp.table1], ignore_index=True)
caption = ub.CAPTIONS["peaks_with_intervals"]
io.write_table_set(
    ub.peaks_with_intervals(table1, peaks),
    out.peaks_with_intervals.removesuffix(".parquet"),
    stage="peaks_with_intervals",
    caption=caption,
    code=p.code,
)
io.write_text_atomic(ub.peaks_markdown(table1, peaks, caption), out.peaks_with_intervals_md)
bands = [io.read_table(path)[0] for path in inp.bands]
truths = [io.read_table(path)[0] for path in inp.truth]
coverage = ub.coverage_table(
    p.truth_cases, bands, truths, p.conventions, p.coverage_window_s, p.coverage_target
)
caption = ub.CAPTIONS["uncertainty_coverage"]
stem = out.uncertainty_coverage.removesuffix(".parquet")
io.write_table_set(coverage, stem, stage="uncertainty_coverage", caption=caption, code=p.code)
md = ub.coverage_markdown(coverage, caption, p.coverage_target)
io.write_text_atomic(md, out.uncertainty_coverage_md)
