"""Smooth designed time functions with exact first and second derivatives.

Every designed quantity of a ground-truth motion (joint angles, the foot's path relative to the
centre of mass, the ground reaction force shape) is a :class:`Profile`: knots joined by quintic
smooth steps ``s^3 (10 - 15 s + 6 s^2)``, which have zero first and second derivatives at both
ends of every step. A profile is therefore C2 everywhere and constant before its first and after
its last knot. :class:`Quintic` is the general quintic between two end states (value, rate and
acceleration), used where a path must join a given state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def smooth_step(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The quintic smooth step and its first two derivatives with respect to ``s``, clipped to
    [0, 1] (flat outside)."""
    s = np.asarray(s, float)
    inside = (s > 0.0) & (s < 1.0)
    c = np.clip(s, 0.0, 1.0)
    value = c**3 * (10.0 - 15.0 * c + 6.0 * c**2)
    rate = np.where(inside, 30.0 * c**2 * (1.0 - c) ** 2, 0.0)
    accel = np.where(inside, 60.0 * c * (1.0 - c) * (1.0 - 2.0 * c), 0.0)
    return value, rate, accel


def smooth_step_scalar(s: float) -> tuple[float, float, float]:
    """:func:`smooth_step` of one number, in Python floats (the truth solver's inner loop
    calls it for scalar times, where NumPy's per-call overhead is most of the cost)."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    value = s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
    return value, 30.0 * s**2 * (1.0 - s) ** 2, 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)


@dataclass(frozen=True)
class Profile:
    """Knots ``(t_s, value)``, strictly increasing in time, joined by smooth steps.

    ``value`` is in the profile's own unit (the caller converts degrees to radians). A single
    knot (or a scalar given to :meth:`from_spec`) is a constant.
    """

    times_s: tuple[float, ...]
    values: tuple[float, ...]

    @classmethod
    def from_spec(cls, spec: object, scale: float = 1.0) -> Profile:
        """From a number (constant) or a list of ``[t_s, value]`` pairs; values times ``scale``."""
        if isinstance(spec, int | float):
            return cls((0.0,), (float(spec) * scale,))
        knots = np.asarray(spec, float)
        if knots.ndim != 2 or knots.shape[1] != 2 or len(knots) == 0:
            raise ValueError(f"a profile is a number or [[t_s, value], ...], not {spec!r}")
        if np.any(np.diff(knots[:, 0]) <= 0):
            raise ValueError(f"profile knot times must increase strictly: {spec!r}")
        return cls(tuple(knots[:, 0].tolist()), tuple((knots[:, 1] * scale).tolist()))

    def __call__(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Value, rate (per s) and acceleration (per s^2) at ``t_s`` (any shape)."""
        t = np.asarray(t_s, float)
        if t.ndim == 0:  # Python floats: NumPy's per-call cost is most of a scalar's
            return tuple(np.array(x) for x in self._steps(float(t), smooth_step_scalar))
        return tuple(np.zeros(t.shape) + x for x in self._steps(t, smooth_step))

    def _steps(self, t, step) -> tuple:
        """The first knot's value plus each knot step's ``step`` (the smooth step of floats or
        arrays) at ``t``: value, rate and acceleration."""
        value, rate, accel = float(self.values[0]), 0.0, 0.0
        for k in range(len(self.times_s) - 1):
            t0, t1 = self.times_s[k], self.times_s[k + 1]
            dy, dt = self.values[k + 1] - self.values[k], t1 - t0
            s, ds, dds = step((t - t0) / dt)
            value = value + dy * s
            rate = rate + dy * ds / dt
            accel = accel + dy * dds / dt**2
        return value, rate, accel


@dataclass(frozen=True)
class Quintic:
    """The quintic polynomial over ``[t0_s, t0_s + duration_s]`` with the given end states
    (each an array of any shape: value, rate, acceleration); outside the interval the end
    state continues with constant acceleration, so the function stays C2."""

    t0_s: float
    duration_s: float
    coefficients: np.ndarray  # (6, ...)

    @classmethod
    def between(cls, t0_s, duration_s, start, end) -> Quintic:
        """``start`` and ``end`` are (value, rate, acceleration) triples."""
        (p0, v0, a0), (p1, v1, a1) = (
            tuple(np.asarray(x, float) for x in start),
            tuple(np.asarray(x, float) for x in end),
        )
        T = float(duration_s)
        c3 = (20 * (p1 - p0) - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T**2) / (2 * T**3)
        c4 = (30 * (p0 - p1) + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T**2) / (2 * T**4)
        c5 = (12 * (p1 - p0) - 6 * (v1 + v0) * T - (a0 - a1) * T**2) / (2 * T**5)
        return cls(float(t0_s), T, np.stack([p0, v0, a0 / 2, c3, c4, c5]))

    def __call__(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Value, rate and acceleration at the scalar time ``t_s``."""
        c = self.coefficients
        tau = float(t_s) - self.t0_s
        extra = 0.0
        if tau > self.duration_s:
            extra, tau = tau - self.duration_s, self.duration_s
        elif tau < 0.0:
            extra, tau = tau, 0.0
        basis = np.array(
            [
                [tau**k for k in range(6)],
                [k * tau ** max(k - 1, 0) for k in range(6)],
                [k * (k - 1) * tau ** max(k - 2, 0) for k in range(6)],
            ]
        )
        # One product for the three (a tensordot each costs its axis handling per call).
        value, rate, accel = (basis @ c.reshape(6, -1)).reshape((3, *c.shape[1:]))
        if extra:
            value = value + rate * extra + 0.5 * accel * extra**2
            rate = rate + accel * extra
        return value, rate, accel
