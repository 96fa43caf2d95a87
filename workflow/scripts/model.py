"""Snakemake script of rule model: anthropometry.parquet -> model.xml, model_contact.xml."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
stages.model_case(
    sm.input.table,
    sm.output.model,
    sm.output.contact_model,
    case=sm.params.case,
    timestep_s=sm.params.timestep_s,
    contact_friction=sm.params.contact_friction,
    contact_radius_m=sm.params.contact_radius_m,
)
