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
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:  # SciPy is imported where it is used: the moving average needs none of it
    from scipy.interpolate import BSpline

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

# Relative tolerance on the sampling step for a time vector to count as uniform.
_UNIFORM_STEP_RTOL = 1e-6

# Residuals at or below this fraction of the signal magnitude are treated as exactly zero
# (rounding level) by the residual analysis.
_ZERO_RESIDUAL_RTOL = 1e-12

# GCV search: accept a smoothing parameter (in rescaled time units) within
# [_GCV_LAM_RANGE[0], _GCV_LAM_RANGE[1] * N], and rescale time at most _GCV_MAX_RESCALES times.
_GCV_LAM_RANGE = (1e-2, 0.1)
_GCV_MAX_RESCALES = 8

# Degree of the interpolating spline used to resample and differentiate smoothed samples.
_INTERP_DEGREE = 5


# --------------------------------------------------------------------------------------------
# Input validation helpers
# --------------------------------------------------------------------------------------------


def _as_signal(x: ArrayLike, name: str = "x") -> NDArray[np.float64]:
    """Return ``x`` as a finite float array of shape (N,) or (N, M)."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim not in (1, 2):
        raise ValueError(f"{name} must have shape (N,) or (N, M); got shape {arr.shape}")
    if arr.shape[0] == 0 or arr.size == 0:
        raise ValueError(f"{name} must not be empty; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        n_bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise ValueError(f"{name} contains {n_bad} NaN or infinite value(s)")
    return arr


def _positive_finite(value: float, name: str) -> float:
    """Return ``value`` as a float after checking that it is finite and > 0."""
    try:
        out = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a positive number; got {value!r}") from exc
    if not math.isfinite(out) or out <= 0.0:
        raise ValueError(f"{name} must be a positive finite number; got {value!r}")
    return out


def _positive_int(value: Any, name: str) -> int:
    """Return ``value`` as an int after checking that it is an integer >= 1."""
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a positive integer; got {value!r}")
    try:
        out = operator.index(value)
    except TypeError as exc:
        raise ValueError(f"{name} must be a positive integer; got {value!r}") from exc
    if out < 1:
        raise ValueError(f"{name} must be a positive integer; got {value!r}")
    return out


def _as_time(time_s: ArrayLike, n_samples: int, name: str = "time_s") -> NDArray[np.float64]:
    """Return ``time_s`` as a finite, strictly increasing (N,) float array."""
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"{name} must have shape (N,); got shape {t.shape}")
    if t.shape[0] != n_samples:
        raise ValueError(
            f"{name} has {t.shape[0]} samples but the signal has {n_samples} along axis 0"
        )
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{name} contains NaN or infinite values")
    if t.shape[0] >= 2 and not np.all(np.diff(t) > 0.0):
        raise ValueError(f"{name} must be strictly increasing")
    return t


def _uniform_sample_rate_hz(time_s: NDArray[np.float64]) -> float:
    """Sample rate of a uniformly spaced time vector; raise if it is not uniform."""
    if time_s.shape[0] < 2:
        raise ValueError("time_s must contain at least 2 samples")
    steps = np.diff(time_s)
    mean_step = (time_s[-1] - time_s[0]) / (time_s.shape[0] - 1)
    deviation = np.max(np.abs(steps - mean_step)) / mean_step
    if deviation > _UNIFORM_STEP_RTOL:
        worst = int(np.argmax(np.abs(steps - mean_step)))
        raise ValueError(
            "time_s must be uniformly spaced (relative step tolerance "
            f"{_UNIFORM_STEP_RTOL:g}); step {worst} is {steps[worst]!r} s against a mean "
            f"step of {mean_step!r} s (relative deviation {deviation:.3g})"
        )
    return 1.0 / mean_step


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
# Zero-lag Butterworth
# --------------------------------------------------------------------------------------------


def butterworth_design_cutoff_hz(
    cutoff_hz: float, sample_rate_hz: float, order: int, passes: int = 2
) -> float:
    """Cutoff to design a Butterworth filter with so that several passes are -3 dB at fc.

    Passing a signal ``passes`` times through a low-pass Butterworth filter of order ``n``
    multiplies the magnitude responses, so the -3 dB point of the combined response falls
    below the design cutoff. Following Winter (2009, sec. 3.4) the single-pass filter is
    designed at a higher cutoff. With the correction factor

    ``C = (2**(1/passes) - 1)**(1/(2 n))``

    and the digital pre-warping of Robertson & Dowling (2003), which makes the correction exact
    for a filter designed by the bilinear transform (as :func:`scipy.signal.butter` does):

    ``f_design = (fs / pi) * arctan(tan(pi fc / fs) / C)``.

    For ``fc << fs`` this tends to ``fc / C``; for the usual forward-backward (``passes=2``)
    second-order filter ``C = (sqrt(2) - 1)**(1/4) = 0.802``.

    Parameters
    ----------
    cutoff_hz : float
        Desired -3 dB cutoff of the combined response, in Hz; ``0 < fc < fs / 2``.
    sample_rate_hz : float
        Sample rate ``fs`` in Hz.
    order : int
        Order ``n`` of the single-pass Butterworth filter (>= 1).
    passes : int, default 2
        Number of passes through the filter (2 for forward + backward).

    Returns
    -------
    float
        Design cutoff in Hz, to be given to :func:`butterworth_sos` (or
        :func:`scipy.signal.butter` with ``fs=fs``).

    Raises
    ------
    ValueError
        If ``fc <= 0``, ``fc >= fs / 2``, ``order`` or ``passes`` is not a positive integer,
        or if the design cutoff reaches the Nyquist frequency.

    References
    ----------
    D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed., Wiley, 2009,
    sec. 3.4.

    D. G. E. Robertson and J. J. Dowling, "Design and responses of Butterworth and critically
    damped digital filters", *J. Electromyogr. Kinesiol.* 13 (2003) 569-573.
    """
    cutoff_hz = _positive_finite(cutoff_hz, "cutoff_hz")
    sample_rate_hz = _positive_finite(sample_rate_hz, "sample_rate_hz")
    order = _positive_int(order, "order")
    passes = _positive_int(passes, "passes")
    nyquist_hz = 0.5 * sample_rate_hz
    if cutoff_hz >= nyquist_hz:
        raise ValueError(
            f"cutoff_hz={cutoff_hz!r} Hz must be below the Nyquist frequency {nyquist_hz!r} Hz "
            f"(sample_rate_hz={sample_rate_hz!r})"
        )
    correction = (2.0 ** (1.0 / passes) - 1.0) ** (1.0 / (2.0 * order))
    design_hz = (sample_rate_hz / math.pi) * math.atan(
        math.tan(math.pi * cutoff_hz / sample_rate_hz) / correction
    )
    if not design_hz < nyquist_hz:
        raise ValueError(
            f"the corrected design cutoff for cutoff_hz={cutoff_hz!r} Hz reaches the Nyquist "
            f"frequency {nyquist_hz!r} Hz; lower cutoff_hz or raise the sample rate"
        )
    return design_hz


def _butterworth_min_samples(order: int) -> int:
    """Minimum signal length accepted by :func:`butterworth_zero_lag`."""
    return 3 * (2 * order + 1) + 1


def butterworth_zero_lag(
    x: ArrayLike, sample_rate_hz: float, cutoff_hz: float, order: int = 2
) -> NDArray[np.float64]:
    """Zero-lag (forward-backward) low-pass Butterworth filter.

    A Butterworth filter of order ``order`` is designed at the corrected cutoff of
    :func:`butterworth_design_cutoff_hz` (``passes=2``) and applied forward and backward with
    :func:`sosfiltfilt_odd` (NumPy; the same as ``scipy.signal.sosfiltfilt`` with odd padding,
    which would cost every job the import of SciPy's signal package, about a second), so
    that the combined response has zero phase and is exactly -3 dB (amplitude ``1/sqrt(2)``)
    at ``cutoff_hz``.

    ``order`` is the order of the single-pass filter; the zero-lag result has twice that order
    (its magnitude response is the square of the single-pass one).

    The signal is extended at both ends by odd reflection over ``padlen`` samples, with
    ``padlen = min(N - 1, max(3 * (2 * order + 1), ceil(fs / cutoff_hz)))``: at least the
    minimum ``3 * (2 * order + 1)`` samples and, where the signal allows, one period of the
    cutoff frequency, so that start-up transients decay before the data begin. The odd
    reflection keeps the value and slope at an end but mirrors the curvature, so near the ends
    (within a few periods of the cutoff frequency) the curvature of the result is pulled toward
    zero; accelerations there are biased.

    Parameters
    ----------
    x : array_like, shape (N,) or (N, M)
        Uniformly sampled signal(s), time along axis 0, any unit. Must be finite and have
        ``N >= 3 * (2 * order + 1) + 1`` samples.
    sample_rate_hz : float
        Sample rate in Hz.
    cutoff_hz : float
        -3 dB cutoff of the combined (zero-lag) response, in Hz; below the Nyquist frequency.
    order : int, default 2
        Order of the single-pass Butterworth filter.

    Returns
    -------
    numpy.ndarray, shape (N,) or (N, M)
        Filtered signal, same shape and unit as ``x``.

    Raises
    ------
    ValueError
        If ``x`` contains NaN/inf, the signal is too short for the padding, or the cutoff is
        invalid (see :func:`butterworth_design_cutoff_hz`).
    """
    arr = _as_signal(x)
    order = _positive_int(order, "order")
    design_hz = butterworth_design_cutoff_hz(cutoff_hz, sample_rate_hz, order, passes=2)
    n = arr.shape[0]
    min_pad = 3 * (2 * order + 1)
    if n - 1 < min_pad:
        raise ValueError(
            f"signal has {n} samples; a zero-lag Butterworth filter of order {order} needs at "
            f"least {_butterworth_min_samples(order)} samples"
        )
    padlen = min(n - 1, max(min_pad, math.ceil(float(sample_rate_hz) / float(cutoff_hz))))
    sos = butterworth_sos(order, design_hz, float(sample_rate_hz))
    return sosfiltfilt_odd(sos, arr, padlen)


def butterworth_sos(order: int, cutoff_hz: float, sample_rate_hz: float) -> NDArray[np.float64]:
    """Second-order sections (S, 6) of the digital low-pass Butterworth filter of ``order``
    with its -3 dB point at ``cutoff_hz``: the analog prototype's poles at the pre-warped
    cutoff, mapped by the bilinear transform, every zero at z = -1, the gain (unit at 0 Hz)
    in the first section; ``[b0, b1, b2, 1, a1, a2]`` per section, as
    ``scipy.signal.butter(order, cutoff_hz, output="sos", fs=sample_rate_hz)`` designs it (the
    same filter; tests/test_smoothing.py)."""
    fs2 = 2.0 * sample_rate_hz
    warped = fs2 * math.tan(math.pi * cutoff_hz / sample_rate_hz)
    k = np.arange(order)
    analog = warped * np.exp(1j * np.pi * (2 * k + order + 1) / (2 * order))
    poles = (fs2 + analog) / (fs2 - analog)
    gain = float(np.real(warped**order / np.prod(fs2 - analog)))
    sections = []
    for p in poles[np.imag(poles) > 1e-12 * np.abs(poles)]:  # one of each conjugate pair
        sections.append([1.0, 2.0, 1.0, 1.0, -2.0 * p.real, abs(p) ** 2])
    for p in poles[np.abs(np.imag(poles)) <= 1e-12 * np.abs(poles)]:  # the real pole
        sections.append([1.0, 1.0, 0.0, 1.0, -p.real, 0.0])
    sos = np.array(sections, float)
    sos[0, :3] *= gain
    return sos


@lru_cache(maxsize=256)
def _section_responses(section: tuple, n: int) -> tuple[NDArray[np.complex128], NDArray, NDArray]:
    """Of one second-order section over ``n`` samples: the spectrum of its impulse response
    (zero-padded to the FFT length of :func:`_sosfilt`) and its two zero-input responses
    (unit initial state of each delay). Cached: a job filters many signals of one length."""
    b0, b1, b2, _, a1, a2 = section
    out = np.empty((3, n))
    for row, (x0, z1, z2) in enumerate(((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))):
        x = x0
        values = out[row]
        for i in range(n):  # direct form II transposed
            y = b0 * x + z1
            z1, z2 = b1 * x - a1 * y + z2, b2 * x - a2 * y
            values[i] = y
            x = 0.0
    return np.fft.rfft(out[0], _fft_size(n)), out[1], out[2]


def _fft_size(n: int) -> int:
    """FFT length of a linear convolution of two length-``n`` signals."""
    return 1 << (2 * n - 1).bit_length()


def _sosfilt(sos: NDArray[np.float64], x: NDArray[np.float64]) -> NDArray[np.float64]:
    """The cascade of ``sos`` run along axis 0 of ``x`` (N, M), each section started in its
    steady state for a constant input equal to ``x[0]`` (``scipy.signal.sosfilt_zi``): the
    impulse response convolved with the input (FFT) plus the response to the initial state."""
    n = x.shape[0]
    size = _fft_size(n)
    for section in sos:
        b0, b1, b2, _, a1, a2 = section
        dc = (b0 + b1 + b2) / (1.0 + a1 + a2)
        z2 = (b2 - a2 * dc) * x[0]  # steady state of the delays for the input x[0]
        z1 = (b1 - a1 * dc) * x[0] + z2
        h_spectrum, g1, g2 = _section_responses(tuple(float(v) for v in section), n)
        spectrum = np.fft.rfft(x, size, axis=0) * h_spectrum[:, None]
        x = np.fft.irfft(spectrum, size, axis=0)[:n] + g1[:, None] * z1 + g2[:, None] * z2
    return x


def sosfiltfilt_odd(sos: NDArray[np.float64], x: NDArray[np.float64], padlen: int):
    """Zero-phase filtering of ``x`` (N,) or (N, M) along axis 0 with the sections ``sos``:
    odd extension by ``padlen`` samples at both ends, forward and backward passes each
    started in steady state (``scipy.signal.sosfiltfilt(..., padtype="odd")``)."""
    arr = np.asarray(x, float)
    flat = arr.ndim == 1
    cols = arr[:, None] if flat else arr
    if padlen:
        start = 2.0 * cols[0] - cols[padlen:0:-1]
        end = 2.0 * cols[-1] - cols[-2 : -padlen - 2 : -1]
        cols = np.concatenate([start, cols, end])
    y = _sosfilt(sos, cols)
    y = _sosfilt(sos, y[::-1])[::-1]
    if padlen:
        y = y[padlen:-padlen]
    return y[:, 0] if flat else np.ascontiguousarray(y)


# --------------------------------------------------------------------------------------------
# Winter's residual analysis
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class WinterResult:
    """Result of :func:`winter_residual_analysis`.

    Attributes
    ----------
    cutoff_hz : float or numpy.ndarray, shape (M,)
        Chosen cutoff in Hz (one per column for (N, M) input).
    cutoffs_hz : numpy.ndarray, shape (K,)
        Grid of cutoffs analysed, in Hz, ascending.
    residuals : numpy.ndarray, shape (K,) or (K, M)
        RMS residual ``R(fc)`` between the raw and filtered signal, in the unit of ``x``.
    intercept : float or numpy.ndarray, shape (M,)
        Intercept at 0 Hz of the straight line fitted to the high-frequency tail of the
        residuals: the estimate of the noise RMS, in the unit of ``x``.
    """

    cutoff_hz: float | NDArray[np.float64]
    cutoffs_hz: NDArray[np.float64]
    residuals: NDArray[np.float64]
    intercept: float | NDArray[np.float64]


def _default_residual_grid_hz(sample_rate_hz: float, order: int) -> NDArray[np.float64]:
    """0.5 Hz steps from 0.5 Hz to 0.4 fs, minus cutoffs whose design reaches Nyquist."""
    step_hz = 0.5
    n_steps = int(math.floor(0.4 * sample_rate_hz / step_hz + 1e-9))
    grid = step_hz * np.arange(1, n_steps + 1, dtype=float)
    keep = []
    for fc in grid:
        try:
            butterworth_design_cutoff_hz(fc, sample_rate_hz, order, passes=2)
        except ValueError:
            keep.append(False)
        else:
            keep.append(True)
    return grid[np.asarray(keep, dtype=bool)] if grid.size else grid


def winter_residual_analysis(
    x: ArrayLike,
    sample_rate_hz: float,
    order: int = 2,
    cutoffs_hz: ArrayLike | None = None,
    fit_fraction: float = 0.5,
) -> WinterResult:
    """Choose a Butterworth cutoff by Winter's residual analysis.

    For every cutoff ``fc`` of a grid the residual
    ``R(fc) = sqrt(mean((x - butterworth_zero_lag(x, fs, fc, order))**2))`` is computed. At
    high cutoffs the residual is dominated by (approximately white) noise and falls on a
    straight line ``R = a + b fc``; this line is fitted by least squares to the highest
    ``fit_fraction`` of the grid, and its intercept ``a`` estimates the noise RMS. The chosen
    cutoff is the lowest frequency at which ``R(fc) <= a``, interpolated linearly between the
    two grid points that bracket the crossing (the first grid cutoff if ``R`` is already below
    ``a`` there). See Winter (2009), *Biomechanics and Motor Control of Human Movement*, 4th
    ed., sec. 3.4.

    A column whose residuals are all zero to rounding (a constant signal, relative tolerance
    1e-12 of its largest magnitude) carries no information on the cutoff; the highest grid
    cutoff is returned for it, with the fitted intercept.

    Parameters
    ----------
    x : array_like, shape (N,) or (N, M)
        Uniformly sampled signal(s), time along axis 0, any unit; columns are analysed
        independently.
    sample_rate_hz : float
        Sample rate in Hz.
    order : int, default 2
        Order of the single-pass Butterworth filter (see :func:`butterworth_zero_lag`).
    cutoffs_hz : array_like, shape (K,), optional
        Strictly increasing grid of cutoffs in Hz, each below the Nyquist frequency. Default:
        0.5 Hz steps from 0.5 Hz up to 0.4 fs, leaving out any value whose corrected design
        cutoff would reach the Nyquist frequency.
    fit_fraction : float, default 0.5
        Fraction ``(0, 1]`` of the grid (its highest cutoffs) used for the straight-line fit;
        ``ceil(fit_fraction * K)`` points, which must be at least 2.

    Returns
    -------
    WinterResult
        ``cutoff_hz`` and ``intercept`` are floats for (N,) input and (M,) arrays for (N, M)
        input; ``residuals`` is (K,) or (K, M).

    Raises
    ------
    ValueError
        If ``x`` contains NaN/inf or is too short, the grid is invalid or has fewer than 3
        points, the fit would use fewer than 2 points, or a column's residual never falls to
        the fitted intercept (the tail is not noise-dominated; extend the grid).
    """
    arr = _as_signal(x)
    sample_rate_hz = _positive_finite(sample_rate_hz, "sample_rate_hz")
    order = _positive_int(order, "order")
    if cutoffs_hz is None:
        grid = _default_residual_grid_hz(sample_rate_hz, order)
    else:
        grid = np.asarray(cutoffs_hz, dtype=float)
        if grid.ndim != 1:
            raise ValueError(f"cutoffs_hz must have shape (K,); got shape {grid.shape}")
        if not np.all(np.isfinite(grid)) or np.any(grid <= 0.0):
            raise ValueError("cutoffs_hz must be positive and finite")
        if grid.size >= 2 and not np.all(np.diff(grid) > 0.0):
            raise ValueError("cutoffs_hz must be strictly increasing")
    if grid.size < 3:
        raise ValueError(
            f"the cutoff grid has {grid.size} point(s); at least 3 are needed "
            f"(sample_rate_hz={sample_rate_hz!r})"
        )
    try:
        fit_fraction = float(fit_fraction)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"fit_fraction must be a number in (0, 1]; got {fit_fraction!r}") from exc
    if not 0.0 < fit_fraction <= 1.0:
        raise ValueError(f"fit_fraction must be in (0, 1]; got {fit_fraction!r}")
    n_fit = math.ceil(fit_fraction * grid.size - 1e-9)
    if n_fit < 2:
        raise ValueError(
            f"fit_fraction={fit_fraction!r} of {grid.size} grid points leaves {n_fit} point(s) "
            "for the straight-line fit; at least 2 are needed"
        )

    cols = arr.reshape(arr.shape[0], -1)
    # The filter has unit gain at 0 Hz, so removing each column's mean leaves the residuals
    # unchanged mathematically and keeps rounding errors relative to the signal variation.
    centred = cols - np.mean(cols, axis=0)
    residuals = np.empty((grid.size, cols.shape[1]))
    for i, fc in enumerate(grid):
        filtered = butterworth_zero_lag(centred, sample_rate_hz, float(fc), order)
        residuals[i] = np.sqrt(np.mean((centred - filtered) ** 2, axis=0))

    tail_f = grid[-n_fit:]
    chosen = np.empty(cols.shape[1])
    intercepts = np.empty(cols.shape[1])
    for j in range(cols.shape[1]):
        res = residuals[:, j]
        _slope, intercept = np.polyfit(tail_f, res[-n_fit:], 1)
        intercepts[j] = intercept
        scale = float(np.max(np.abs(cols[:, j])))
        if np.all(res <= _ZERO_RESIDUAL_RTOL * scale):
            chosen[j] = grid[-1]
            continue
        below = np.flatnonzero(res <= intercept)
        if below.size == 0:
            raise ValueError(
                f"column {j}: the residual never falls to the fitted noise level "
                f"{intercept:.6g}; the tail of the grid (from {tail_f[0]:g} Hz) is not "
                "noise-dominated; extend cutoffs_hz or change fit_fraction"
            )
        i = int(below[0])
        if i == 0:
            chosen[j] = grid[0]
        else:
            r0, r1 = res[i - 1], res[i]
            frac = (r0 - intercept) / (r0 - r1)
            chosen[j] = grid[i - 1] + frac * (grid[i] - grid[i - 1])

    if arr.ndim == 1:
        return WinterResult(
            cutoff_hz=float(chosen[0]),
            cutoffs_hz=grid,
            residuals=residuals[:, 0],
            intercept=float(intercepts[0]),
        )
    return WinterResult(
        cutoff_hz=chosen, cutoffs_hz=grid, residuals=residuals, intercept=intercepts
    )


# --------------------------------------------------------------------------------------------
# GCV smoothing spline
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GCVSpline:
    """Cubic smoothing splines, one per signal column, from :func:`gcv_smoothing_spline`.

    Attributes
    ----------
    splines : tuple of scipy.interpolate.BSpline, length M (1 for (N,) input)
        The fitted splines, one per column.
    lam : float or numpy.ndarray, shape (M,)
        Smoothing parameter of each spline, in the convention of
        :func:`scipy.interpolate.make_smoothing_spline`, in s^3.
        ``inf`` when the data lie exactly on a straight line (every value gives the same fit).
    t_min_s, t_max_s : float
        Interval of the data, in s; evaluation is restricted to it.
    one_dimensional : bool
        True if the input was (N,); evaluation then returns (K,) arrays.
    """

    splines: tuple[BSpline, ...]
    lam: float | NDArray[np.float64]
    t_min_s: float
    t_max_s: float
    one_dimensional: bool

    def __call__(self, t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """Evaluate the splines or their derivative of order ``nu``.

        Parameters
        ----------
        t : array_like, shape (K,)
            Times in s, within ``[t_min_s, t_max_s]``.
        nu : int, default 0
            Order of the derivative (0 = value). Derivatives above 3 are zero.

        Returns
        -------
        numpy.ndarray, shape (K,) or (K, M)
            Values in the unit of ``x`` per s**nu.
        """
        tt = np.asarray(t, dtype=float)
        if tt.ndim != 1:
            raise ValueError(f"t must have shape (K,); got shape {tt.shape}")
        if isinstance(nu, bool):
            raise ValueError(f"nu must be a non-negative integer; got {nu!r}")
        try:
            nu = operator.index(nu)
        except TypeError as exc:
            raise ValueError(f"nu must be a non-negative integer; got {nu!r}") from exc
        if nu < 0:
            raise ValueError(f"nu must be a non-negative integer; got {nu!r}")
        _check_within(tt, self.t_min_s, self.t_max_s, "t")
        out = np.stack([spl(tt, nu=nu) for spl in self.splines], axis=-1)
        return out[:, 0] if self.one_dimensional else out


def _recover_lam(spl: BSpline, t: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """Smoothing parameter of a fitted smoothing spline, from its optimality condition.

    The minimiser of ``sum (y_i - f(t_i))**2 + lam * int f''(u)**2 du`` is a natural cubic
    spline whose third derivative jumps at each data point by ``J_i = (y_i - f(t_i)) / lam``.
    ``lam`` is therefore the least-squares ratio ``sum r_i J_i / sum J_i**2``.
    """
    resid = y - spl(t)
    third = spl(0.5 * (t[:-1] + t[1:]), nu=3)
    jumps = np.diff(np.concatenate([[0.0], third, [0.0]]))
    denom = float(jumps @ jumps)
    if denom == 0.0:
        return math.inf
    return float(resid @ jumps) / denom


def _fit_gcv_column(t: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[BSpline, float]:
    """GCV smoothing spline of one column; returns the spline (in s) and lam (in s^3).

    :func:`scipy.interpolate.make_smoothing_spline` searches the GCV minimum with a bounded
    scalar minimiser on ``0 < lam < N`` in the units of ``t`` and an absolute tolerance of
    about 1e-5, so an optimum far below 1e-5 or above ``N`` is not found (with ``t`` in s and
    sampling at 100 Hz, typical optima are of order 1e-7 to 1e-3 s^3). The GCV criterion
    is invariant to a rescaling of time ``tau = (t - t0) / c`` (then ``lam_tau = lam / c**3``),
    so the fit is done on such a scale, starting with ``c`` = the mean sample step, and ``c``
    is adjusted until the optimum lies well inside the searched interval.
    """
    from scipy.interpolate import BSpline, make_smoothing_spline

    n = t.shape[0]
    # Data exactly on a straight line: every lam gives the same fit, lam is not identifiable.
    line = np.polyval(np.polyfit(t, y, 1), t)
    scale = max(float(np.max(np.abs(y))), float(np.finfo(float).tiny))
    straight = bool(np.max(np.abs(y - line)) <= _ZERO_RESIDUAL_RTOL * scale)

    lam_lo, lam_hi = _GCV_LAM_RANGE[0], _GCV_LAM_RANGE[1] * n
    lam_target = math.sqrt(lam_lo * lam_hi)
    step_s = (t[-1] - t[0]) / (n - 1)
    for _ in range(_GCV_MAX_RESCALES):
        tau = (t - t[0]) / step_s
        try:
            spl_tau = make_smoothing_spline(tau, y, lam=None)
        except ValueError as exc:
            raise ValueError(
                f"the GCV smoothing-spline fit failed ({exc}); the GCV criterion has no usable "
                "minimum for this signal, which is typical of data that are close to pure noise"
            ) from exc
        if straight:
            lam_tau = math.inf
            break
        lam_tau = _recover_lam(spl_tau, tau, y)
        if lam_lo <= lam_tau <= lam_hi:
            break
        if not math.isfinite(lam_tau):
            break
        ratio = lam_tau / lam_target if lam_tau > 0.0 else 1e-6
        step_s *= ratio ** (1.0 / 3.0)
    if not straight and not lam_lo <= lam_tau <= lam_hi:
        raise ValueError(
            "the GCV criterion has no minimum at a finite, positive smoothing parameter for "
            f"this signal (search ended at lam_tau = {lam_tau:.3g} in rescaled units); the "
            "data are close to noise-free or to pure noise"
        )
    spline = BSpline.construct_fast(t[0] + step_s * spl_tau.t, spl_tau.c, spl_tau.k)
    return spline, lam_tau * step_s**3


def gcv_smoothing_spline(time_s: ArrayLike, x: ArrayLike) -> GCVSpline:
    """Cubic smoothing spline per column, smoothing parameter chosen by GCV.

    Each column is fitted independently with
    :func:`scipy.interpolate.make_smoothing_spline` (``lam=None``), which minimises
    ``sum_i (x_i - f(t_i))**2 + lam * int f''(u)**2 du`` with ``lam`` chosen by generalised
    cross-validation (Woltring 1986; Wahba 1990). Because SciPy's search for the GCV minimum
    depends on the time unit, the fit is made on a rescaled time axis chosen so that the
    optimum lies inside SciPy's search interval, and mapped back to seconds; this changes
    neither the criterion nor the family of fits. SciPy does not return the chosen ``lam``;
    it is recovered from the fitted spline through the optimality condition (the jump of the
    third derivative at ``t_i`` equals the residual at ``t_i`` divided by ``lam``).

    The fit is a natural cubic spline: its second derivative is zero at the first and last
    sample, so accelerations near the ends are biased toward zero. GCV chooses ``lam`` for the
    values, not for their derivatives; second derivatives of the fit scatter about the truth
    from sample to sample.

    Parameters
    ----------
    time_s : array_like, shape (N,)
        Sample times in s, strictly increasing (need not be uniform). ``N >= 5``.
    x : array_like, shape (N,) or (N, M)
        Signal(s), time along axis 0, any unit. Must be finite.

    Returns
    -------
    GCVSpline
        Callable ``spline(t, nu=0)`` returning (K,) or (K, M) arrays; also holds the
        per-column :class:`scipy.interpolate.BSpline` objects (time in s) and ``lam`` values
        (s^3; ``inf`` for a column lying exactly on a straight line).

    Raises
    ------
    ValueError
        If ``x`` or ``time_s`` contain NaN/inf, shapes disagree, ``time_s`` is not strictly
        increasing, ``N < 5``, or the GCV criterion has no interior minimum.
    """
    arr = _as_signal(x)
    t = _as_time(time_s, arr.shape[0])
    if t.shape[0] < 5:
        raise ValueError(f"a smoothing spline needs at least 5 samples; got {t.shape[0]}")
    cols = arr.reshape(arr.shape[0], -1)
    splines = []
    lams = []
    for j in range(cols.shape[1]):
        spl, lam_j = _fit_gcv_column(t, np.ascontiguousarray(cols[:, j]))
        splines.append(spl)
        lams.append(lam_j)
    lam: float | NDArray[np.float64] = lams[0] if arr.ndim == 1 else np.asarray(lams)
    return GCVSpline(
        splines=tuple(splines),
        lam=lam,
        t_min_s=float(t[0]),
        t_max_s=float(t[-1]),
        one_dimensional=arr.ndim == 1,
    )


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


def _check_within(t: NDArray[np.float64], lo: float, hi: float, name: str) -> None:
    """Raise unless every value of ``t`` is finite and within ``[lo, hi]``."""
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{name} contains NaN or infinite values")
    if t.size == 0:
        return
    bad = (t < lo) | (t > hi)
    if np.any(bad):
        raise ValueError(
            f"{name} must lie within [{lo!r}, {hi!r}] s; {int(np.count_nonzero(bad))} value(s) "
            f"fall outside, spanning [{float(np.min(t[bad]))!r}, {float(np.max(t[bad]))!r}] s "
            f"(requested range [{float(np.min(t))!r}, {float(np.max(t))!r}] s)"
        )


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
