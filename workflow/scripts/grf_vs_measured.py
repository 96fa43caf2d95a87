"""Snakemake script of rule grf_vs_measured: per case with a measured force, the Newton's-law
GRF and the moments computed with it against the measured force and its moments (and OpenSim's
inverse dynamics where the case names it; aclmoments.estimation.measured.grf_vs_measured_rows)."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.estimation.measured import grf_vs_measured_rows
from aclmoments.formats import io
from aclmoments.formats.opensim_io import read_storage_file
from aclmoments.outputs import tables

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
inp, keys = sm.input, ("grf", "grf_estimated", "newton_euler", "newton_euler_estimated")
references = iter(inp.reference)  # one per case that names a reference_moments_file
per_case = (  # read one case at a time
    {
        "quality": io.read_meta(inp.pose[k])["quality"],
        "grf_meta": io.read_meta(inp.grf[k]),
        **{key: io.read_table(inp[key][k])[0] for key in keys},
        "reference": read_storage_file(next(references))[1]
        if case["reference_moments_file"]
        else None,
    }
    for k, case in enumerate(sm.params.cases)
)
rows = grf_vs_measured_rows(sm.params.cases, per_case)
stem = Path(sm.output.grf_vs_measured).with_suffix("")
io.write_table_set(rows, stem, stage="grf_vs_measured", caption=tables.CAPTIONS["grf_vs_measured"],
                   code=sm.params.code)  # fmt: skip
