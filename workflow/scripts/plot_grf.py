"""Snakemake script of rule plot_grf: GRF against time and the COP path on the foot."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, runlog, stages  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
side = case["injured_side"]
grf, meta = read_table(sm.input.grf)
kin, _ = read_table(sm.input.kinematics)
sole, feet, _ = stages.sole_trajectories(sm.input.model, kin)
pos, rot = feet[side]
sole_local = {p: rot[0].T @ (xyz[0] - pos[0]) for p, xyz in sole[side].items()}
for path in (sm.output.grf_png, sm.output.grf_svg):
    fig = figures.plot_grf(
        grf, case_id=stages.display_name(case), injured_side=side, body_mass_kg=meta["body_mass_kg"]
    )
    figures.save_figure(fig, path)
for path in (sm.output.cop_png, sm.output.cop_svg):
    fig = figures.plot_cop_on_foot(
        grf, pos, rot, sole_local, case_id=stages.display_name(case), injured_side=side
    )
    figures.save_figure(fig, path)
