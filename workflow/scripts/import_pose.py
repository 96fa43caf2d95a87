"""Snakemake script of rule import_pose: pose file -> results/{case}/pose.parquet."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.import_case(
    sm.params.case,
    sm.output.pose,
    preset_dirs=tuple(sm.params.preset_dirs),
    fold_warn_m=sm.params.fold_warn_m,
)
