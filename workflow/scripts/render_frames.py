"""Snakemake script of rule render_frames: MuJoCo offscreen frames (or stick figures)."""

import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # before MuJoCo is imported
sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import figures, render, runlog, stages  # noqa: E402
from aclmoments.io import read_table  # noqa: E402

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case = sm.params.case
kin, _ = read_table(sm.input.kinematics)
grf, meta = read_table(sm.input.grf)
fig, how = render.model_frames_figure(
    sm.input.model,
    kin,
    grf,
    meta["diagnostics"],
    case_id=stages.display_name(case),
    injured_side=case["injured_side"],
)
log.info("case %s: model frames drawn with %s", case["case_id"], how)
figures.save_figure(fig, sm.output.png)
