"""Known-answer tests for aclmoments.estimation.smoothing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal
from scipy.interpolate import make_smoothing_spline

from aclmoments.estimation.smoothing import (
    SMOOTHING_METHODS,
    GCVSpline,
    SmoothedSignal,
    WinterResult,
    butterworth_design_cutoff_hz,
    butterworth_sos,
    butterworth_zero_lag,
    gcv_smoothing_spline,
    smooth_and_differentiate,
    sosfiltfilt_odd,
    weighted_moving_average,
    window_samples_from_seconds,
    winter_residual_analysis,
)

# --------------------------------------------------------------------------------------------
# Helpers (independent of the module under test)
# --------------------------------------------------------------------------------------------


def _reference_weights(window_samples: int, weights: str) -> np.ndarray:
    """Weights w_k, k = -h..h, written out from their definition."""
    h = (window_samples - 1) // 2
    if weights == "uniform":
        return np.full(window_samples, 1.0 / window_samples)
    w = np.array([h + 1 - abs(k) for k in range(-h, h + 1)], dtype=float)
    return w / w.sum()


def _wma_gain(freq_hz: float, sample_rate_hz: float, window_samples: int, weights: str) -> float:
    """Analytic (real) frequency response sum_k w_k cos(2 pi f k / fs) of the symmetric WMA."""
    h = (window_samples - 1) // 2
    k = np.arange(-h, h + 1)
    w = _reference_weights(window_samples, weights)
    return float(np.sum(w * np.cos(2.0 * np.pi * freq_hz * k / sample_rate_hz)))


def _amplitude_phase(t: np.ndarray, y: np.ndarray, freq_hz: float) -> tuple[float, float]:
    """Least-squares amplitude and phase of y ~ a sin(2 pi f t + phase) + offset."""
    w = 2.0 * np.pi * freq_hz
    design = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    (s, c, _), *_ = np.linalg.lstsq(design, y, rcond=None)
    return float(np.hypot(s, c)), float(np.arctan2(c, s))


def _gcv_score(t: np.ndarray, y: np.ndarray, lam: float) -> float:
    """GCV criterion mean(r**2) / (1 - tr(A)/n)**2 computed from the full hat matrix A."""
    n = t.size
    fit = make_smoothing_spline(t, y, lam=lam)(t)
    hat = make_smoothing_spline(t, np.eye(n), lam=lam)(t)  # column j = fit to unit vector j
    return float(np.mean((y - fit) ** 2) / (1.0 - np.trace(hat) / n) ** 2)


# --------------------------------------------------------------------------------------------
# Weighted moving average
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("weights", ["triangular", "uniform"])
@pytest.mark.parametrize("window", [3, 7, 21])
def test_wma_passes_constant_and_ramp_exactly(weights: str, window: int) -> None:
    n = 60
    t = np.arange(n) / 100.0
    constant = np.full(n, 2.5)
    ramp = 0.3 + 1.7 * t
    both = np.column_stack([constant, ramp, -4.0 * t])
    # 1e-12: the weights sum to 1 and are symmetric, and the odd reflection extends a line
    # exactly, so the only error is rounding in a sum of O(10) terms of magnitude O(1).
    np.testing.assert_allclose(
        weighted_moving_average(constant, window, weights), constant, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        weighted_moving_average(ramp, window, weights), ramp, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        weighted_moving_average(both, window, weights), both, rtol=0, atol=1e-12
    )


@pytest.mark.parametrize("weights", ["triangular", "uniform"])
@pytest.mark.parametrize("freq_hz", [1.0, 3.0, 7.5])
def test_wma_sinusoid_matches_analytic_frequency_response(weights: str, freq_hz: float) -> None:
    fs, window = 100.0, 11
    h = (window - 1) // 2
    t = np.arange(400) / fs
    x = np.sin(2.0 * np.pi * freq_hz * t + 0.3)
    y = weighted_moving_average(x, window, weights)
    gain = _wma_gain(freq_hz, fs, window, weights)
    # In the interior (h samples from each end) a symmetric FIR filter maps sin to
    # G(f) * sin exactly; the stated 1e-3 bound is met with a large margin.
    interior = slice(h, -h)
    np.testing.assert_allclose(y[interior], gain * x[interior], rtol=0, atol=1e-3)
    assert np.max(np.abs(y[interior] - gain * x[interior])) < 1e-12
    # The weights are genuinely attenuating at these frequencies (the test is not vacuous).
    assert gain < 0.999


def test_wma_triangular_weights_are_the_stated_ones() -> None:
    # An impulse returns the weights themselves (away from the edges).
    x = np.zeros(41)
    x[20] = 1.0
    y = weighted_moving_average(x, 7, "triangular")
    np.testing.assert_allclose(y[17:24], np.array([1, 2, 3, 4, 3, 2, 1]) / 16.0, atol=1e-15)
    np.testing.assert_allclose(np.delete(y, np.arange(17, 24)), 0.0, atol=1e-15)


def test_wma_zero_phase() -> None:
    fs, window, freq_hz = 200.0, 15, 2.3
    t = np.arange(1000) / fs
    x = np.sin(2.0 * np.pi * freq_hz * t + 0.7)
    y = weighted_moving_average(x, window, "triangular")
    peaks_x, _ = signal.find_peaks(x)
    peaks_y, _ = signal.find_peaks(y)
    assert peaks_x.size == peaks_y.size > 5
    # Within one sample: the peak of a sampled sinusoid is only resolved to one sample.
    assert np.max(np.abs(peaks_x - peaks_y)) <= 1


def test_wma_two_dimensional_equals_columnwise() -> None:
    rng = np.random.default_rng(3)
    x = rng.standard_normal((80, 3))
    y = weighted_moving_average(x, 9)
    assert y.shape == x.shape
    for j in range(3):
        np.testing.assert_array_equal(y[:, j], weighted_moving_average(x[:, j], 9))


@pytest.mark.parametrize("window", [4, 1, 2, 0, -3, 5.0, True])
def test_wma_rejects_bad_window(window: object) -> None:
    with pytest.raises(ValueError, match="odd integer"):
        weighted_moving_average(np.ones(20), window)  # type: ignore[arg-type]


def test_wma_rejects_window_longer_than_signal_nan_and_unknown_weights() -> None:
    with pytest.raises(ValueError, match="longer than the signal"):
        weighted_moving_average(np.ones(6), 7)
    x = np.ones(20)
    x[4] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        weighted_moving_average(x, 3)
    with pytest.raises(ValueError, match="weights"):
        weighted_moving_average(np.ones(20), 3, "gaussian")


@pytest.mark.parametrize(
    ("window_s", "fs", "expected"),
    [(0.05, 100.0, 5), (0.06, 100.0, 7), (0.069, 100.0, 7), (0.081, 100.0, 9), (0.02, 100.0, 3)],
)
def test_window_samples_from_seconds(window_s: float, fs: float, expected: int) -> None:
    assert window_samples_from_seconds(window_s, fs) == expected


def test_window_samples_from_seconds_rejects_too_short_and_bad_values() -> None:
    with pytest.raises(ValueError, match="minimum of 3"):
        window_samples_from_seconds(0.019, 100.0)  # 1.9 samples -> nearest odd is 1
    with pytest.raises(ValueError):
        window_samples_from_seconds(-0.1, 100.0)
    with pytest.raises(ValueError):
        window_samples_from_seconds(0.1, 0.0)


# --------------------------------------------------------------------------------------------
# Butterworth
# --------------------------------------------------------------------------------------------


def test_design_cutoff_correction_factor_order_2() -> None:
    c_analytic = (math.sqrt(2.0) - 1.0) ** 0.25
    # 5e-5: the commonly quoted value 0.802 (Winter 2009) is 0.80225 to 5 digits.
    assert c_analytic == pytest.approx(0.80225, abs=5e-5)
    # Far below Nyquist the pre-warping is negligible (relative effect ~ (pi fc / fs)**2,
    # ~1e-11 here), so f_design = fc / C.
    fc, fs = 1.0, 1.0e6
    design = butterworth_design_cutoff_hz(fc, fs, order=2)
    assert fc / design == pytest.approx(c_analytic, rel=1e-9)
    assert fc / design == pytest.approx(0.802, abs=5e-4)


@pytest.mark.parametrize("order", [1, 2, 3, 4])
@pytest.mark.parametrize("passes", [1, 2, 3])
def test_design_cutoff_gives_minus_3db_combined_response(order: int, passes: int) -> None:
    fs, fc = 200.0, 6.0
    design = butterworth_design_cutoff_hz(fc, fs, order=order, passes=passes)
    c = (2.0 ** (1.0 / passes) - 1.0) ** (1.0 / (2 * order))
    expected = fs / math.pi * math.atan(math.tan(math.pi * fc / fs) / c)
    assert design == pytest.approx(expected, rel=1e-14)
    sos = signal.butter(order, design, btype="low", output="sos", fs=fs)
    _, h = signal.sosfreqz(sos, worN=[fc], fs=fs)
    # 1e-9: the bilinear-transform Butterworth response is exact up to rounding in the design.
    assert abs(h[0]) ** passes == pytest.approx(1.0 / math.sqrt(2.0), rel=1e-9)


def test_design_cutoff_rejects_bad_values() -> None:
    with pytest.raises(ValueError, match="positive"):
        butterworth_design_cutoff_hz(0.0, 100.0, 2)
    with pytest.raises(ValueError, match="positive"):
        butterworth_design_cutoff_hz(-1.0, 100.0, 2)
    with pytest.raises(ValueError, match="Nyquist"):
        butterworth_design_cutoff_hz(50.0, 100.0, 2)
    with pytest.raises(ValueError, match="Nyquist"):
        butterworth_design_cutoff_hz(60.0, 100.0, 2)
    with pytest.raises(ValueError, match="order"):
        butterworth_design_cutoff_hz(6.0, 100.0, 0)


@pytest.mark.parametrize("order", [2, 4])
def test_butterworth_zero_lag_response(order: int) -> None:
    fs, fc = 200.0, 6.0
    t = np.arange(int(20 * fs)) / fs
    interior = slice(int(2 * fs), -int(2 * fs))  # edge transients excluded (2 s each side)

    def gain_and_phase(freq_hz: float) -> tuple[float, float]:
        x = np.sin(2.0 * np.pi * freq_hz * t + 0.3)
        y = butterworth_zero_lag(x, fs, fc, order=order)
        a_x, p_x = _amplitude_phase(t[interior], x[interior], freq_hz)
        a_y, p_y = _amplitude_phase(t[interior], y[interior], freq_hz)
        return a_y / a_x, p_y - p_x

    gain_fc, phase_fc = gain_and_phase(fc)
    # 1%: the stated tolerance; the corrected design makes it exact up to edge effects.
    assert gain_fc == pytest.approx(1.0 / math.sqrt(2.0), rel=0.01)
    # Zero phase: forward-backward filtering has no phase shift; 1e-6 rad allows rounding.
    assert abs(phase_fc) < 1e-6
    assert gain_and_phase(fc / 5.0)[0] > 0.99
    assert gain_and_phase(4.0 * fc)[0] < 0.02


def test_butterworth_zero_lag_cross_correlation_lag_is_zero() -> None:
    fs, fc = 200.0, 6.0
    rng = np.random.default_rng(0)
    x = rng.standard_normal(4000)
    y = butterworth_zero_lag(x, fs, fc, order=2)
    lags = signal.correlation_lags(x.size, y.size)
    xcorr = signal.correlate(y - y.mean(), x - x.mean())
    assert lags[np.argmax(xcorr)] == 0


def test_butterworth_two_dimensional_equals_columnwise() -> None:
    rng = np.random.default_rng(1)
    x = rng.standard_normal((300, 4))
    y = butterworth_zero_lag(x, 100.0, 8.0, order=3)
    assert y.shape == x.shape
    for j in range(4):
        np.testing.assert_allclose(
            y[:, j], butterworth_zero_lag(x[:, j], 100.0, 8.0, order=3), rtol=0, atol=1e-13
        )


def test_butterworth_passes_constant() -> None:
    x = np.full(50, -3.25)
    # 1e-12: unit gain at 0 Hz; only rounding in the recursive filter remains.
    np.testing.assert_allclose(butterworth_zero_lag(x, 100.0, 5.0), x, rtol=0, atol=1e-12)


@pytest.mark.parametrize("order", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("fs, fc", [(1000.0, 10.0), (50.0, 6.0), (200.0, 12.0)])
def test_numpy_butterworth_is_scipys_filter(order: int, fs: float, fc: float) -> None:
    """The NumPy design and zero-phase filtering are SciPy's ``butter`` and ``sosfiltfilt``
    (odd padding): the same frequency response (1e-12) and the same output (1e-11 of the
    signal's range) on random walks of several lengths, widths and pad lengths."""
    ours = butterworth_sos(order, fc, fs)
    scipys = signal.butter(order, fc, output="sos", fs=fs)
    _, h_ours = signal.sosfreqz(ours, worN=128, fs=fs)
    _, h_scipy = signal.sosfreqz(scipys, worN=128, fs=fs)
    np.testing.assert_allclose(h_ours, h_scipy, atol=1e-12)
    assert abs(signal.sosfreqz(ours, worN=[0.0], fs=fs)[1][0]) == pytest.approx(1.0, abs=1e-12)
    rng = np.random.default_rng(order)
    for n, m, pad in ((400, 30, 167), (25, 3, 9), (100, 1, 99)):
        x = np.cumsum(rng.normal(size=(n, m)), axis=0)
        expected = signal.sosfiltfilt(scipys, x, axis=0, padtype="odd", padlen=pad)
        got = sosfiltfilt_odd(ours, x, pad)
        assert np.max(np.abs(got - expected)) < 1e-11 * np.ptp(x)
        got_1d = sosfiltfilt_odd(ours, x[:, 0], pad)
        assert got_1d.shape == (n,)
        assert np.max(np.abs(got_1d - expected[:, 0])) < 1e-11 * np.ptp(x)


def test_butterworth_rejects_bad_inputs() -> None:
    with pytest.raises(ValueError, match="Nyquist"):
        butterworth_zero_lag(np.ones(100), 100.0, 50.0)
    with pytest.raises(ValueError, match="at least 16 samples"):
        butterworth_zero_lag(np.ones(15), 100.0, 5.0, order=2)
    butterworth_zero_lag(np.ones(16), 100.0, 5.0, order=2)  # the minimum length is accepted
    x = np.ones(100)
    x[10] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        butterworth_zero_lag(x, 100.0, 5.0)


# --------------------------------------------------------------------------------------------
# Winter residual analysis
# --------------------------------------------------------------------------------------------


def _winter_test_signal(
    noise_rms: float = 0.05, seconds: float = 10.0
) -> tuple[float, np.ndarray, np.ndarray]:
    fs = 200.0
    t = np.arange(int(seconds * fs)) / fs
    clean = np.sin(2.0 * np.pi * 1.0 * t) + 0.5 * np.sin(2.0 * np.pi * 2.5 * t + 0.4)
    noise = noise_rms * np.random.default_rng(0).standard_normal(t.size)
    return fs, clean + noise, noise


def test_winter_residual_analysis_known_signal() -> None:
    fs, x, noise = _winter_test_signal()
    result = winter_residual_analysis(x, fs)
    assert isinstance(result, WinterResult)
    true_noise_rms = float(np.sqrt(np.mean(noise**2)))
    assert 3.0 <= result.cutoff_hz <= 10.0
    # 30%: the stated tolerance; the intercept estimates the RMS of white noise.
    assert result.intercept == pytest.approx(true_noise_rms, rel=0.30)
    # Default grid: 0.5 Hz steps from 0.5 Hz to 0.4 fs = 80 Hz.
    np.testing.assert_allclose(result.cutoffs_hz, np.arange(1, 161) * 0.5)
    assert result.residuals.shape == (160,)
    # The chosen cutoff is where the (linearly interpolated) residual meets the intercept.
    r_at_cutoff = np.interp(result.cutoff_hz, result.cutoffs_hz, result.residuals)
    assert r_at_cutoff == pytest.approx(result.intercept, rel=1e-9)


def test_winter_two_dimensional_and_constant_column() -> None:
    fs, x, _ = _winter_test_signal()
    _, x2, _ = _winter_test_signal(noise_rms=0.02)
    stacked = np.column_stack([x, np.full(x.size, 7.0), x2])
    result = winter_residual_analysis(stacked, fs)
    assert result.residuals.shape == (result.cutoffs_hz.size, 3)
    assert np.shape(result.cutoff_hz) == (3,)
    assert np.shape(result.intercept) == (3,)
    for j in (0, 2):
        single = winter_residual_analysis(stacked[:, j], fs)
        assert result.cutoff_hz[j] == pytest.approx(single.cutoff_hz, rel=1e-12)
        assert result.intercept[j] == pytest.approx(single.intercept, rel=1e-9)
    # Constant column: no information; the highest grid cutoff is returned without error.
    assert result.cutoff_hz[1] == result.cutoffs_hz[-1]
    assert np.all(result.residuals[:, 1] < 1e-12)
    constant_only = winter_residual_analysis(np.zeros(400), fs)
    assert constant_only.cutoff_hz == constant_only.cutoffs_hz[-1]


def test_winter_rejects_bad_arguments() -> None:
    fs, x, _ = _winter_test_signal(seconds=2.0)
    with pytest.raises(ValueError, match="Nyquist"):
        winter_residual_analysis(x, fs, cutoffs_hz=[10.0, 50.0, 100.0])
    with pytest.raises(ValueError, match="increasing"):
        winter_residual_analysis(x, fs, cutoffs_hz=[10.0, 5.0, 20.0])
    with pytest.raises(ValueError, match="fit_fraction"):
        winter_residual_analysis(x, fs, fit_fraction=0.0)
    with pytest.raises(ValueError, match="at least 2"):
        winter_residual_analysis(x, fs, cutoffs_hz=[1.0, 2.0, 3.0, 4.0], fit_fraction=0.2)
    bad = x.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        winter_residual_analysis(bad, fs)


# --------------------------------------------------------------------------------------------
# GCV smoothing spline
# --------------------------------------------------------------------------------------------


def test_gcv_spline_noisy_quadratic_second_derivative() -> None:
    # Ballistic-like quadratic, 1 mm noise at 100 Hz over 4 s.
    fs, seconds, accel = 100.0, 4.0, -9.81
    t = np.arange(int(seconds * fs) + 1) / fs
    x = 1.0 + 2.0 * t + 0.5 * accel * t**2
    noisy = x + 1e-3 * np.random.default_rng(0).standard_normal(t.size)
    spline = gcv_smoothing_spline(t, noisy)
    t_in = np.linspace(0.25 * seconds, 0.75 * seconds, 1001)  # interior: middle half
    rel_err = (spline(t_in, nu=2) - accel) / abs(accel)
    # 10% on the RMS over the interior: GCV chooses lam to predict the values, not their
    # second derivative, and a cubic spline's second derivative is piecewise linear with a
    # breakpoint at every sample, so it scatters pointwise (up to ~25% here) about the truth.
    assert np.sqrt(np.mean(rel_err**2)) < 0.10
    # 1% on the interior mean: the scatter averages out.
    assert abs(np.mean(rel_err)) < 0.01
    # The value itself is recovered with an RMS error below the noise RMS (1 mm).
    value_err = spline(t_in) - (1.0 + 2.0 * t_in + 0.5 * accel * t_in**2)
    assert np.sqrt(np.mean(value_err**2)) < 1e-3


def test_gcv_spline_lam_is_the_gcv_minimum_and_reproduces_the_fit() -> None:
    t = np.linspace(0.0, 1.0, 101)
    y = np.sin(2.0 * np.pi * 1.3 * t) + 0.05 * np.random.default_rng(2).standard_normal(t.size)
    spline = gcv_smoothing_spline(t, y)
    assert isinstance(spline, GCVSpline)
    lam = float(spline.lam)
    assert 0.0 < lam < math.inf
    # Refitting with the reported lam reproduces the spline (1e-9: rounding in two solves).
    np.testing.assert_allclose(
        make_smoothing_spline(t, y, lam=lam)(t), spline(t), rtol=0, atol=1e-9
    )
    # The GCV score computed independently from the hat matrix is lowest at lam.
    score = _gcv_score(t, y, lam)
    assert score < _gcv_score(t, y, 0.7 * lam)
    assert score < _gcv_score(t, y, 1.4 * lam)


def test_gcv_spline_low_noise_finds_small_lam() -> None:
    # With t in s the GCV optimum here is far below 1e-5 s^3, where SciPy's search in
    # seconds stops; the fit is checked against the independently computed GCV score.
    t = np.arange(201) / 100.0
    y = 1.0 + 2.0 * t - 4.9 * t**2 + 1e-4 * np.random.default_rng(0).standard_normal(t.size)
    spline = gcv_smoothing_spline(t, y)
    lam = float(spline.lam)
    assert lam < 5e-6
    score = _gcv_score(t, y, lam)
    assert score < _gcv_score(t, y, 0.7 * lam)
    assert score < _gcv_score(t, y, 1.4 * lam)


def test_gcv_spline_shapes_and_columns() -> None:
    t = np.linspace(0.0, 2.0, 121)
    rng = np.random.default_rng(5)
    clean = np.column_stack([np.sin(2 * np.pi * t), np.cos(3 * t), np.full(t.size, 4.0)])
    x = clean + np.array([0.01, 0.01, 0.0]) * rng.standard_normal((t.size, 3))
    spline = gcv_smoothing_spline(t, x)
    t_out = np.linspace(0.0, 2.0, 37)
    assert len(spline.splines) == 3
    assert np.shape(spline.lam) == (3,)
    for nu in range(4):
        values = spline(t_out, nu=nu)
        assert values.shape == (37, 3)
        for j in range(2):
            single = gcv_smoothing_spline(t, x[:, j])
            assert single(t_out, nu=nu).shape == (37,)
            np.testing.assert_allclose(values[:, j], single(t_out, nu=nu), rtol=1e-12, atol=1e-12)
    # Constant column: lam is not identifiable (reported as inf) and the fit is the constant.
    assert spline.lam[2] == math.inf
    np.testing.assert_allclose(spline(t_out)[:, 2], 4.0, rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="within"):
        spline(np.array([2.5]))
    with pytest.raises(ValueError, match="nu"):
        spline(t_out, nu=-1)


def test_gcv_spline_rejects_bad_inputs() -> None:
    with pytest.raises(ValueError, match="at least 5"):
        gcv_smoothing_spline(np.arange(4.0), np.arange(4.0))
    with pytest.raises(ValueError, match="increasing"):
        gcv_smoothing_spline(np.array([0.0, 1.0, 1.0, 2.0, 3.0]), np.arange(5.0))
    with pytest.raises(ValueError, match="NaN"):
        gcv_smoothing_spline(np.arange(6.0), np.array([0.0, 1.0, np.nan, 3.0, 4.0, 5.0]))
    # Pure white noise: the GCV optimum is the straight line (lam -> inf); no finite lam.
    noise = np.random.default_rng(0).standard_normal(300)
    with pytest.raises(ValueError, match="GCV"):
        gcv_smoothing_spline(np.arange(300) / 100.0, noise)


# --------------------------------------------------------------------------------------------
# smooth_and_differentiate
# --------------------------------------------------------------------------------------------

AMPLITUDE = 0.8
FREQ_HZ = 1.5
FS_HZ = 120.0
# A phase offset keeps the ends away from zero crossings, where an odd reflection would
# continue the sinusoid exactly and hide edge effects.
PHASE = 0.4
OMEGA = 2.0 * np.pi * FREQ_HZ


def _sine_case() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.arange(int(3.1 * FS_HZ) + 1) / FS_HZ
    x = AMPLITUDE * np.sin(OMEGA * t + PHASE)
    t_out = np.arange(t[0] + 0.1, t[-1] - 0.1, 1e-3)  # 1000 Hz, interior
    return t, x, t_out


def _errors(result: SmoothedSignal, t_out: np.ndarray, gain: float) -> tuple[float, ...]:
    """Max errors relative to A, A w, A w^2 against gain * the analytic sinusoid."""
    pos = gain * AMPLITUDE * np.sin(OMEGA * t_out + PHASE)
    vel = gain * AMPLITUDE * OMEGA * np.cos(OMEGA * t_out + PHASE)
    acc = -gain * AMPLITUDE * OMEGA**2 * np.sin(OMEGA * t_out + PHASE)
    return (
        float(np.max(np.abs(result.position - pos)) / AMPLITUDE),
        float(np.max(np.abs(result.velocity - vel)) / (AMPLITUDE * OMEGA)),
        float(np.max(np.abs(result.acceleration - acc)) / (AMPLITUDE * OMEGA**2)),
    )


def test_methods_tuple() -> None:
    assert SMOOTHING_METHODS == ("none", "wma", "butterworth", "gcv_spline")


def test_smooth_and_differentiate_butterworth() -> None:
    t, x, t_out = _sine_case()
    result = smooth_and_differentiate(t, x, t_out, "butterworth", cutoff_hz=12.0)
    assert isinstance(result, SmoothedSignal)
    assert result.position.shape == result.velocity.shape == result.acceleration.shape
    assert result.position.shape == t_out.shape
    pos_err, vel_err, acc_err = _errors(result, t_out, gain=1.0)
    # Stated tolerances; the filter gain at 1.5 Hz is 1 - 9e-5 (order 2, fc = 12 Hz).
    assert pos_err < 1e-3
    assert vel_err < 0.01
    assert acc_err < 0.03


# Quintic-spline interpolation of samples at spacing h has error O((w h)**(6 - nu)) in the
# derivative of order nu (w h = 0.0785 here): these bounds are that order of magnitude.
_INTERP_TOL = tuple((OMEGA / FS_HZ) ** (6 - nu) for nu in range(3))


def test_smooth_and_differentiate_none() -> None:
    t, x, t_out = _sine_case()
    result = smooth_and_differentiate(t, x, t_out, "none")
    for err, tol in zip(_errors(result, t_out, gain=1.0), _INTERP_TOL, strict=True):
        assert err < tol
    # At the samples themselves the spline interpolates exactly.
    at_samples = smooth_and_differentiate(t, x, t[5:-5], "none")
    np.testing.assert_allclose(at_samples.position, x[5:-5], rtol=0, atol=1e-12)


@pytest.mark.parametrize("weights", ["triangular", "uniform"])
def test_smooth_and_differentiate_wma(weights: str) -> None:
    t, x, t_out = _sine_case()
    result = smooth_and_differentiate(t, x, t_out, "wma", window_s=0.05, weights=weights)
    n_win = window_samples_from_seconds(0.05, FS_HZ)
    assert n_win == 7  # 6 samples -> nearest odd, larger neighbour on a tie
    gain = _wma_gain(FREQ_HZ, FS_HZ, n_win, weights)
    assert gain < 0.995  # the attenuation is visible at these tolerances
    for err, tol in zip(_errors(result, t_out, gain=gain), _INTERP_TOL, strict=True):
        assert err < tol


def test_smooth_and_differentiate_wma_default_weights_are_triangular() -> None:
    t, x, t_out = _sine_case()
    default = smooth_and_differentiate(t, x, t_out, "wma", window_s=0.05)
    triangular = smooth_and_differentiate(t, x, t_out, "wma", window_s=0.05, weights="triangular")
    np.testing.assert_array_equal(default.position, triangular.position)


def test_smooth_and_differentiate_gcv_spline() -> None:
    t, x, t_out = _sine_case()
    result = smooth_and_differentiate(t, x, t_out, "gcv_spline")
    spline = gcv_smoothing_spline(t, x)
    np.testing.assert_array_equal(result.position, spline(t_out))
    np.testing.assert_array_equal(result.velocity, spline(t_out, nu=1))
    np.testing.assert_array_equal(result.acceleration, spline(t_out, nu=2))
    # Noise-free input: same tolerances as the Butterworth case.
    pos_err, vel_err, acc_err = _errors(result, t_out, gain=1.0)
    assert pos_err < 1e-3
    assert vel_err < 0.01
    assert acc_err < 0.03


@pytest.mark.parametrize(
    ("method", "params"),
    [
        ("none", {}),
        ("wma", {"window_s": 0.05}),
        ("butterworth", {"cutoff_hz": 12.0, "order": 4}),
        ("gcv_spline", {}),
    ],
)
def test_smooth_and_differentiate_two_dimensional_equals_columnwise(
    method: str, params: dict[str, float]
) -> None:
    t, x, t_out = _sine_case()
    rng = np.random.default_rng(7)
    x2 = np.column_stack([x, 0.3 * np.cos(2.0 * np.pi * 0.7 * t)]) + 1e-3 * rng.standard_normal(
        (t.size, 2)
    )
    result = smooth_and_differentiate(t, x2, t_out, method, **params)
    for field in ("position", "velocity", "acceleration"):
        assert getattr(result, field).shape == (t_out.size, 2)
    for j in range(2):
        single = smooth_and_differentiate(t, x2[:, j], t_out, method, **params)
        for field in ("position", "velocity", "acceleration"):
            # 1e-9 relative to the largest value: the same computation, up to rounding that
            # the quintic spline fit amplifies mildly in the second derivative.
            expected = getattr(single, field)
            np.testing.assert_allclose(
                getattr(result, field)[:, j],
                expected,
                rtol=0,
                atol=1e-9 * np.max(np.abs(expected)),
            )


def test_smooth_and_differentiate_rejects_bad_inputs() -> None:
    t, x, t_out = _sine_case()
    jittered = t.copy()
    jittered[10] += 1e-4  # 1.2% of the step
    with pytest.raises(ValueError, match="uniformly spaced"):
        smooth_and_differentiate(jittered, x, t_out, "none")
    with pytest.raises(ValueError, match=r"within \[0\.0, 3\.1"):
        smooth_and_differentiate(t, x, np.array([-0.01, 0.5]), "none")
    with pytest.raises(ValueError, match="spanning"):
        smooth_and_differentiate(t, x, np.array([0.5, t[-1] + 1e-3]), "none")
    with pytest.raises(ValueError, match="Nyquist"):
        smooth_and_differentiate(t, x, t_out, "butterworth", cutoff_hz=60.0)
    with pytest.raises(ValueError, match="Nyquist"):
        smooth_and_differentiate(t, x, t_out, "butterworth", cutoff_hz=75.0)
    bad = x.copy()
    bad[20] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        smooth_and_differentiate(t, bad, t_out, "none")
    with pytest.raises(ValueError, match="method"):
        smooth_and_differentiate(t, x, t_out, "kalman")
    with pytest.raises(ValueError, match="minimum of 3"):
        smooth_and_differentiate(t, x, t_out, "wma", window_s=0.01)  # 1.2 samples
    with pytest.raises(ValueError, match="longer than the signal"):
        smooth_and_differentiate(t, x, t_out, "wma", window_s=10.0)
    with pytest.raises(ValueError, match="requires"):
        smooth_and_differentiate(t, x, t_out, "butterworth")
    with pytest.raises(ValueError, match="does not accept"):
        smooth_and_differentiate(t, x, t_out, "butterworth", cutoff_hz=6.0, window_s=0.1)
    with pytest.raises(ValueError, match="does not accept"):
        smooth_and_differentiate(t, x, t_out, "none", cutoff_hz=6.0)
    with pytest.raises(ValueError, match="samples"):
        smooth_and_differentiate(t[:-1], x, t_out, "none")
