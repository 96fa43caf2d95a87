"""Snakemake script of rule accuracy_table: errors against ground truth."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs import tables
from aclmoments.studies.accuracy import case_accuracy

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
summaries, moments = [], []
for k, case in enumerate(sm.params.cases):
    tables_of_case = (
        io.read_table(sm.input[key][k])[0] for key in ("grf", "simulation", "newton_euler", "truth")
    )
    meta = io.read_meta(sm.input["newton_euler"][k])
    summary, rows = case_accuracy(
        case["case_id"],
        case["injured_side"],
        case["body_mass_kg"],
        *tables_of_case,
        convention=meta["moment_convention"],
        frame=meta["moment_frame"],
        height_m=case["height_m"],
    )
    summaries.append(summary)
    moments += rows
for rows, stem in ((summaries, sm.output.table), (moments, sm.output.moments)):
    name = Path(stem).stem
    io.write_table_set(
        rows,
        Path(stem).with_suffix(""),
        stage=name,
        caption=tables.CAPTIONS[name],
        code=sm.params.code,
    )
