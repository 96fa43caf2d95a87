"""Snakemake script of rule uncertainty_overview: one case's GRF and knee and ankle moments
with uncertainty bands."""

from aclmoments import figures, io, runlog
from aclmoments.conventions import moment_tag

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
band, meta = io.read_table(sm.input.bands)
convention, frame = meta["moment_convention"], meta["moment_frame"]
fig = figures.plot_overview_bands(
    band,
    side=case["injured_side"],
    case_id=case["case_id"],
    tag=moment_tag(convention),
    convention=convention,
    frame=frame,
)
io.save_figure(fig, sm.output.png, sm.output.svg)
