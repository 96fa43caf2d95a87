"""Winter's residual analysis: the Butterworth cutoff of a signal chosen from the data
(:func:`winter_residual_analysis`).

Part of :mod:`aclmoments.estimation.smoothing` (see its docstring), which re-exports these names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .butterworth import butterworth_design_cutoff_hz, butterworth_zero_lag
from .signal_checks import _ZERO_RESIDUAL_RTOL, _as_signal, _positive_finite, _positive_int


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


def _residual_grid(
    cutoffs_hz: ArrayLike | None, sample_rate_hz: float, order: int
) -> NDArray[np.float64]:
    """The cutoff grid (K,), Hz, of :func:`winter_residual_analysis`: ``cutoffs_hz`` checked
    (shape (K,), positive, finite, strictly increasing), or the default grid
    (:func:`_default_residual_grid_hz`) when None; at least 3 points."""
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
    return grid


def _fit_point_count(fit_fraction: float, grid_size: int) -> int:
    """Number of the highest grid cutoffs the straight-line fit uses: ``ceil(fit_fraction
    K)`` of the ``grid_size`` K, with ``fit_fraction`` in (0, 1]; at least 2."""
    try:
        fit_fraction = float(fit_fraction)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"fit_fraction must be a number in (0, 1]; got {fit_fraction!r}") from exc
    if not 0.0 < fit_fraction <= 1.0:
        raise ValueError(f"fit_fraction must be in (0, 1]; got {fit_fraction!r}")
    n_fit = math.ceil(fit_fraction * grid_size - 1e-9)
    if n_fit < 2:
        raise ValueError(
            f"fit_fraction={fit_fraction!r} of {grid_size} grid points leaves {n_fit} point(s) "
            "for the straight-line fit; at least 2 are needed"
        )
    return n_fit


def _residuals(
    cols: NDArray[np.float64], sample_rate_hz: float, grid: NDArray[np.float64], order: int
) -> NDArray[np.float64]:
    """RMS residual ``R(fc)`` (K, M), in the unit of the signal, between each column of
    ``cols`` (N, M) and its zero-lag Butterworth filtering (:func:`butterworth_zero_lag`,
    single-pass ``order``) at each cutoff of ``grid`` (K,), Hz."""
    # The filter has unit gain at 0 Hz, so removing each column's mean leaves the residuals
    # unchanged mathematically and keeps rounding errors relative to the signal variation.
    centred = cols - np.mean(cols, axis=0)
    residuals = np.empty((grid.size, cols.shape[1]))
    for i, fc in enumerate(grid):
        filtered = butterworth_zero_lag(centred, sample_rate_hz, float(fc), order)
        residuals[i] = np.sqrt(np.mean((centred - filtered) ** 2, axis=0))
    return residuals


def _crossing_cutoffs(
    cols: NDArray[np.float64],
    residuals: NDArray[np.float64],
    grid: NDArray[np.float64],
    n_fit: int,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per column of ``cols`` (N, M): the intercept at 0 Hz of the straight line fitted to
    the residuals (K, M) at the highest ``n_fit`` cutoffs of ``grid`` (K,), Hz (the noise RMS,
    unit of the signal), and the cutoff (Hz) at which the residual first falls to it,
    interpolated linearly between grid points (the highest cutoff for a column whose
    residuals are zero to rounding). Returns the cutoffs (M,) and the intercepts (M,)."""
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
    return chosen, intercepts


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
    grid = _residual_grid(cutoffs_hz, sample_rate_hz, order)
    n_fit = _fit_point_count(fit_fraction, grid.size)
    cols = arr.reshape(arr.shape[0], -1)
    residuals = _residuals(cols, sample_rate_hz, grid, order)
    chosen, intercepts = _crossing_cutoffs(cols, residuals, grid, n_fit)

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
