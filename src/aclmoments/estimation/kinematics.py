"""Smoothed kinematics: coordinates, their velocities and accelerations on the analysis grid.

One filter serves every signal of a case. Signals are smoothed at the pose file's own rate;
an interpolating quintic spline through the smoothed samples (or the smoothing spline itself,
for ``gcv_spline``) then gives values, first and second derivatives on a uniform grid at the
analysis rate, aligned to multiples of the analysis step so that cases share time stamps.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from ..formats.pose import coordinate_columns
from .smoothing import smooth_and_differentiate, winter_residual_analysis

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SmoothingSettings:
    """How a case's signals are smoothed (see config/README.md for every field): from the
    used part of ``kinematics.smoothing`` (:func:`used_smoothing_config`); the settings of
    a method the case does not use are None."""

    method: str
    butterworth_order: int | None
    butterworth_cutoff_hz: float | None
    cutoff_selection: str | None  # "fixed" or "winter"
    winter_min_cutoff_hz: float | None
    winter_max_cutoff_hz: float | None
    winter_step_hz: float | None
    wma_window_s: float | None
    wma_weights: str | None

    @classmethod
    def from_config(cls, smoothing: dict) -> SmoothingSettings:
        """Build from the ``kinematics.smoothing`` section (or its used part)."""
        bw = smoothing.get("butterworth", {})
        wi = smoothing.get("winter", {})
        wm = smoothing.get("wma", {})

        def number(section, key, kind=float):
            value = section.get(key)
            return None if value is None else kind(value)

        return cls(
            method=smoothing["method"],
            butterworth_order=number(bw, "order", int),
            butterworth_cutoff_hz=number(bw, "cutoff_hz"),
            cutoff_selection=bw.get("cutoff_selection"),
            winter_min_cutoff_hz=number(wi, "min_cutoff_hz"),
            winter_max_cutoff_hz=number(wi, "max_cutoff_hz"),
            winter_step_hz=number(wi, "step_hz"),
            wma_window_s=number(wm, "window_s"),
            wma_weights=wm.get("weights"),
        )


def analysis_grid(t_start_s: float, t_end_s: float, rate_hz: float) -> np.ndarray:
    """Uniform times k / rate_hz (integer k) covering [t_start_s, t_end_s]."""
    k0 = int(np.ceil(t_start_s * rate_hz - 1e-6))
    k1 = int(np.floor(t_end_s * rate_hz + 1e-6))
    if k1 - k0 < 3:
        raise ValueError(
            f"the interval {t_start_s:.4f}-{t_end_s:.4f} s holds fewer than 4 samples at "
            f"{rate_hz} Hz"
        )
    return np.arange(k0, k1 + 1) / rate_hz


def choose_cutoff_winter(
    time_s: np.ndarray, signals: np.ndarray, settings: SmoothingSettings
) -> tuple[float, dict]:
    """One Butterworth cutoff for the case: the median of the per-signal Winter optima.

    Signals that barely move (peak-to-peak below 1e-3 rad or m) are left out.
    """
    rate = 1.0 / float(np.median(np.diff(time_s)))
    top = min(settings.winter_max_cutoff_hz, 0.45 * rate)
    grid = np.arange(settings.winter_min_cutoff_hz, top + 1e-9, settings.winter_step_hz)
    moving = np.ptp(signals, axis=0) > 1e-3
    if not moving.any():
        raise ValueError("no signal moves: Winter residual analysis has nothing to analyse")
    result = winter_residual_analysis(
        signals[:, moving], rate, order=settings.butterworth_order, cutoffs_hz=grid
    )
    cutoffs = np.atleast_1d(result.cutoff_hz)
    cutoff = float(np.median(cutoffs))
    info = {
        "winter_cutoffs_hz_min": float(cutoffs.min()),
        "winter_cutoffs_hz_max": float(cutoffs.max()),
        "winter_signals": int(moving.sum()),
    }
    return cutoff, info


def compute_kinematics(
    pose: pd.DataFrame,
    *,
    analysis_rate_hz: float,
    settings: SmoothingSettings,
    window_s: tuple[float, float] | None = None,
) -> tuple[pd.DataFrame, dict]:
    """Smooth every coordinate of ``pose`` and differentiate it on the analysis grid.

    Parameters
    ----------
    pose
        The import table: ``time_s`` (uniform) and the coordinate columns of pose.parquet.
    analysis_rate_hz
        Rate of the output grid.
    settings
        The case's filter.
    window_s
        Optional (start, end) in the pose file's time; the output is cropped to it after
        smoothing the whole track (so the window's edges carry no filter transient).

    Returns
    -------
    kinematics, info
        ``time_s`` then ``{coord}_{u}``, ``{coord}_{u}_s``, ``{coord}_{u}_s2`` for every model
        coordinate (u = m or rad); and a dict of what was done (cutoff used, grid).
    """
    columns = coordinate_columns()
    missing = [c for c in ["time_s", *columns] if c not in pose]
    if missing:
        raise ValueError(f"pose table lacks columns {missing}")
    t = pose["time_s"].to_numpy(float)
    x = pose[columns].to_numpy(float)
    t_start, t_end = t[0], t[-1]
    if window_s is not None:
        start, end = window_s
        if not (t[0] - 1e-9 <= start < end <= t[-1] + 1e-9):
            raise ValueError(
                f"analysis window {start}-{end} s lies outside the pose track "
                f"({t[0]:.4f}-{t[-1]:.4f} s)"
            )
        t_start, t_end = start, end
    t_out = analysis_grid(t_start, t_end, analysis_rate_hz)

    info: dict = {
        "method": settings.method,
        "analysis_rate_hz": analysis_rate_hz,
        "input_rate_hz": float(1.0 / np.median(np.diff(t))),
    }
    params: dict = {}
    if settings.method == "butterworth":
        cutoff = settings.butterworth_cutoff_hz
        if settings.cutoff_selection == "winter":
            cutoff, winter = choose_cutoff_winter(t, x, settings)
            info.update(winter)
        params = {"cutoff_hz": cutoff, "order": settings.butterworth_order}
        info.update(
            butterworth_cutoff_hz=cutoff,
            butterworth_order=settings.butterworth_order,
            cutoff_selection=settings.cutoff_selection,
        )
    elif settings.method == "wma":
        params = {"window_s": settings.wma_window_s, "weights": settings.wma_weights}
        info.update(wma_window_s=settings.wma_window_s, wma_weights=settings.wma_weights)
    smoothed = smooth_and_differentiate(t, x, t_out, settings.method, **params)

    out = {"time_s": t_out}
    for k, col in enumerate(columns):
        out[col] = smoothed.position[:, k]
        out[f"{col}_s"] = smoothed.velocity[:, k]
        out[f"{col}_s2"] = smoothed.acceleration[:, k]
    info["n_samples"] = len(t_out)
    return pd.DataFrame(out), info


def batch_kinematics(
    pose: pd.DataFrame,
    tracks: list[np.ndarray],
    cutoff_factors: list[float],
    *,
    analysis_rate_hz: float,
    settings: SmoothingSettings,
    window_s: tuple[float, float] | None = None,
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]]:
    """:func:`compute_kinematics` of several tracks of one pose file at once (the draws of
    the uncertainty bands): ``tracks`` (frames, coordinates) each, in
    :func:`coordinate_columns` order, on ``pose``'s frame times; ``cutoff_factors`` scale
    the Butterworth cutoff of each. Returns (time, q, qdot, qddot, info) per track on the
    analysis grid.

    With the Butterworth filter at a fixed cutoff the tracks are filtered one by one
    (:func:`aclmoments.estimation.smoothing.butterworth_zero_lag`) and then pass through
    one quintic interpolating spline together (the two steps of
    :func:`aclmoments.estimation.smoothing.smooth_and_differentiate`, whose solve is column
    by column); other filters run :func:`compute_kinematics` per track (the cutoff factors
    then do not apply).
    """
    from ..columns import column_stack
    from .smoothing import butterworth_zero_lag

    if not tracks:
        return []
    columns = coordinate_columns()
    t = pose["time_s"].to_numpy(float)
    if settings.method != "butterworth" or settings.cutoff_selection != "fixed":
        out = []
        for x in tracks:
            track = pose.copy()
            track[columns] = x
            kin, info = compute_kinematics(
                track, analysis_rate_hz=analysis_rate_hz, settings=settings, window_s=window_s
            )
            q, v, a = (column_stack(kin, [f"{c}{s}" for c in columns]) for s in ("", "_s", "_s2"))
            out.append((kin["time_s"].to_numpy(float), q, v, a, info))
        return out
    start, end = window_s if window_s else (t[0], t[-1])
    t_out = analysis_grid(start, end, analysis_rate_hz)
    rate = float(1.0 / np.median(np.diff(t)))
    smoothed, infos = [], []
    for x, factor in zip(tracks, cutoff_factors, strict=True):
        cutoff = settings.butterworth_cutoff_hz * factor
        smoothed.append(butterworth_zero_lag(x, rate, cutoff, order=settings.butterworth_order))
        infos.append(
            {
                "method": "butterworth",
                "butterworth_cutoff_hz": cutoff,
                "butterworth_order": settings.butterworth_order,
                "cutoff_selection": "fixed",
            }
        )
    sig = smooth_and_differentiate(t, np.concatenate(smoothed, axis=1), t_out, "none")
    n = len(columns)
    return [
        (
            t_out,
            sig.position[:, k * n : (k + 1) * n],
            sig.velocity[:, k * n : (k + 1) * n],
            sig.acceleration[:, k * n : (k + 1) * n],
            infos[k],
        )
        for k in range(len(tracks))
    ]


def used_smoothing_config(smoothing: dict, case_cutoff_hz: float | None = None) -> dict:
    """The part of the ``kinematics.smoothing`` section that a case's filter reads.

    Only the selected method's keys (and Winter's grid when it picks the cutoff) change the
    result; a case's own Butterworth cutoff replaces the cutoff and its selection.
    """
    method = smoothing["method"]
    used: dict = {"method": method}
    if method == "butterworth":
        bw = dict(smoothing.get("butterworth", {}))
        if case_cutoff_hz is not None:
            bw = {k: v for k, v in bw.items() if k == "order"}
        used["butterworth"] = bw
        if bw.get("cutoff_selection") == "winter":
            used["winter"] = dict(smoothing.get("winter", {}))
    elif method == "wma":
        used["wma"] = dict(smoothing.get("wma", {}))
    return used


def case_kinematics(
    pose: pd.DataFrame,
    *,
    analysis_rate_hz: float,
    smoothing: dict,
    cutoff_hz: float | None = None,
    window_start_s: float | None = None,
    window_end_s: float | None = None,
) -> tuple[pd.DataFrame, dict, tuple[float, float] | None]:
    """:func:`compute_kinematics` of one case from the config's ``kinematics.smoothing``
    section and the case's own columns: a Butterworth ``cutoff_hz`` (fixed) replacing the
    configured one, and an analysis window whose missing end is the track's.

    Returns the kinematics, the info dict and the window used (None: the whole track).
    """
    settings = SmoothingSettings.from_config(smoothing)
    if cutoff_hz is not None:
        settings = replace(settings, butterworth_cutoff_hz=cutoff_hz, cutoff_selection="fixed")
        log.info("Butterworth cutoff %.3g Hz from the cases sheet", cutoff_hz)
    window = None
    if window_start_s is not None or window_end_s is not None:
        t = pose["time_s"]
        window = (
            window_start_s if window_start_s is not None else float(t.iloc[0]),
            window_end_s if window_end_s is not None else float(t.iloc[-1]),
        )
    kin, info = compute_kinematics(
        pose, analysis_rate_hz=analysis_rate_hz, settings=settings, window_s=window
    )
    return kin, info, window


def kinematics_columns() -> list[str]:
    """Every column of kinematics.parquet, in order."""
    cols = ["time_s"]
    for col in coordinate_columns():
        cols += [col, f"{col}_s", f"{col}_s2"]
    return cols
