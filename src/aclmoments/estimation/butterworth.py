"""Zero-lag low-pass Butterworth filtering: the cutoff corrected for the forward and
backward passes (:func:`butterworth_design_cutoff_hz`), the filter's second-order sections
(:func:`butterworth_sos`) and the forward-backward run with odd padding
(:func:`sosfiltfilt_odd`), in NumPy alone (:func:`butterworth_zero_lag`).

Part of :mod:`aclmoments.estimation.smoothing` (see its docstring), which re-exports these names.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .signal_checks import _as_signal, _positive_finite, _positive_int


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
