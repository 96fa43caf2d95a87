"""The feet of a ground-truth motion: their soles on the ground, pitch, nominal COP and path.

Each foot that touches the ground has a designed *contact*: the interval it is down (from
touchdown to lift-off, or to the end of the record), its sole at rest (:class:`Sole`, a
rectangle on the ground at the foot's rest position and yaw), its pitch over time
(:class:`Pitch`) and its nominal centre of pressure (COP) along and across the sole.

Pitch
    The truth's foot is one rigid segment with a flat sole (heel to toe tip, +- half the foot
    breadth). A heel strike lands with the foot dorsiflexed (toes up, pitch > 0): only the
    heel's edge is on the ground, the foot rotates about that edge until it is flat; a
    forefoot landing lands plantarflexed (heel up, pitch < 0) and rotates about the toe's edge
    as the heel drops. While pitched, the edge is the only part of the sole on the ground, so
    the nominal COP lies on it (the design's COP path must start there and leave it only once
    the foot is flat). The pitch may stay non-zero to the end of the contact (a light touch on
    the toes).

Path
    The foot's *pivot* (the edge it rotates about; the mid-sole point of a foot that is never
    pitched) follows, as the injured foot's mid-sole point always did: before touchdown a
    quintic relative to the COM that ends with the design's landing velocity; over
    ``settle_s`` a quintic that arrests it (the compliance of shoe and surface); rest; after
    lift-off a quintic relative to the COM. The mid-sole point (the point the motion
    constrains) is the pivot plus the rotated vector from the pivot to it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import conventions as cv
from ..physics.bodymodel import FOOT_BREADTH_PER_HEIGHT
from .body import TruthBody
from .profiles import Profile, Quintic, smooth_step, smooth_step_scalar

#: The COP stays this fraction of the sole's length (and breadth) inside its edges (flat foot).
COP_MARGIN_FRACTION = 0.1
#: The COP's balance feedback takes hold over this time after the foot is down and flat (s).
FEEDBACK_ENGAGE_S = 0.04


@dataclass(frozen=True)
class Sole:
    """A foot's sole at rest as a rectangle on the ground: its mid-sole point ``centre`` (3,),
    the unit vectors ``along`` (heel to toe) and ``lateral`` (3,), the distances of heel and
    toe from the centre along it (m, heel negative) and the half breadth (m)."""

    centre: np.ndarray
    along: np.ndarray
    lateral: np.ndarray
    heel_m: float
    toe_m: float
    half_breadth_m: float

    def point(self, fraction: float, lateral_fraction: float) -> np.ndarray:
        """The point at ``fraction`` of heel to toe and ``lateral_fraction`` of the half
        breadth (+ lateral)."""
        x = self.heel_m + fraction * (self.toe_m - self.heel_m)
        return self.centre + x * self.along + lateral_fraction * self.half_breadth_m * self.lateral

    def clip(self, point: np.ndarray, margin: float) -> np.ndarray:
        """``point`` moved into the rectangle shrunk by ``margin`` (fraction) of its size."""
        rel = point - self.centre
        # Python's min and max: numpy.clip's per-call cost on single numbers is most of the
        # truth solver's time in a stick landing's hold.
        x = min(max(float(rel @ self.along), self.heel_m * (1 - margin)), self.toe_m * (1 - margin))
        limit = self.half_breadth_m * (1 - margin)
        y = min(max(float(rel @ self.lateral), -limit), limit)
        return self.centre + x * self.along + y * self.lateral

    def fractions(self, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Heel-to-toe fraction and lateral fraction of ``point`` (..., 3)."""
        rel = np.asarray(point, float) - self.centre
        along = (rel @ self.along - self.heel_m) / (self.toe_m - self.heel_m)
        return along, rel @ self.lateral / self.half_breadth_m


def design_sole(side: str, body: TruthBody, height_m: float, yaw_rad: float,
                centre=(0.0, 0.0, 0.0)) -> Sole:  # fmt: skip
    """The sole of ``side``'s foot of ``body`` at rest at ``centre`` with yaw ``yaw_rad``."""
    g = body.geometry
    heel = float(g.foot_points[f"{side}_heel"][0])
    toe = float(g.foot_points[f"{side}_toe"][0])
    mid = 0.5 * (heel + toe)
    along = np.array([np.cos(yaw_rad), np.sin(yaw_rad), 0.0])
    left = np.array([-np.sin(yaw_rad), np.cos(yaw_rad), 0.0])
    lateral = -left if side == "right" else left
    half = 0.5 * FOOT_BREADTH_PER_HEIGHT * height_m
    return Sole(np.asarray(centre, float), along, lateral, heel - mid, toe - mid, half)


