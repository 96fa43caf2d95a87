"""Calibrated error bands from the validation draws: the estimator's own error, measured.

The Monte-Carlo bands of :mod:`aclmoments.uncertainty` perturb the inputs (pose error, body,
IC, COP, cutoff) and rerun the chain, so they show how far the moments move with the
inputs; they do not show the estimator's systematic error (a COP model, a smoothed impact),
which moves the median itself. The validation draws measure that error directly: every
draw of every design has a truth.

Residual curves
    For every validation draw, per knee and ankle axis of the injured leg: the published
    moment of the inverse dynamics minus the truth's, in % of body weight times height (so
    that one body's error transfers to another), on a common grid of time after the IC the
    estimator was given (:func:`residual_curves`), as the bands of a real case are timed.

Calibrated band
    For a case of input quality Q: the case's own moment minus each residual curve of the
    quality-Q draws (scaled by the case's body weight times height), and the percentiles of
    that set at every time (:func:`calibrated_percentiles`): where the truth lies if the
    estimator errs on the case as it erred on the draws. For a truth case, the draws of
    its own design are left out (leave-one-design-out), so its coverage is measured on
    designs the calibration has not seen; a real case uses every design.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .comparison import leg_coordinates

#: Grid of the residual curves: time after the given IC (s).
GRID_STEP_S = 0.005


def residual_curves(
    moments: pd.DataFrame,
    truth: pd.DataFrame,
    ic_s: float,
    side: str,
    tag: str,
    window_s: tuple[float, float],
) -> pd.DataFrame:
    """Long table (axis, time_from_ic_s, residual_pct_BWh) of one draw.

    ``moments``: the draw's newton_euler.parquet (``time_s`` and ``{coord}_{tag}_pct_BWh``);
    ``truth``: the truth's published moments on its own ``time_s`` with the same columns.
    Both are interpolated on :data:`GRID_STEP_S` steps of ``window_s`` after ``ic_s``, the
    IC the estimator was given (only where both cover the time)."""
    grid = np.arange(window_s[0], window_s[1] + 1e-9, GRID_STEP_S)
    times = ic_s + grid
    t_est = moments["time_s"].to_numpy(float)
    t_true = truth["time_s"].to_numpy(float)
    inside = (times >= max(t_est[0], t_true[0]) - 1e-9) & (
        times <= min(t_est[-1], t_true[-1]) + 1e-9
    )
    rows = []
    for coord in leg_coordinates(side):
        col = f"{coord}_{tag}_pct_BWh"
        est = np.interp(times[inside], t_est, moments[col].to_numpy(float))
        true = np.interp(times[inside], t_true, truth[col].to_numpy(float))
        rows.append(
            pd.DataFrame(
                {
                    "axis": coord.removeprefix(f"{side}_"),
                    "time_from_ic_s": np.round(grid[inside], 6),
                    "residual_pct_BWh": est - true,
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def calibrated_percentiles(
    time_from_ic_s: np.ndarray,
    values_Nm: np.ndarray,
    residuals: pd.DataFrame,
    axis: str,
    bw_height_Nm: float,
    percentiles,
) -> np.ndarray | None:
    """Percentiles (P, T) of the case's moment ``values_Nm`` (T,) minus every residual curve
    (estimate minus truth) of ``axis`` in ``residuals`` (columns draw_id, axis,
    time_from_ic_s, residual_pct_BWh), each scaled by ``bw_height_Nm / 100`` and
    interpolated to ``time_from_ic_s``: where the truth may lie, given the errors the
    estimator made on the validation draws. Outside the residuals' time span the percentiles
    are NaN. None without residual curves of the axis."""
    sub = residuals[residuals["axis"] == axis]
    if sub.empty:
        return None
    grid = np.sort(sub["time_from_ic_s"].unique())
    wide = sub.pivot_table(
        index="draw_id", columns="time_from_ic_s", values="residual_pct_BWh", aggfunc="first"
    ).reindex(columns=grid)
    t = np.asarray(time_from_ic_s, float)
    inside = (t >= grid[0] - 1e-9) & (t <= grid[-1] + 1e-9)
    curves = np.full((len(wide), len(t)), np.nan)
    for i, row in enumerate(wide.to_numpy(float)):
        ok = np.isfinite(row)
        if ok.sum() >= 2:
            curves[i, inside] = np.interp(t[inside], grid[ok], row[ok], np.nan, np.nan)
    # The truth is the estimate minus its error: each curve is one plausible error.
    shifted = np.asarray(values_Nm, float)[None, :] - curves * (bw_height_Nm / 100.0)
    out = np.full((len(percentiles), len(t)), np.nan)
    enough = np.sum(np.isfinite(shifted), axis=0) >= 2
    if enough.any():
        out[:, enough] = np.nanpercentile(shifted[:, enough], percentiles, axis=0)
    return out


def calibration_subset(
    residuals: pd.DataFrame, quality: str, leave_out_design: str | None
) -> pd.DataFrame:
    """The residual curves of one input quality, without those of ``leave_out_design``."""
    keep = residuals["quality"] == quality
    if leave_out_design is not None:
        keep &= residuals["design"] != leave_out_design
    return residuals[keep]


def calibrated_column(column: str, pct: int) -> str:
    """``right_knee_valgus_ext_Nm`` -> ``right_knee_valgus_ext_cal_p05_Nm``."""
    if not column.endswith("_Nm"):
        raise ValueError(f"not a moment column in N m: {column!r}")
    return f"{column.removesuffix('_Nm')}_cal_p{pct:02d}_Nm"


def add_calibrated_bands(
    band: pd.DataFrame,
    residuals: pd.DataFrame,
    side: str,
    tag: str,
    bw_height_Nm: float,
    percentiles,
) -> tuple[pd.DataFrame, dict]:
    """``band`` (uncertainty.parquet: ``time_from_ic_s`` and the deterministic chain's
    ``{coord}_{tag}_Nm``) with the calibrated percentiles of the injured leg's knee and ankle
    moments (:func:`calibrated_column`), and what they were made of."""
    out = band.copy()
    t = out["time_from_ic_s"].to_numpy(float)
    draws = {}
    for coord in leg_coordinates(side):
        col = f"{coord}_{tag}_Nm"
        axis = coord.removeprefix(f"{side}_")
        pct = calibrated_percentiles(
            t, out[col].to_numpy(float), residuals, axis, bw_height_Nm, percentiles
        )
        if pct is None:
            continue
        draws[axis] = int(residuals.loc[residuals["axis"] == axis, "draw_id"].nunique())
        for i, p in enumerate(percentiles):
            out[calibrated_column(col, p)] = pct[i]
    return out, {"calibration_draws": draws}
