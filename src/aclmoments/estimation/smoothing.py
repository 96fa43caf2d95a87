"""Smoothing and differentiation of sampled kinematic signals.

Signals are arrays of shape ``(N,)`` or ``(N, M)``: time runs along axis 0 and the ``M``
columns are independent signals. Every function returns arrays with the same layout as its
input. Units are SI; the unit of a signal ``x`` is carried through unchanged (a smoothed
position is in the unit of ``x``, its velocity in unit/s and its acceleration in unit/s^2).

Available smoothers

* :func:`weighted_moving_average` -- zero-lag weighted (triangular or uniform) moving average.
* :func:`butterworth_zero_lag` -- low-pass Butterworth filter run forward and backward, with
  the cutoff corrected so that the combined response is -3 dB at the requested frequency.
* :func:`winter_residual_analysis` -- Winter's residual analysis to choose a Butterworth
  cutoff from the data.
* :func:`gcv_smoothing_spline` -- cubic smoothing spline with the smoothing parameter chosen
  by generalised cross-validation.

:func:`smooth_and_differentiate` is the single entry point used by the workflow: it smooths
a uniformly sampled signal and returns position, velocity and acceleration at arbitrary
output times inside the sampled interval.

No argument is ever silently clipped or adjusted: inconsistent arguments raise
:class:`ValueError`.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .butterworth import (  # noqa: F401 (the filter's helpers, importable from here)
    _butterworth_min_samples,
    butterworth_design_cutoff_hz,
    butterworth_sos,
    butterworth_zero_lag,
    sosfiltfilt_odd,
)
from .gcv_spline import GCVSpline, gcv_smoothing_spline
from .residual_analysis import WinterResult, winter_residual_analysis
from .signal_checks import (  # noqa: F401 (the checks, importable from here)
    _as_signal,
    _as_time,
    _check_within,
    _positive_finite,
    _positive_int,
    _uniform_sample_rate_hz,
)

__all__ = [
    "SMOOTHING_METHODS",
    "WMA_WEIGHTS",
    "GCVSpline",
    "SmoothedSignal",
    "WinterResult",
    "butterworth_design_cutoff_hz",
    "butterworth_zero_lag",
    "gcv_smoothing_spline",
    "smooth_and_differentiate",
    "weighted_moving_average",
    "window_samples_from_seconds",
    "winter_residual_analysis",
]

#: Methods accepted by :func:`smooth_and_differentiate`.
SMOOTHING_METHODS: tuple[str, ...] = ("none", "wma", "butterworth", "gcv_spline")

#: Weight shapes accepted by :func:`weighted_moving_average`.
WMA_WEIGHTS: tuple[str, ...] = ("triangular", "uniform")

# Degree of the interpolating spline used to resample and differentiate smoothed samples.
_INTERP_DEGREE = 5


# --------------------------------------------------------------------------------------------
# Weighted moving average
# --------------------------------------------------------------------------------------------


def window_samples_from_seconds(window_s: float, sample_rate_hz: float) -> int:
    """Convert a window duration to an odd number of samples.

    Parameters
    ----------
    window_s : float
        Window duration in s (> 0).
    sample_rate_hz : float
        Sample rate in Hz (> 0).

    Returns
    -------
    int
        The odd integer nearest to ``window_s * sample_rate_hz`` (when the product is exactly
        even, the larger odd neighbour is used).

    Raises
    ------
    ValueError
        If an argument is not positive and finite, or if the nearest odd integer is below 3
        (a window that short cannot be lengthened without changing the requested smoothing).
        Whether the window fits in the signal is checked by :func:`weighted_moving_average`.
    """
    window_s = _positive_finite(window_s, "window_s")
    sample_rate_hz = _positive_finite(sample_rate_hz, "sample_rate_hz")
    n_exact = window_s * sample_rate_hz
    n_odd = 2 * int(math.floor(n_exact / 2.0)) + 1
    if n_odd < 3:
        raise ValueError(
            f"window_s={window_s!r} s at {sample_rate_hz!r} Hz is {n_exact:.3g} samples; the "
            "nearest odd window is below the minimum of 3 samples "
            f"(use window_s >= {2.0 / sample_rate_hz!r} s)"
        )
    return n_odd


def _wma_weights(window_samples: int, weights: str) -> NDArray[np.float64]:
    """Normalised weights w_k, k = -h..h, of the weighted moving average."""
    half = (window_samples - 1) // 2
    k = np.arange(-half, half + 1)
    if weights == "triangular":
        w = (half + 1 - np.abs(k)).astype(float)
    elif weights == "uniform":
        w = np.ones(window_samples)
    else:
        raise ValueError(f"weights must be one of {WMA_WEIGHTS}; got {weights!r}")
    return w / np.sum(w)


def weighted_moving_average(
    x: ArrayLike, window_samples: int, weights: str = "triangular"
) -> NDArray[np.float64]:
    """Zero-lag weighted moving average.

    ``y[n] = sum_{k=-h}^{h} w_k x[n + k]`` with ``h = (window_samples - 1) / 2``. The weights
    are symmetric, so the filter has zero phase; they sum to 1, so constants pass unchanged.

    * ``"triangular"``: ``w_k = (h + 1 - |k|) / (h + 1)**2``, i.e. proportional to
      ``h + 1 - |k|`` and normalised to sum 1.
    * ``"uniform"``: ``w_k = 1 / window_samples``.

    The frequency response is real: ``G(f) = sum_k w_k cos(2 pi f k / fs)``.

    Edges are handled by padding ``h`` samples of odd (point) reflection about each end sample,
    ``2 x[0] - x[h:0:-1]`` before the start and ``2 x[-1] - x[-2:-h-2:-1]`` after the end, so
    that a linear trend passes exactly, including at the edges, and no lag is introduced. The
    reflection keeps the value and slope at an end but mirrors the curvature, so within ``h``
    samples of the ends the curvature of the result is pulled toward zero.

    Parameters
    ----------
    x : array_like, shape (N,) or (N, M)
        Signal(s), time along axis 0, any unit. Must be finite.
    window_samples : int
        Window length in samples; odd and >= 3, and not longer than N.
    weights : {"triangular", "uniform"}, default "triangular"
        Shape of the weights.

    Returns
    -------
    numpy.ndarray, shape (N,) or (N, M)
        Filtered signal, same shape and unit as ``x``.

    Raises
    ------
    ValueError
        If ``x`` contains NaN/inf, if ``window_samples`` is not an odd integer >= 3, if it is
        longer than the signal, or if ``weights`` is unknown.
    """
    arr = _as_signal(x)
    if isinstance(window_samples, bool):
        raise ValueError(f"window_samples must be an odd integer >= 3; got {window_samples!r}")
    try:
        n_win = operator.index(window_samples)
    except TypeError as exc:
        raise ValueError(
            f"window_samples must be an odd integer >= 3; got {window_samples!r}"
        ) from exc
    if n_win < 3 or n_win % 2 == 0:
        raise ValueError(f"window_samples must be an odd integer >= 3; got {n_win}")
    n = arr.shape[0]
    if n_win > n:
        raise ValueError(f"window_samples={n_win} is longer than the signal ({n} samples)")
    w = _wma_weights(n_win, weights)
    half = (n_win - 1) // 2

    head = 2.0 * arr[0] - arr[half:0:-1]
    tail = 2.0 * arr[-1] - arr[-2 : -half - 2 : -1]
    padded = np.concatenate([head, arr, tail], axis=0)
    out = np.zeros_like(arr)
    for j, wj in enumerate(w):
        out += wj * padded[j : j + n]
    return out


# --------------------------------------------------------------------------------------------
# Workflow entry point
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SmoothedSignal:
    """Smoothed signal and its time derivatives at the output times.

    Attributes
    ----------
    position : numpy.ndarray, shape (K,) or (K, M)
        Smoothed signal, unit of ``x``.
    velocity : numpy.ndarray, shape (K,) or (K, M)
        First time derivative, unit of ``x`` per s.
    acceleration : numpy.ndarray, shape (K,) or (K, M)
        Second time derivative, unit of ``x`` per s^2.
    """

    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]


_METHOD_PARAMS: dict[str, dict[str, Any]] = {
    "none": {},
    "wma": {"window_s": None, "weights": "triangular"},
    "butterworth": {"cutoff_hz": None, "order": 2},
    "gcv_spline": {},
}


def _method_params(method: str, params: dict[str, Any]) -> dict[str, Any]:
    """Merge ``params`` with the defaults of ``method``; raise on unknown or missing ones."""
    if method not in SMOOTHING_METHODS:
        raise ValueError(f"method must be one of {SMOOTHING_METHODS}; got {method!r}")
    allowed = _METHOD_PARAMS[method]
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        raise ValueError(
            f"method {method!r} does not accept parameter(s) {unknown}; "
            f"accepted: {sorted(allowed) or 'none'}"
        )
    merged = {**allowed, **params}
    missing = sorted(k for k, v in merged.items() if v is None)
    if missing:
        raise ValueError(f"method {method!r} requires parameter(s) {missing}")
    return merged


def smooth_and_differentiate(
    time_s: ArrayLike,
    x: ArrayLike,
    time_out_s: ArrayLike,
    method: str,
    **params: Any,
) -> SmoothedSignal:
    """Smooth a uniformly sampled signal and evaluate it and its derivatives.

    Steps:

    1. Smooth at the native sample rate with ``method``:

       * ``"none"``: no smoothing.
       * ``"wma"``: :func:`weighted_moving_average`; parameters ``window_s`` (s, required,
         converted with :func:`window_samples_from_seconds`) and ``weights`` (default
         ``"triangular"``).
       * ``"butterworth"``: :func:`butterworth_zero_lag`; parameters ``cutoff_hz`` (Hz,
         required) and ``order`` (single-pass order, default 2).
       * ``"gcv_spline"``: :func:`gcv_smoothing_spline`, no parameters. The smoothing spline
         is evaluated directly (with its derivatives) and step 2 is skipped.

    2. Fit an interpolating quintic spline (:func:`scipy.interpolate.make_interp_spline`,
       ``k=5``, not-a-knot end conditions) through the smoothed samples and evaluate its value,
       first and second derivative at ``time_out_s``.

    Near the ends of the record the smoothers are biased in the second derivative: the odd
    reflection used by ``"wma"`` and ``"butterworth"`` mirrors the curvature at each end, and
    the natural cubic smoothing spline of ``"gcv_spline"`` has zero second derivative at the
    first and last sample. Accelerations within a smoothing time scale of the ends (half a
    window; a few periods of the cutoff) should not be relied on.

    Parameters
    ----------
    time_s : array_like, shape (N,)
        Sample times in s; uniformly spaced (relative tolerance 1e-6 on the step).
        ``N >= 6``.
    x : array_like, shape (N,) or (N, M)
        Signal(s), time along axis 0, any unit. Must be finite.
    time_out_s : array_like, shape (K,)
        Output times in s, within ``[time_s[0], time_s[-1]]``.
    method : {"none", "wma", "butterworth", "gcv_spline"}
        Smoothing method (see :data:`SMOOTHING_METHODS`).
    **params
        Method parameters as listed above; unknown parameters raise.

    Returns
    -------
    SmoothedSignal
        ``position`` (unit of ``x``), ``velocity`` (unit/s) and ``acceleration`` (unit/s^2),
        each of shape (K,) or (K, M).

    Raises
    ------
    ValueError
        On NaN/inf in the inputs, non-uniform or non-increasing ``time_s``, ``time_out_s``
        outside the sampled interval, an unknown method or parameter, a missing parameter,
        or invalid smoothing parameters (e.g. cutoff at or above Nyquist, window too short or
        longer than the signal).
    """
    arr = _as_signal(x)
    t = _as_time(time_s, arr.shape[0])
    sample_rate_hz = _uniform_sample_rate_hz(t)
    t_out = np.asarray(time_out_s, dtype=float)
    if t_out.ndim != 1:
        raise ValueError(f"time_out_s must have shape (K,); got shape {t_out.shape}")
    _check_within(t_out, float(t[0]), float(t[-1]), "time_out_s")
    opts = _method_params(method, params)

    if method == "gcv_spline":
        spline = gcv_smoothing_spline(t, arr)
        return SmoothedSignal(
            position=spline(t_out, nu=0),
            velocity=spline(t_out, nu=1),
            acceleration=spline(t_out, nu=2),
        )

    if method == "none":
        smoothed = arr
    elif method == "wma":
        n_win = window_samples_from_seconds(opts["window_s"], sample_rate_hz)
        smoothed = weighted_moving_average(arr, n_win, weights=opts["weights"])
    else:  # "butterworth"
        smoothed = butterworth_zero_lag(arr, sample_rate_hz, opts["cutoff_hz"], order=opts["order"])

    if t.shape[0] < _INTERP_DEGREE + 1:
        raise ValueError(
            f"a quintic interpolating spline needs at least {_INTERP_DEGREE + 1} samples; "
            f"got {t.shape[0]}"
        )
    from scipy.interpolate import make_interp_spline

    interp = make_interp_spline(t, smoothed, k=_INTERP_DEGREE, axis=0)
    return SmoothedSignal(
        position=interp(t_out, nu=0),
        velocity=interp(t_out, nu=1),
        acceleration=interp(t_out, nu=2),
    )
