"""Snakemake script of rule newton_euler: inverse dynamics -> newton_euler.parquet."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.newton_euler_case(
    sm.input.model,
    sm.input.kinematics,
    sm.input.grf,
    sm.input.com,
    sm.output.newton_euler,
    case=sm.params.case,
    tolerance=sm.params.tolerance,
)
