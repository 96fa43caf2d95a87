"""Checks of the arguments of the smoothers of :mod:`aclmoments.estimation.smoothing`: sampled
signals
(``(N,)`` or ``(N, M)``, time along axis 0), time vectors, positive numbers and integers.
Inconsistent arguments raise :class:`ValueError`; nothing is silently clipped or adjusted.
"""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

# Relative tolerance on the sampling step for a time vector to count as uniform.
_UNIFORM_STEP_RTOL = 1e-6

# Residuals at or below this fraction of the signal magnitude are treated as exactly zero
# (rounding level) by the residual analysis.
_ZERO_RESIDUAL_RTOL = 1e-12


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
