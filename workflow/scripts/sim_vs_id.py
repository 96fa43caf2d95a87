"""Snakemake script of rule sim_vs_id: simulation against inverse dynamics of one case."""

import pandas as pd

from aclmoments import io, runlog
from aclmoments.comparison import sim_vs_id_rows

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
sim, _ = io.read_table(sm.input.simulation)
ne, _ = io.read_table(sm.input.newton_euler)
ic = io.read_meta(sm.input.grf)["diagnostics"].get("ic_time_s")
rows = sim_vs_id_rows(case["case_id"], sim, ne, ic, case["body_mass_kg"])
io.write_table(
    pd.DataFrame(rows),
    sm.output.table,
    case_id=case["case_id"],
    stage="sim_vs_id",
    frame="",
    params=case,
    allow_nan=True,
    extra={
        "caption": "Simulation (sim) against inverse dynamics (id): peak in 0-100 ms after IC "
        "and its time, RMS difference and correlation in 0-150 ms."
    },
    code=sm.params.code,
)
