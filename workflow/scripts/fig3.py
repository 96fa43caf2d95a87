"""Snakemake script of rule fig3: the paper's Fig. 3 over all cases."""

from aclmoments import runlog
from aclmoments.conventions import moment_tag
from aclmoments.formats import io
from aclmoments.outputs import figures

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
curves = {}
for case, sim_path, grf_path in zip(
    sm.params.cases, sm.input.simulation, sm.input.grf, strict=True
):
    sim, sim_meta = io.read_table(sim_path)
    convention, frame = sim_meta["moment_convention"], sim_meta["moment_frame"]
    suffix = f"_smoothed_{moment_tag(convention)}_Nm"
    grf_meta = io.read_meta(grf_path)
    ic = grf_meta["diagnostics"]["ic_time_s"]
    table = figures.injured_leg_table(sim, case["injured_side"], suffix=suffix)
    curves[figures.display_name(case["case_id"], case["source"])] = (
        sim["time_s"].to_numpy() - ic,
        table,
        # The sheet's body mass, else (an OpenSim case without one) the model's.
        float(case["body_mass_kg"] or grf_meta["body_mass_kg"]),
    )
for per_kg, paths in (
    (False, (sm.output.nm, sm.output.get("nm_svg"))),
    (True, (sm.output.per_kg, sm.output.get("per_kg_svg"))),
):
    fig = figures.plot_fig3(
        curves, per_kg=per_kg, suffix=suffix, convention=convention, frame=frame
    )
    io.save_figure(fig, *filter(None, paths))  # the SVG with figures.svg only
