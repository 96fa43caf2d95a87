"""Snakemake script of rule groundtruth: solve the designs, write truth files and pose files."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.groundtruth import generate

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
rows = generate.generate_cases(sm.params.groundtruth, Path(sm.output.rows).parent)
generate.write_rows(rows, sm.output.rows)
