"""Snakemake script of rule validation_truth: one design's truth and its draws' pose files."""

import json
from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.groundtruth.generate import write_validation_design

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
records = write_validation_design(
    sm.params.design, sm.params.groundtruth, sm.params.validation, Path(sm.output.truth).parent
)
log.info("design %s: %d draws written", sm.params.design, len(records))
io.write_text_atomic(json.dumps(records, indent=1, sort_keys=True) + "\n", sm.output.draws)
