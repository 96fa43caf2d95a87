"""Snakemake script of rule fig3: the paper's Fig. 3 over all cases."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, runlog, stages  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
curves = {}
for case, sim_path, grf_path in zip(
    sm.params.cases, sm.input.simulation, sm.input.grf, strict=True
):
    sim, _ = read_table(sim_path)
    _, meta = read_table(grf_path)
    ic = meta["diagnostics"]["ic_time_s"]
    table = figures.injured_leg_table(sim, case["injured_side"], suffix="_smoothed_Nm")
    curves[stages.display_name(case)] = (
        sim["time_s"].to_numpy() - ic,
        table,
        float(case["body_mass_kg"]),
    )
for per_kg, paths in (
    (False, (sm.output.nm, sm.output.nm_svg)),
    (True, (sm.output.per_kg, sm.output.per_kg_svg)),
):
    for path in paths:
        figures.save_figure(figures.plot_fig3(curves, per_kg=per_kg), path)
