"""Snakemake script of rule uncertainty_fig3: the paper's Fig. 3 with uncertainty bands."""

from aclmoments import runlog
from aclmoments.conventions import moment_tag
from aclmoments.formats import io
from aclmoments.outputs import figures

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
curves = {}
for case, path in zip(sm.params.cases, sm.input.bands, strict=True):
    band, meta = io.read_table(path)
    convention, frame = meta["moment_convention"], meta["moment_frame"]
    curves[case["case_id"]] = (band, case["injured_side"])
for per_kg, paths in (
    (False, (sm.output.nm, sm.output.get("nm_svg"))),
    (True, (sm.output.per_kg,)),
):
    fig = figures.plot_fig3_bands(
        curves, per_kg=per_kg, tag=moment_tag(convention), convention=convention, frame=frame
    )
    io.save_figure(fig, *filter(None, paths))  # the SVG with figures.svg only
