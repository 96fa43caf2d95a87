"""Snakemake script of rule sim_vs_id: Fig. 2 and the per-case comparison table."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.sim_vs_id_case(
    sm.input.simulation,
    sm.input.newton_euler,
    sm.input.grf,
    table_path=sm.output.table,
    fig2_paths=(sm.output.fig2, sm.output.fig2_svg),
    six_paths=(sm.output.six, sm.output.six_svg),
    case=sm.params.case,
)
