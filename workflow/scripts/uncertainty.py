"""Snakemake script of rule uncertainty: the bands of one case, the peaks of the injured leg's
knee and ankle moments with 90 % intervals and variance shares, and the paper's Table 1 values
with intervals (aclmoments.studies.uncertainty_bands.case_bands)."""

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.pipeline.tables import write_all
from aclmoments.studies import calibration as cal
from aclmoments.studies import uncertainty_bands as ub

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p, inp = sm.params, sm.input
batches = [io.read_table(path) for path in inp.draws]
summaries = [io.read_table(path)[0] for path in inp.summary]
calibration = inp.get("calibration")
residuals = io.read_table(calibration)[0] if calibration else None
tables = ub.case_bands(
    p.case,
    batches,
    summaries,
    io.read_table(inp.shares),
    residuals,
    quality=p.quality,
    design=p.design,
    settings=cal.BandCalibration.from_config(p.calibration),
    calibration_file=calibration,
    measured_loads=p.measured_loads,
)
write_all(tables, sm.output, case_id=p.case["case_id"], code=p.code)
