"""Comparing joint-moment curves: simulation against inverse dynamics, estimate against truth.

Windows are in time after initial contact (IC). The peak of a curve in a window is its value of
largest magnitude, with its sign; the RMS difference and the Pearson correlation are computed
on the samples both curves share in the window (after interpolating the second onto the first's
time stamps).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import conventions as cv

KNEE_ANKLE = tuple(
    name
    for side in cv.SIDES
    for joint in ("knee", "ankle")
    for name, _ in cv.JOINT_HINGES[f"{side}_{joint}"]
)


def leg_coordinates(side: str) -> tuple[str, ...]:
    """The six knee and ankle coordinates of one side (knee first)."""
    return tuple(
        name for joint in ("knee", "ankle") for name, _ in cv.JOINT_HINGES[f"{side}_{joint}"]
    )


def window_mask(t_from_ic_s: np.ndarray, start_s: float, end_s: float) -> np.ndarray:
    return (t_from_ic_s >= start_s - 1e-9) & (t_from_ic_s <= end_s + 1e-9)


def peak(
    t_from_ic_s: np.ndarray, x: np.ndarray, start_s: float, end_s: float
) -> tuple[float, float]:
    """(value, time after IC) of the largest-magnitude sample in the window; NaN if empty."""
    mask = window_mask(t_from_ic_s, start_s, end_s)
    if not mask.any():
        return float("nan"), float("nan")
    i = np.flatnonzero(mask)[int(np.argmax(np.abs(x[mask])))]
    return float(x[i]), float(t_from_ic_s[i])


def rms_and_correlation(
    t_a: np.ndarray, a: np.ndarray, t_b: np.ndarray, b: np.ndarray, start_s: float, end_s: float
) -> tuple[float, float]:
    """RMS of (a - b) and Pearson r over the window, b interpolated onto a's times."""
    mask = window_mask(t_a, start_s, end_s) & (t_a >= t_b[0]) & (t_a <= t_b[-1])
    if mask.sum() < 3:
        return float("nan"), float("nan")
    x = a[mask]
    y = np.interp(t_a[mask], t_b, b)
    rms = float(np.sqrt(np.mean((x - y) ** 2)))
    if np.std(x) < 1e-12 or np.std(y) < 1e-12:
        return rms, float("nan")
    return rms, float(np.corrcoef(x, y)[0, 1])


def compare_curves(
    case_id: str,
    t_a: np.ndarray,
    a: pd.DataFrame,
    t_b: np.ndarray,
    b: pd.DataFrame,
    coords: tuple[str, ...],
    *,
    labels: tuple[str, str],
    peak_window_s: tuple[float, float] = (0.0, 0.1),
    rms_window_s: tuple[float, float] = (0.0, 0.15),
    body_mass_kg: float | None = None,
) -> list[dict]:
    """One row per coordinate: peaks of both curves and their times, RMS difference and r.

    ``t_a`` and ``t_b`` are times after IC (s); ``a`` and ``b`` hold ``{coord}_Nm`` columns.
    """
    la, lb = labels
    rows = []
    for coord in coords:
        x, y = a[f"{coord}_Nm"].to_numpy(), b[f"{coord}_Nm"].to_numpy()
        pa, ta = peak(t_a, x, *peak_window_s)
        pb, tb = peak(t_b, y, *peak_window_s)
        rms, r = rms_and_correlation(t_a, x, t_b, y, *rms_window_s)
        joint, axis = _joint_axis(coord)
        row = {
            "case_id": case_id,
            "coordinate": coord,
            "joint": joint,
            "axis": axis,
            f"peak_{la}_Nm": pa,
            f"peak_time_{la}_ms": 1000 * ta,
            f"peak_{lb}_Nm": pb,
            f"peak_time_{lb}_ms": 1000 * tb,
            "peak_difference_Nm": pa - pb,
            "peak_time_difference_ms": 1000 * (ta - tb),
            "rms_difference_Nm": rms,
            "correlation": r,
        }
        if body_mass_kg:
            for key in (
                f"peak_{la}_Nm",
                f"peak_{lb}_Nm",
                "peak_difference_Nm",
                "rms_difference_Nm",
            ):
                row[key.replace("_Nm", "_Nm_kg")] = row[key] / body_mass_kg
        rows.append(row)
    return rows


def _joint_axis(coord: str) -> tuple[str, str]:
    for joint in cv.JOINTS:
        if coord.startswith(joint + "_"):
            return joint, coord.removeprefix(joint + "_")
    raise ValueError(f"{coord!r} is not a joint coordinate")


def best_lag_s(
    t_a: np.ndarray,
    a: np.ndarray,
    t_b: np.ndarray,
    b: np.ndarray,
    start_s: float,
    end_s: float,
    max_lag_s: float = 0.05,
    step_s: float = 0.001,
) -> float:
    """The time shift of curve a against curve b (s, positive: a is late) that minimises
    their RMS difference over the window (b's window; a is read at t + lag)."""
    mask = window_mask(t_b, start_s, end_s)
    lags = np.arange(-max_lag_s, max_lag_s + step_s / 2, step_s)
    errors = [np.sqrt(np.mean((np.interp(t_b[mask] + lag, t_a, a) - b[mask]) ** 2)) for lag in lags]
    return float(lags[int(np.argmin(errors))])


def high_frequency_rms(x: np.ndarray, window_samples: int = 21) -> float:
    """RMS of what a triangular weighted average of ``window_samples`` removes: the noise."""
    from .smoothing import weighted_moving_average

    return float(np.sqrt(np.mean((x - weighted_moving_average(x, window_samples)) ** 2)))
