"""Snakemake script of rule plot_kinematics: knee and ankle angles of the injured side."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, runlog, stages  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
case = sm.params.case
pose, _ = read_table(sm.input.pose)
kin, _ = read_table(sm.input.kinematics)
_, grf_meta = read_table(sm.input.grf)
ic = grf_meta["diagnostics"].get("ic_time_s")  # given in the cases sheet, or detected
for path in (sm.output.png, sm.output.svg):
    fig = figures.plot_knee_ankle_angles(
        pose,
        kin,
        side=case["injured_side"],
        case_id=stages.display_name(case),
        ic_time_s=ic,
    )
    figures.save_figure(fig, path)
