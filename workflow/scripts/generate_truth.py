"""Snakemake script of rule groundtruth: solve the designs, write truth files and pose files."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog  # noqa: E402
from aclmoments.groundtruth import generate  # noqa: E402

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
rows = generate.generate_cases(sm.params.groundtruth, Path(sm.output.rows).parent)
generate.write_rows(rows, sm.output.rows)
