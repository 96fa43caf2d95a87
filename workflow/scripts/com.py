"""Snakemake script of rule com: model.xml + kinematics.parquet -> com.parquet."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.com_case(sm.input.model, sm.input.kinematics, sm.output.com, case=sm.params.case)
