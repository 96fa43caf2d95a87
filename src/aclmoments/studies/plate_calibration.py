"""The calibrated bands on real force plates: does the band that the validation draws give the
Newton's-law estimate hold the moments of the plate's loads?

The calibrated band of a case (:mod:`aclmoments.studies.calibration`) is the case's moment
minus the estimator's error curves measured on the validation draws; its coverage is checked
there leave-one-design-out, on synthetic truths. A case with a measured force has a second,
real truth: the moments of the plate's loads (newton_euler.parquet) on the same kinematics as
those of the estimate (newton_euler_estimated.parquet). Here the estimate's calibrated band,
made with every validation draw of the case's input quality exactly as a case without a
plate would get it, is scored against the plate-load moments over the injury window after
the plate's stance start (:func:`plate_coverage_rows`): the check of the bands on data no
validation draw has seen. The plate-load moments carry the case's own pose error too, which
the estimate shares, so the check scores the load estimator's error alone, as the error
curves do.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import conventions as cv
from . import calibration as cal
from .comparison import leg_coordinates, window_mask

#: The window the coverage is scored over, after the plate's stance start (s).
WINDOW_S = (0.0, 0.15)
#: The band scored: 5th to 95th percentile.
BAND = (5, 95)


def plate_coverage_rows(
    case: dict,
    estimated: pd.DataFrame,
    measured: pd.DataFrame,
    *,
    tag: str,
    ic_time_s: float,
    stance_start_s: float,
    bw_height_Nm: float,
    residuals: pd.DataFrame,
    quality: str,
    settings: cal.BandCalibration,
) -> list[dict]:
    """One row per knee and ankle axis of the injured leg of ``case`` (case_id, injured_side):
    the fraction of the samples within :data:`WINDOW_S` of ``stance_start_s`` at which the
    plate-load moment (``measured``, newton_euler.parquet's ``{coord}_{tag}_Nm``) lies inside
    the calibrated 90 % band of the estimate (``estimated``, the same columns, on the same
    grid), the band made of the ``quality`` error curves of ``residuals`` against time after
    ``ic_time_s`` (the IC the estimator was given) with ``settings``; with the band's mean
    width and the estimate's RMS error and mean bias against the plate over the window (N m
    and % BW x height, ``bw_height_Nm`` = body weight x height)."""
    side = str(case["injured_side"])
    t = estimated["time_s"].to_numpy(float)
    if len(measured) != len(t) or not np.allclose(measured["time_s"], t, atol=1e-9):
        raise ValueError(f"case {case['case_id']}: the estimate and the plate's moments are "
                         "not on the same grid")  # fmt: skip
    columns = [f"{coord}_{tag}_Nm" for coord in leg_coordinates(side)]
    band = pd.DataFrame({"time_from_ic_s": t - ic_time_s, **{c: estimated[c] for c in columns}})
    subset = cal.calibration_subset(residuals, quality, None)
    band, info = cal.add_calibrated_bands(band, subset, side, tag, bw_height_Nm, BAND, settings)
    window = window_mask(t - stance_start_s, *WINDOW_S)
    rows = []
    for coord, col in zip(leg_coordinates(side), columns, strict=True):
        axis = coord.removeprefix(f"{side}_")
        lo_col, hi_col = cv.calibrated_column(col, BAND[0]), cv.calibrated_column(col, BAND[1])
        if lo_col not in band:
            continue
        lo, hi = band[lo_col].to_numpy(float)[window], band[hi_col].to_numpy(float)[window]
        y = measured[col].to_numpy(float)[window]
        err = estimated[col].to_numpy(float)[window] - y
        ok = np.isfinite(lo) & np.isfinite(hi) & np.isfinite(y)
        width = float(np.mean(hi[ok] - lo[ok])) if ok.any() else np.nan
        rows.append({
            "case_id": case["case_id"],
            "axis": axis,
            "quality": quality,
            "samples": int(ok.sum()),
            "coverage": float(np.mean((y[ok] >= lo[ok]) & (y[ok] <= hi[ok]))) if ok.any()
            else np.nan,
            "band_width_Nm": width,
            "band_width_pct_BWh": 100.0 * width / bw_height_Nm,
            "estimate_rms_error_pct_BWh": 100.0 * float(np.sqrt(np.mean(err**2))) / bw_height_Nm,
            "estimate_mean_bias_pct_BWh": 100.0 * float(np.mean(err)) / bw_height_Nm,
            "widening": info["calibration_widening"].get(axis, np.nan),
            "calibration_draws": info["calibration_draws"].get(axis, 0),
        })  # fmt: skip
    return rows


def caption(target: float) -> str:
    """The caption of the table."""
    return (
        "The calibrated 90 % bands on real force plates: per case with a measured force and "
        "knee or ankle axis of the injured leg, the band the validation draws' error curves "
        "give the Newton's-law estimate (every design of the case's input quality, as a case "
        "without a plate gets it), scored against the moments of the plate's loads on the same "
        "kinematics over 0-150 ms after the plate's stance start: the fraction of the samples "
        f"inside the band (target {target:.0%}), the band's mean width, the estimate's RMS "
        "error and mean bias against the plate (% BW x height), the widening of the band and "
        "the draws it was made of."
    )


def markdown(table: pd.DataFrame, target: float) -> str:
    """The caption and a Markdown table."""
    cols = ["case_id", "axis", "quality", "samples", "coverage", "band_width_pct_BWh",
            "estimate_rms_error_pct_BWh", "estimate_mean_bias_pct_BWh", "widening"]  # fmt: skip
    return caption(target) + "\n\n" + table[cols].to_markdown(index=False, floatfmt=".3g") + "\n"