@dataclass(frozen=True)
class Pitch:
    """A foot's designed pitch (rad, + toes up) as a profile of the time from IC.

    ``pivot_fraction``: 0 (heel edge) for a heel strike, 1 (toe edge) for a forefoot
    contact, None for a foot that is always flat; ``flat_s``: the time from IC from which
    the foot is flat (``-inf`` for a foot always flat, ``inf`` for one never flat)."""

    profile: Profile
    pivot_fraction: float | None
    flat_s: float

    @classmethod
    def from_spec(cls, spec, where: str) -> Pitch:
        profile = Profile.from_spec(spec, np.deg2rad(1.0))
        values = np.asarray(profile.values)
        if not np.any(values != 0.0):
            return cls(profile, None, -np.inf)
        signs = np.sign(values[values != 0.0])
        if np.any(signs != signs[0]):
            raise ValueError(f"{where}: foot_pitch_deg changes sign (heel and toe contacts)")
        zero = np.flatnonzero(values == 0.0)
        flat = np.inf
        if len(zero) and zero[0] > 0:
            if np.any(values[zero[0] :] != 0.0):
                raise ValueError(f"{where}: foot_pitch_deg must stay 0 once the foot is flat")
            flat = profile.times_s[zero[0]]
        elif len(zero):
            raise ValueError(f"{where}: foot_pitch_deg starts flat and then pitches")
        return cls(profile, 0.0 if signs[0] > 0 else 1.0, float(flat))

    def rotation(self, yaw_rad: float, tau: float):
        """The foot's orientation (3, 3), angular velocity and acceleration (3,) at ``tau``."""
        beta, rate, accel = (float(x) for x in self.profile(np.array(tau)))
        rz = cv.elementary_rotation("z", yaw_rad)
        # A positive pitch (toes up) is a negative rotation about the foot's left (y) axis.
        rotation = rz @ cv.elementary_rotation("y", -beta)
        axis = rz[:, 1]
        return rotation, -rate * axis, -accel * axis


@dataclass(frozen=True)
class FootContact:
    """One foot's designed contact (see the module docstring): ``side``; the absolute times
    ``start_s`` (touchdown) and ``end_s`` (lift-off; the record's end when it stays down);
    ``stays`` (no lift-off); the ``sole`` at rest; ``pitch``; the nominal COP profiles
    (heel-to-toe and lateral fractions of time from IC); ``ic_s``: the record time of IC;
    ``slide``: for a foot that lands pitched, the settle quintic of its pivot (the nominal COP
    follows the edge's horizontal motion while it settles, so it stays on the edge)."""

    side: str
    start_s: float
    end_s: float
    stays: bool
    sole: Sole
    yaw_rad: float
    pitch: Pitch
    cop_fraction: Profile
    cop_lateral_fraction: Profile
    ic_s: float
    slide: Quintic | None = None

    @property
    def pitched(self) -> bool:
        return self.pitch.pivot_fraction is not None

    @property
    def pivot_m(self) -> float:
        """The pivot's distance from the mid-sole point along the foot (m)."""
        if not self.pitched:
            return 0.0
        return self.sole.heel_m if self.pitch.pivot_fraction == 0.0 else self.sole.toe_m

    def in_contact(self, t: float) -> bool:
        return self.start_s - 1e-9 <= t <= self.end_s + 1e-9

    def _slide(self, tau: float) -> np.ndarray:
        """Horizontal offset (3,) of a pitched foot's pivot from its rest while it settles."""
        q = self.slide
        t = tau + self.ic_s
        if q is None or not q.t0_s <= t < q.t0_s + q.duration_s:
            return np.zeros(3)
        offset = q(t)[0] - q(q.t0_s + q.duration_s)[0]
        return offset * np.array([1.0, 1.0, 0.0])

    def nominal_cop(self, tau: float) -> np.ndarray:
        """The nominal COP (3,) on the ground at ``tau`` (s from IC)."""
        frac = float(self.cop_fraction(tau)[0][()])
        lat = float(self.cop_lateral_fraction(tau)[0][()])
        if self.slide is None:
            return self.sole.point(frac, lat)
        return self.sole.point(frac, lat) + self._slide(tau)

    def nominal_cops(self, tau: np.ndarray) -> np.ndarray:
        """The nominal COP (n, 3) at the times ``tau`` (n,)."""
        frac = self.cop_fraction(tau)[0]
        lat = self.cop_lateral_fraction(tau)[0]
        out = np.array([self.sole.point(f, s) for f, s in zip(frac, lat, strict=True)])
        if self.slide is not None:
            out = out + np.array([self._slide(float(x)) for x in np.atleast_1d(tau)])
        return out

    def engage(self, tau: float) -> float:
        """How far the balance feedback has taken hold of this foot's COP (0 to 1): over
        :data:`FEEDBACK_ENGAGE_S` from touchdown, or from the time it is flat."""
        start = max(self.start_s - self.ic_s, self.pitch.flat_s)
        if not np.isfinite(start):
            return 0.0
        return smooth_step_scalar(float((tau - start) / FEEDBACK_ENGAGE_S))[0]

    def engages(self, tau: np.ndarray) -> np.ndarray:
        """:meth:`engage` at the times ``tau`` (n,)."""
        start = max(self.start_s - self.ic_s, self.pitch.flat_s)
        if not np.isfinite(start):
            return np.zeros(np.shape(tau))
        return smooth_step((np.asarray(tau, float) - start) / FEEDBACK_ENGAGE_S)[0]

    def base_cop(self, nominal: np.ndarray) -> np.ndarray:
        """The COP before the balance feedback: the nominal one kept off the edges of a flat
        sole; on a pitched foot the nominal one (on the edge that bears the load)."""
        return nominal if self.pitched else self.sole.clip(nominal, COP_MARGIN_FRACTION)

    def check(self, where: str) -> None:
        """The nominal COP lies inside the sole and, while the foot is pitched, on its
        pivot edge (1 ms samples over the contact)."""
        tau = np.arange(self.start_s, self.end_s + 5e-4, 1e-3) - self.ic_s
        frac = self.cop_fraction(tau)[0]
        lat = self.cop_lateral_fraction(tau)[0]
        if np.any((frac < -1e-9) | (frac > 1 + 1e-9)) or np.any(np.abs(lat) > 1 + 1e-9):
            raise ValueError(f"{where}: the nominal COP leaves the sole")
        if self.pitched:
            pitched = tau < self.pitch.flat_s - 1e-9
            if np.any(np.abs(frac[pitched] - self.pitch.pivot_fraction) > 1e-9):
                edge = "heel (0)" if self.pitch.pivot_fraction == 0.0 else "toe (1)"
                raise ValueError(
                    f"{where}: cop_fraction must stay at the {edge} while the foot is pitched "
                    f"(until {self.pitch.flat_s:g} s after IC)"
                )


