"""Comparing joint-moment curves: simulation against inverse dynamics, estimate against truth.

Windows are in time after initial contact (IC). The peak of a curve in a window is its value of
largest magnitude, with its sign; the RMS difference and the Pearson correlation are computed
on the samples both curves share in the window (after interpolating the second onto the first's
time stamps).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..errors import NoContactError

KNEE_ANKLE = tuple(
    name
    for side in cv.SIDES
    for joint in ("knee", "ankle")
    for name, _ in cv.JOINT_HINGES[f"{side}_{joint}"]
)


#: Peaks within this time after IC are flagged (``peak_*_near_ic``).
IC_PEAK_WINDOW_S = 0.02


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
    suffix: str = "_Nm",
) -> list[dict]:
    """One row per coordinate: peaks of both curves and their times, RMS difference and r.

    ``t_a`` and ``t_b`` are times after IC (s); ``a`` and ``b`` hold ``{coord}{suffix}``
    columns (e.g. ``_ext_Nm``); the output's moment columns carry the suffix's convention
    tag (``peak_sim_ext_Nm``).
    """
    la, lb = labels
    unit = suffix.removeprefix("_")  # 'Nm', 'ext_Nm' or 'int_Nm'
    rows = []
    for coord in coords:
        x, y = a[f"{coord}{suffix}"].to_numpy(), b[f"{coord}{suffix}"].to_numpy()
        pa, ta = peak(t_a, x, *peak_window_s)
        pb, tb = peak(t_b, y, *peak_window_s)
        rms, r = rms_and_correlation(t_a, x, t_b, y, *rms_window_s)
        joint, axis = _joint_axis(coord)
        row = {
            "case_id": case_id,
            "coordinate": coord,
            "joint": joint,
            "axis": axis,
            f"peak_{la}_{unit}": pa,
            f"peak_time_{la}_ms": 1000 * ta,
            f"peak_{lb}_{unit}": pb,
            f"peak_time_{lb}_ms": 1000 * tb,
            f"peak_difference_{unit}": pa - pb,
            "peak_time_difference_ms": 1000 * (ta - tb),
            f"rms_difference_{unit}": rms,
            "correlation": r,
            # A peak this close to IC is likely an impact artefact of the loads.
            f"peak_{la}_near_ic": bool(ta <= IC_PEAK_WINDOW_S + 1e-9),
            f"peak_{lb}_near_ic": bool(tb <= IC_PEAK_WINDOW_S + 1e-9),
        }
        if body_mass_kg:
            for key in (
                f"peak_{la}_{unit}",
                f"peak_{lb}_{unit}",
                f"peak_difference_{unit}",
                f"rms_difference_{unit}",
            ):
                row[key.removesuffix("_Nm") + "_Nm_kg"] = row[key] / body_mass_kg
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
    from ..estimation.smoothing import weighted_moving_average

    return float(np.sqrt(np.mean((x - weighted_moving_average(x, window_samples)) ** 2)))


def sim_vs_id_rows(
    case_id: str,
    sim: pd.DataFrame,
    ne: pd.DataFrame,
    ic_time_s: float | None,
    body_mass_kg: float,
    suffix: str = "_Nm",
) -> list[dict]:
    """Simulation (simulation.parquet) against inverse dynamics (newton_euler.parquet) for
    every knee and ankle coordinate (columns ``{coord}{suffix}``): :func:`compare_curves`
    with labels ``sim`` and ``id``."""
    if ic_time_s is None:
        raise NoContactError(
            f"case {case_id}: no initial contact of the injured foot was found in the GRF "
            "stage, so there is nothing to compare after it; give ic_time_s in the cases sheet, "
            "or check metres_per_unit, the frame rate and the grf contact thresholds"
        )
    return compare_curves(
        case_id,
        sim["time_s"].to_numpy() - ic_time_s,
        sim,
        ne["time_s"].to_numpy() - ic_time_s,
        ne,
        KNEE_ANKLE,
        labels=("sim", "id"),
        body_mass_kg=float(body_mass_kg),
        suffix=suffix,
    )


def truth_moment_rms(
    times_s: np.ndarray,
    moments: pd.DataFrame,
    truth: pd.DataFrame,
    ic_time_s: float,
    side: str,
    window_s=(0.0, 0.15),
) -> float:
    """RMS error (N m) of the six knee and ankle moments of ``side`` against the truth over
    ``window_s`` after IC (all six pooled)."""
    errors = []
    for coord in leg_coordinates(side):
        rms, _ = rms_and_correlation(
            times_s - ic_time_s,
            moments[f"{coord}_Nm"].to_numpy(),
            truth["time_s"].to_numpy() - ic_time_s,
            truth[f"{coord}_Nm"].to_numpy(),
            *window_s,
        )
        errors.append(rms)
    return float(np.sqrt(np.nanmean(np.square(errors))))


def input_quality_rows(
    case_id: str,
    sim: pd.DataFrame,
    truth: pd.DataFrame,
    ic_time_s: float,
    side: str,
    suffix: str = "_Nm",
) -> list[dict]:
    """Per knee and ankle coordinate of ``side``: the time shift of the simulated moment
    against the truth, its high-frequency noise (and the truth's own), RMS error and
    correlation over 0-150 ms after IC; both tables hold ``{coord}{suffix}`` columns in the
    same convention (the output's moment columns carry its tag)."""
    unit = suffix.removeprefix("_")
    t = sim["time_s"].to_numpy() - ic_time_s
    t_truth = truth["time_s"].to_numpy() - ic_time_s
    rows = []
    for coord in leg_coordinates(side):
        x, y = sim[f"{coord}{suffix}"].to_numpy(), truth[f"{coord}{suffix}"].to_numpy()
        window = window_mask(t, 0.0, 0.15)
        rms, r = rms_and_correlation(t, x, t_truth, y, 0.0, 0.15)
        rows.append(
            {
                "case_id": case_id,
                "coordinate": coord,
                "shift_ms": 1000 * best_lag_s(t, x, t_truth, y, 0.0, 0.15),
                f"noise_{unit}": high_frequency_rms(x[window]),
                f"truth_noise_{unit}": high_frequency_rms(y[window_mask(t_truth, 0.0, 0.15)]),
                f"rms_error_{unit}": rms,
                "correlation": r,
            }
        )
    return rows
