"""Snakemake script of rule overview: kinematics, GRF and moments on one time axis."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, runlog, stages  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
kin, _ = read_table(sm.input.kinematics)
grf, meta = read_table(sm.input.grf)
sim, _ = read_table(sm.input.simulation)
ne, _ = read_table(sm.input.newton_euler)
for path in (sm.output.png, sm.output.svg):
    fig = figures.plot_overview(
        kin,
        grf,
        sim,
        ne,
        ic_time_s=meta["diagnostics"]["ic_time_s"],
        side=case["injured_side"],
        case_id=stages.display_name(case),
    )
    figures.save_figure(fig, path)
