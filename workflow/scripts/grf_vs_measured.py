"""Snakemake script of rule grf_vs_measured: for every case with a measured force, the
Newton's-law estimate of the GRF and the knee and ankle moments computed with it, scored
against the measured force and the moments computed with that (and against an OpenSim
inverse-dynamics result where the case names one)."""

from pathlib import Path

from aclmoments import io, runlog, tables
from aclmoments.measured import grf_vs_measured_row, knee_ankle_moments
from aclmoments.opensim_io import body_mass_kg, read_storage_file

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
inp, code = sm.input, sm.params.code
references = iter(inp.reference)
rows = []
for k, case in enumerate(sm.params.cases):
    quality = io.read_meta(inp.pose[k])["quality"]
    measured, _ = io.read_table(inp.grf[k])
    estimated, _ = io.read_table(inp.grf_estimated[k])
    moments_measured = knee_ankle_moments(io.read_table(inp.newton_euler[k])[0])
    moments_estimated = knee_ankle_moments(io.read_table(inp.newton_euler_estimated[k])[0])
    reference = None
    if case["reference_moments_file"]:
        reference = read_storage_file(next(references))[1]
    row = grf_vs_measured_row(
        case["case_id"],
        estimated,
        measured,
        moments_estimated,
        moments_measured,
        body_mass_kg=body_mass_kg(case["body_mass_kg"], quality),
        height_m=case["height_m"],
        side=case["injured_side"],
        reference=reference,
        correspondence=quality.get("opensim_coordinates"),
    )
    row = {"case_id": row.pop("case"), **row}
    log.info("case %s: %s", case["case_id"], row)
    rows.append(row)
stem = Path(sm.output.grf_vs_measured).with_suffix("")
io.write_table_set(
    rows, stem, stage="grf_vs_measured", caption=tables.CAPTIONS["grf_vs_measured"], code=code
)
