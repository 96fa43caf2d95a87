"""Snakemake script of rule case_figures: every figure of one case in one job
(aclmoments.outputs.case_figures), each saved as {name}_png and, where the rule has it,
{name}_svg (with figures.svg)."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering; before MuJoCo is imported

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.outputs.case_figures import TABLES, case_figures  # noqa: E402
from aclmoments.physics import engines  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
out = sm.output
tables = {key: io.read_table(sm.input[key]) for key in TABLES}
mj, _, cmap = engines.load_model(sm.input.model)
for name, figure in case_figures(sm.params.case, mj, cmap, tables):
    paths = [out[f"{name}_{ext}"] for ext in ("png", "svg") if f"{name}_{ext}" in out.keys()]
    io.save_figure(figure, *paths)
