"""Snakemake script of rule uncertainty: the bands of one case (percentiles of the draws of
every batch against time), the peaks of the injured leg's knee and ankle moments with their
90 % intervals and variance shares, and the paper's Table 1 values with intervals."""

import pandas as pd

from aclmoments import calibration as cal
from aclmoments import io, runlog
from aclmoments import uncertainty as unc
from aclmoments.conventions import moment_tag
from aclmoments.grf import G_M_S2

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, code = sm.params.case, sm.params.code
cid = case["case_id"]
tables, metas = zip(*(io.read_table(p) for p in sm.input.draws), strict=True)
draws = pd.concat([t[t["source"] == "all"] for t in tables], ignore_index=True)
draws = draws.sort_values(["time_s", "draw"], kind="stable").reset_index(drop=True)
nominal = tables[0][tables[0]["source"] == "nominal"].reset_index(drop=True)
shares, shares_meta = io.read_table(sm.input.shares)
shares = shares[shares["source"] != "nominal"]
summary = pd.concat([io.read_table(p)[0] for p in sm.input.summary], ignore_index=True)
nominal_row = summary[summary["source"] == "nominal"].iloc[0].to_dict()
summary = summary[summary["source"] == "all"]
meta = metas[0]
tag = moment_tag(meta["moment_convention"])
band = unc.bands(draws.drop(columns="source"), nominal)
calibration = {"calibration": "none (uncertainty.calibration_file is null)"}
if sm.input.get("calibration"):
    # The estimator's own error, measured on the validation draws of the case's quality
    # (a truth case without its own design's draws).
    residuals, _ = io.read_table(sm.input.calibration)
    subset = cal.calibration_subset(residuals, sm.params.quality, sm.params.design)
    # The deterministic chain's body mass (a case with a model file takes the model's).
    mass = float(nominal["body_mass_kg"].iloc[0])
    bw_height = mass * G_M_S2 * float(case["height_m"])
    band, calibration = cal.add_calibrated_bands(
        band, subset, case["injured_side"], tag, bw_height, unc.PERCENTILES, sm.params.pool_s
    )
    calibration |= {
        "calibration_quality": sm.params.quality,
        "calibration_left_out_design": sm.params.design,
        "calibration_file": str(sm.input.calibration),
    }
    log.info("case %s: calibrated bands %s", cid, calibration)
cost = [m["cost"] for m in (*metas, shares_meta)]
n_draws = int(draws["draw"].nunique())
log.info("case %s: %d draws, %d share draws, cost %s", cid, n_draws, len(shares["draw"]), cost)
extra = {
    "draws": n_draws,
    "percentiles": list(unc.PERCENTILES),
    "cost": cost,
    "nominal_ic_time_s": meta["nominal_ic_time_s"],
    "seeds": meta["seeds"],
    "moment_convention": meta["moment_convention"],
    "moment_frame": meta["moment_frame"],
    "columns": "{coord}_{tag}_{unit}: the deterministic chain (inverse dynamics); "
    "{coord}_{tag}_pNN_{unit}: the NNth percentile of the draws; N m/kg per the draw's own "
    "body mass; {coord}_{tag}_cal_pNN_Nm: the NNth percentile of the deterministic chain "
    "minus the validation draws' error curves (aclmoments.calibration)",
    **calibration,
}
io.write_table(
    band,
    sm.output.bands,
    case_id=cid,
    stage="uncertainty",
    frame="published knee and ankle moments (inverse dynamics) and the injured foot's GRF "
    "(heading frame) against time after the deterministic IC",
    params=metas[0]["params"],
    extra=extra,
    allow_nan=bool(sm.input.get("calibration")),  # calibrated bands: NaN past the draws' span
    code=code,
)
peaks = unc.peak_rows(case, nominal, draws, shares, case["injured_side"], tag)
table1 = unc.table1_row(case, nominal_row, summary)
io.write_table(
    pd.DataFrame(peaks),
    sm.output.peaks,
    case_id=cid,
    stage="uncertainty_peaks",
    frame="peaks of the published moments in the windows after IC",
    params=metas[0]["params"],
    extra=extra,
    allow_nan=True,
    code=code,
)
io.write_table(
    pd.DataFrame([table1]),
    sm.output.table1,
    case_id=cid,
    stage="uncertainty_table1",
    frame="Table 1 values (deg, N, BW, s) with the 5th and 95th percentiles of the draws",
    params=metas[0]["params"],
    extra=extra,
    allow_nan=True,
    code=code,
)