@dataclass(frozen=True)
class FootPath:
    """The designed pose of a foot over the whole record (see the module docstring):
    ``contact`` and the pivot's quintics: ``approach`` (relative to the COM, before
    touchdown), ``settle`` (absolute, from touchdown) and ``swing`` (relative to the COM,
    after lift-off; None when the foot stays down)."""

    contact: FootContact
    approach: Quintic
    settle: Quintic
    swing: Quintic | None

    def pivot(self, t: float, com) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pivot's position, velocity and acceleration (world) at ``t``; ``com(t)`` gives
        the COM's."""
        c = self.contact
        if t < c.start_s:
            x, v, a = com(t)
            d, dd, ddd = self.approach(t)
            return x + d, v + dd, a + ddd
        if t <= c.end_s or self.swing is None:
            return self.settle(t)
        x, v, a = com(t)
        d, dd, ddd = self.swing(t)
        return x + d, v + dd, a + ddd

    def pose(self, t: float, com):
        """Mid-sole point (position, velocity, acceleration) and orientation (rotation,
        angular velocity, angular acceleration) of the foot at ``t``, world frame."""
        c = self.contact
        p, v, a = self.pivot(t, com)
        if not c.pitched:
            zero = np.zeros(3)
            return p, v, a, cv.elementary_rotation("z", c.yaw_rad), zero, zero
        rotation, omega, alpha = c.pitch.rotation(c.yaw_rad, t - c.ic_s)
        r = rotation @ np.array([-c.pivot_m, 0.0, 0.0])
        p = p + r
        v = v + cv.cross(omega, r)
        a = a + cv.cross(alpha, r) + cv.cross(omega, cv.cross(omega, r))
        return p, v, a, rotation, omega, alpha


def approach_quintic(t_s: float, state, reversal: float, offset: np.ndarray) -> Quintic:
    """The quintic from the record's start to ``t_s`` that ends at ``state`` (the pivot
    relative to the COM: position, velocity, acceleration): its horizontal velocity at the
    start is ``-reversal`` times that at ``t_s`` (a swing leg reaching forward, then
    retracting), its horizontal path moves by the mean of the two velocities times ``t_s``,
    and it starts ``offset`` (3,) away."""
    d, dd, ddd = state
    horizontal = np.array([1.0, 1.0, 0.0])
    dd_0 = -reversal * dd * horizontal
    d_0 = d - 0.5 * (dd_0 + dd) * t_s * horizontal + offset
    return Quintic.between(0.0, t_s, (d_0, dd_0, np.zeros(3)), (d, dd, ddd))


def swing_quintic(t_s: float, duration_s: float, state, reversal: float, lift_m: float):
    """The quintic from lift-off at ``t_s`` (pivot relative to the COM: ``state``) over
    ``duration_s``: its horizontal velocity relative to the COM goes to ``-reversal`` times
    its value at lift-off and it rises by ``lift_m`` above that path."""
    d, dd, ddd = state
    horizontal = np.array([1.0, 1.0, 0.0])
    dd_end = -reversal * dd * horizontal
    end = d + 0.5 * (dd + dd_end) * duration_s * horizontal
    end = end + np.array([0.0, 0.0, lift_m])
    return Quintic.between(t_s, duration_s, (d, dd, ddd), (end, dd_end, np.zeros(3)))
