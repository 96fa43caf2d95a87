"""Snakemake script of rule qc_case: the quality gates of one case (results/{case}/qc.parquet;
aclmoments.outputs.qc_physics.case_table)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs.qc_physics import case_table

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
cid, strict = sm.wildcards.case, sm.params.strict
grf, grf_meta = io.read_table(sm.input.grf)
metas = [io.read_meta(path) for path in (sm.input.pose, sm.input.newton_euler, sm.input.simulation)]
table = case_table(cid, metas[0], grf, grf_meta, metas[1], metas[2], strict=strict)
io.write_table(
    table,
    sm.output.qc,
    case_id=cid,
    stage="qc",
    frame="",
    params={"strict": strict},
    allow_nan=True,
    code=sm.params.code,
)
