"""Snakemake script of rule uncertainty_tables: the paper's Table 1 and the peak knee and
ankle moments with 90 % intervals and the variance share of each error source
(peaks_with_intervals), and the coverage of the truth by the bands (uncertainty_coverage)."""

import pandas as pd

from aclmoments import io, runlog
from aclmoments import uncertainty as unc
from aclmoments.accuracy import truth_ic_time_s
from aclmoments.conventions import moment_tag

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
code, out = sm.params.code, sm.output
peaks = pd.concat([io.read_table(p)[0] for p in sm.input.peaks], ignore_index=True)
table1 = pd.concat([io.read_table(p)[0] for p in sm.input.table1], ignore_index=True)
rows = []
for _, r in table1.iterrows():
    for key in unc.TABLE1_KEYS:
        rows.append(
            {
                "case_id": r["case_id"],
                "quantity": key,
                "window": "first contact",
                "value": r[key],
                "p05": r[f"{key}_p05"],
                "p95": r[f"{key}_p95"],
                "draws": r["draws"],
            }
        )
for _, r in peaks.iterrows():
    rows.append(
        {
            "case_id": r["case_id"],
            "quantity": f"peak {r['axis']} ({r['unit']})",
            **{
                k: r[k] for k in peaks.columns if k not in ("case_id", "axis", "unit", "coordinate")
            },
            "value": r["peak"],
        }
    )
table = pd.DataFrame(rows).drop(columns="peak")
caption = unc.CAPTIONS["peaks_with_intervals"]
io.write_table_set(
    table,
    out.peaks_with_intervals.removesuffix(".parquet"),
    stage="peaks_with_intervals",
    caption=caption,
    code=code,
)
io.write_text_atomic(unc.peaks_markdown(table1, peaks, caption), out.peaks_with_intervals_md)

conventions = sm.params.conventions
tag = moment_tag(conventions["moment_convention"])
coverage = []
for case, band_path, truth_path in zip(
    sm.params.truth_cases, sm.input.bands, sm.input.truth, strict=True
):
    band, _ = io.read_table(band_path)
    truth, _ = io.read_table(truth_path)
    side = case["injured_side"]
    published = unc.published_truth(
        truth, side, conventions, case["body_mass_kg"], case["height_m"]
    )
    coverage += unc.coverage_rows(
        case["case_id"],
        band,
        published,
        truth_ic_time_s(truth, side),
        side,
        tag,
        window_s=tuple(sm.params.coverage_window_s),
        target=sm.params.coverage_target,
    )
caption = unc.CAPTIONS["uncertainty_coverage"]
stem = out.uncertainty_coverage.removesuffix(".parquet")
if coverage:
    io.write_table_set(coverage, stem, stage="uncertainty_coverage", caption=caption, code=code)
else:
    io.write_table_set(
        pd.DataFrame({"case_id": []}),
        stem,
        stage="uncertainty_coverage",
        caption=caption,
        code=code,
    )
md = pd.DataFrame(coverage).to_markdown(index=False, floatfmt=".3g") if coverage else ""
note = unc.coverage_note(coverage, sm.params.coverage_target)
io.write_text_atomic(f"{caption}\n\n{md}\n\n{note}\n", out.uncertainty_coverage_md)
