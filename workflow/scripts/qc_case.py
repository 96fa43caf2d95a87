"""Snakemake script of rule qc_case: the quality gates of one case (results/{case}/qc.parquet)."""

from aclmoments import io, qc, runlog

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
cid = sm.wildcards.case
_, pose_meta = io.read_table(sm.input.pose)
grf, grf_meta = io.read_table(sm.input.grf)
_, ne_meta = io.read_table(sm.input.newton_euler)
_, sim_meta = io.read_table(sm.input.simulation)
import_rows = (pose_meta.get("quality") or {}).get("gates")
if import_rows is None:
    import_rows = [
        qc.gate_row(
            cid,
            "import",
            "import_gates",
            "not available",
            message="pose.parquet holds no import gates",
        )
    ]
table = qc.case_gates(import_rows, qc.physics_gates(cid, grf, grf_meta, ne_meta, sim_meta))
for row in table.to_dict("records"):
    if row["status"] in ("warn", "fail"):
        log.warning("case %s: gate %s %s: %s", cid, row["gate"], row["status"], row["message"])
log.info("case %s: quality gates %s", cid, qc.worst_status(table.to_dict("records")))
bad = qc.failed(table.to_dict("records"))
if sm.params.strict and bad:
    raise qc.QcGateFailed(
        f"case {cid}: gate {bad[0]['gate']} failed ({bad[0]['message']}); qc.strict is on, "
        "the run stops here (results/tables/qc.md lists every gate once qc.strict is off)"
    )
io.write_table(
    table,
    sm.output.qc,
    case_id=cid,
    stage="qc",
    frame="",
    params={"strict": sm.params.strict},
    allow_nan=True,
    code=sm.params.code,
)
