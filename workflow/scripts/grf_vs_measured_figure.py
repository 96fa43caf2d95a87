"""Snakemake script of rule grf_vs_measured_figure: the estimated against the measured GRF of
one case, and the knee and ankle moments computed with each (and OpenSim's where given)."""

from aclmoments import runlog
from aclmoments.estimation.measured import knee_ankle_moments
from aclmoments.formats import io
from aclmoments.formats.opensim_io import body_mass_kg, read_storage_file
from aclmoments.outputs import figures

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case, inp, out = sm.params.case, sm.input, sm.output
quality = io.read_meta(inp.pose)["quality"]
reference = read_storage_file(inp.reference[0])[1] if inp.reference else None
fig = figures.plot_grf_vs_measured(
    io.read_table(inp.grf_estimated)[0],
    io.read_table(inp.grf)[0],
    knee_ankle_moments(io.read_table(inp.newton_euler_estimated)[0]),
    knee_ankle_moments(io.read_table(inp.newton_euler)[0]),
    case_id=figures.display_name(case["case_id"], case["source"]),
    side=case["injured_side"],
    body_mass_kg=body_mass_kg(case["body_mass_kg"], quality),
    height_m=case["height_m"],
    reference=reference,
    correspondence=quality.get("opensim_coordinates"),
)
io.save_figure(fig, *filter(None, (out.png, out.get("svg"))))  # the SVG with figures.svg only
