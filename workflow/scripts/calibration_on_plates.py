"""Snakemake script of rule calibration_on_plates: the calibrated bands of the Newton's-law
estimate of every case with a measured force against the plate-load moments
(aclmoments.studies.plate_calibration)."""

import logging

import mujoco
import pandas as pd

from aclmoments import runlog
from aclmoments.conventions import G_M_S2, moment_tag
from aclmoments.estimation.measured import measured_stance
from aclmoments.formats import io
from aclmoments.pipeline.tables import StageTable, write
from aclmoments.studies import calibration as cal
from aclmoments.studies import plate_calibration as pc
from aclmoments.studies.accuracy import published_truth

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
log = logging.getLogger("aclmoments.calibration_on_plates")
p, inp, out = sm.params, sm.input, sm.output
residuals, _ = io.read_table(inp.calibration)
settings = cal.BandCalibration.from_config(p.calibration)
rows = []
for k, case in enumerate(p.cases):
    plate = io.read_table(inp.newton_euler[k])[0]
    estimate = io.read_table(inp.newton_euler_estimated[k])[0]
    grf = io.read_table(inp.grf[k])[0]
    diagnostics = io.read_table(inp.grf_estimated[k])[1].get("diagnostics") or {}
    stance = measured_stance(grf, case["injured_side"])
    if stance is None:
        raise ValueError(f"case {case['case_id']}: the plate never loads the "
                         f"{case['injured_side']} foot ({inp.grf[k]})")  # fmt: skip
    mass = float(sum(mujoco.MjModel.from_xml_path(inp.model[k]).body_mass))
    side, height = case["injured_side"], float(case["height_m"])
    angles = io.read_table(inp.kinematics[k])[0]
    moments = [published_truth(table, side, p.conventions, mass, height, angles=angles)
               for table in (estimate, plate)]  # fmt: skip
    ic, ic_source = diagnostics.get("ic_time_s"), "the estimate's IC"
    if ic is None:
        ic, ic_source = float(stance[0]), "the plate's stance start: the estimate found no IC"
        log.warning("case %s: %s", case["case_id"], ic_source)
    first = len(rows)
    rows += pc.plate_coverage_rows(
        case, *moments,
        tag=moment_tag(p.conventions["moment_convention"]),
        ic_time_s=ic, stance_start_s=float(stance[0]),
        bw_height_Nm=mass * G_M_S2 * height, residuals=residuals,
        quality=p.qualities[k], settings=settings,
    )  # fmt: skip
    for row in rows[first:]:
        row["band_timed_from"] = ic_source
table = pd.DataFrame(rows)
target = float(p.calibration["coverage_target"])
meta = {"caption": pc.caption(target), "calibration_file": inp.calibration}
write(StageTable(table, "calibration_on_plates", "", {"cases": p.cases}, meta, allow_nan=True),
      out.calibration_on_plates, case_id=None, code=p.code)  # fmt: skip
io.write_text_atomic(table.to_csv(index=False, float_format="%.6g"), out.calibration_on_plates_csv)
io.write_text_atomic(pc.markdown(table, target), out.calibration_on_plates_md)
