"""Snakemake script of rule accuracy_table: errors against ground truth."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages, tables  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
summaries, moments = [], []
inputs = zip(
    sm.params.cases,
    sm.input.grf,
    sm.input.simulation,
    sm.input.newton_euler,
    sm.input.truth,
    strict=True,
)
for case, grf, sim, ne, truth in inputs:
    summary, rows = stages.accuracy_case(grf, sim, ne, truth, case=case)
    summaries.append(summary)
    moments += rows
tables.write_table_set(
    summaries,
    Path(sm.output.table).with_suffix(""),
    stage="accuracy",
    caption="Accuracy against ground truth (synthetic cases): peak vertical GRF of the injured "
    "foot (error in N and %, timing error in ms), GRF RMS error (N, force vector) and COP RMS "
    "error (mm) over its first contact; knee and ankle moment errors over 0-150 ms after IC "
    "(RMS pooled over the three axes, and the largest peak error), for the simulation (sim) "
    "and the Newton-Euler inverse dynamics (id), in N m and N m/kg.",
)
tables.write_table_set(
    moments,
    Path(sm.output.moments).with_suffix(""),
    stage="accuracy_moments",
    caption="Knee and ankle moment errors against ground truth per source and axis, 0-150 ms "
    "after IC: RMS error, peak (largest magnitude) against the truth's, and timing of the peak.",
)
