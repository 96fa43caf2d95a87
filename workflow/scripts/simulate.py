"""Snakemake script of rule simulate: tracking simulation -> simulation.parquet."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.simulation_case(
    sm.input.model,
    sm.input.kinematics,
    sm.input.grf,
    sm.output.simulation,
    case=sm.params.case,
    config_sim=sm.params.simulation,
)
