"""Snakemake script of rule measured_error_sources: the load error of every case with a
measured force taken apart into force and COP (each variant swaps one part of the estimate for
the plate's; aclmoments.studies.measured_error_sources.measured_error_sources_table)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.physics import engines
from aclmoments.pipeline.tables import write
from aclmoments.studies.measured_error_sources import markdown, measured_error_sources_table

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, inp, out = sm.params, sm.input, sm.output


def per_case():
    """The tables of one case at a time."""
    for k in range(len(p.cases)):
        tables = {
            "model": engines.load_model(inp.model[k]),
            "kinematics": io.read_table(inp.kinematics[k]),
            **{key: io.read_table(inp[key][k])[0] for key in ("grf", "newton_euler", "com")},
        }
        estimated, meta = io.read_table(inp.grf_estimated[k])
        yield tables | {"grf_estimated": estimated, "grf_estimated_meta": meta}


table = measured_error_sources_table(
    p.cases, per_case(), tolerance=p.engine_tolerance, grf_params=p.grf
)
write(table, out.table, case_id=None, code=p.code)
io.write_text_atomic(table.data.to_csv(index=False, float_format="%.6g"), out.csv)
io.write_text_atomic(markdown(table.data), out.md)
