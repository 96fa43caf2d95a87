"""Snakemake script of rule tables: the tables across cases (Parquet, CSV and Markdown;
aclmoments.outputs.tables.case_tables)."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs import tables

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
inp, code = sm.input, sm.params.code
truths = {path: io.read_meta(path)["summary"] for path in inp.truth}
per_case = (  # read one case at a time
    {
        "quality": io.read_meta(inp.pose[k])["quality"],
        "kinematics": io.read_table(inp.kinematics[k])[0],
        "grf": io.read_table(inp.grf[k]),
        **{key: io.read_meta(inp[key][k]) for key in ("newton_euler", "anthropometry")},
        "simulation": io.read_meta(inp.simulation[k]),
        "sim_vs_id": io.read_table(inp.sim_vs_id[k])[0],
        "truth": truths[case["truth_file"]] if case["truth_file"] else None,
    }
    for k, case in enumerate(sm.params.cases)
)
rows = tables.case_tables(sm.params.cases, per_case, ic_peak_window_s=sm.params.ic_peak_window_s)
for name in tables.CASE_TABLES:
    stem = Path(sm.output[name]).with_suffix("")
    io.write_table_set(rows[name], stem, stage=name, caption=tables.CAPTIONS[name], code=code)
