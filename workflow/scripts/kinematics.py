"""Snakemake script of rule kinematics: pose.parquet -> kinematics.parquet."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.kinematics_case(
    sm.input.pose,
    sm.output.kinematics,
    case=sm.params.case,
    analysis_rate_hz=sm.params.analysis_rate_hz,
    smoothing=sm.params.smoothing,
)
