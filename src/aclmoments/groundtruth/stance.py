"""The designed stance: each foot's ground reaction force and the COM path they imply.

Vertical force
    Each foot's vertical force is the sum of its design's profiles (body weights, time from
    IC). The injured foot's last profile is scaled so that the COM ends the contact (the
    last take-off, or the end of the record when a foot stays down) with the design's
    vertical velocity: the impulse of all the forces equals the momentum change.

Horizontal force
    Each foot's horizontal force points from its nominal COP to the COM (a leg force through
    the COM, which changes no angular momentum) plus the design's extra ratios of its
    vertical force (``grf_ratio_x``/``grf_ratio_y``). A stick landing adds a horizontal hold
    (``com_hold_hz``): the COPs of the flat feet move (within their soles) so that the leg
    forces add the horizontal acceleration of a damped spring that brings the COM to rest
    over the support (the ankle strategy of standing balance; the forces still pass through
    the COM, so the hold changes no angular momentum); it takes hold over
    ``com_hold_engage_s`` after IC.

COM
    The COM is integrated under the sum of the forces (Runge-Kutta, at half the motion's
    step) and represented by a quintic spline of the time from IC; the GRF of the motion is
    ``F = M (c'' - g)`` of that spline, split between the feet by :meth:`Stance.split`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import simpson
from scipy.interpolate import make_interp_spline

from .. import conventions as cv
from .design import Design
from .feet import COP_MARGIN_FRACTION, FootContact
from .profiles import Profile, smooth_step_scalar

G = cv.GRAVITY_M_S2
#: Integration step of the motion (s); the COM is integrated at half of it.
STEP_S = 0.00025


def contact_span_s(design: Design) -> float:
    """Time from IC to the end of the last contact (s)."""
    other = design.other_contact
    if not design.take_off or (other is not None and other.liftoff_s is None):
        return design.record_s - design.pre_ic_s
    if other is None:
        return design.stance_s
    return max(design.stance_s, other.liftoff_s)


def _profiles(name: str, specs, start: float, end: float, stays: bool) -> list[Profile]:
    out = []
    for spec in specs:
        prof = Profile.from_spec(spec)
        if prof.values[0] != 0.0 or (prof.values[-1] != 0.0 and not stays):
            raise ValueError(f"{name}: vertical GRF profiles start and end at 0")
        if prof.times_s[0] < start - 1e-12 or prof.times_s[-1] > end + 1e-12:
            raise ValueError(f"{name}: GRF knots outside the stance")
        out.append(prof)
    return out


@dataclass(frozen=True)
class VerticalForce:
    """A foot's designed vertical force: the sum of its profiles (body weights of the body
    mass ``mass_kg``), the last one times ``scale``."""

    profiles: tuple
    scale: float
    mass_kg: float

    def __call__(self, tau: np.ndarray) -> np.ndarray:
        shapes = [prof(tau)[0] * self.mass_kg * -G[2] for prof in self.profiles]
        if not shapes:
            return np.zeros(np.shape(tau))
        if self.scale == 1.0:
            return sum(shapes)
        return sum(shapes[:-1]) + self.scale * shapes[-1]


def other_vertical_force(design: Design, mass_kg: float) -> VerticalForce:
    """The other foot's designed vertical GRF (no profile without a second contact)."""
    other = design.other_contact
    if other is None:
        return VerticalForce((), 1.0, mass_kg)
    end = contact_span_s(design) if other.liftoff_s is None else other.liftoff_s
    profiles = _profiles(f"design {design.name!r} other_contact", other.vertical_grf_bw,
                         other.touchdown_s, end, other.liftoff_s is None)  # fmt: skip
    return VerticalForce(tuple(profiles), 1.0, mass_kg)


def injured_vertical_force(design: Design, mass_kg: float) -> VerticalForce:
    """The injured foot's designed vertical GRF: the sum of the design's profiles in body
    weights, the last one scaled so that the COM leaves the contact with the designed
    vertical velocity (the impulse of both feet's forces equals the momentum change)."""
    T = contact_span_s(design)
    fine = np.linspace(0.0, T, 4001)
    name = f"design {design.name!r}"
    profiles = _profiles(name, design.vertical_grf_bw, 0.0, design.stance_s, not design.take_off)
    if not profiles:
        raise ValueError(f"{name}: no vertical GRF profile")
    if profiles[-1].values[-1] != 0.0:
        raise ValueError(f"{name}: the last vertical GRF profile (the scaled one) must end at 0")
    fine_shapes = [prof(fine)[0] * mass_kg * -G[2] for prof in profiles]
    needed = mass_kg * (
        design.com_vertical_velocity_to_m_s - design.com_velocity_ic_m_s[2] + G[2] * -T
    )
    fixed = sum(float(simpson(f, x=fine)) for f in fine_shapes[:-1])
    if design.other_contact is not None:
        fixed = fixed + float(simpson(other_vertical_force(design, mass_kg)(fine), x=fine))
    scale = (needed - fixed) / float(simpson(fine_shapes[-1], x=fine))
    if scale <= 0.0:
        raise ValueError(
            f"{name}: the fixed vertical GRF profiles already exceed the "
            f"impulse of the take-off velocity ({fixed:.0f} of {needed:.0f} N s)"
        )
    return VerticalForce(tuple(profiles), scale, mass_kg)


def vertical_grf(design: Design, mass_kg: float, tau: np.ndarray) -> np.ndarray:
    """The injured foot's designed vertical GRF (N) at ``tau`` (s from IC)."""
    return injured_vertical_force(design, mass_kg)(tau)


@dataclass(frozen=True)
class FootLoad:
    """One foot's designed load: its contact and its force profiles (time from IC)."""

    contact: FootContact
    vertical_N: object  # tau -> (N,) array
    ratio_x: Profile
    ratio_y: Profile
    mirror: float


@dataclass(frozen=True)
class Hold:
    """The horizontal COM hold of a stick landing (see the module docstring)."""

    goal_m: np.ndarray  # (2,)
    kp: float
    kd: float
    engage_s: float
    weight_N: float
    mass_kg: float

    def cop_shift(self, tau: float, fz_total: float, c: np.ndarray, v: np.ndarray,
                  height_m: float) -> np.ndarray:  # fmt: skip
        """The horizontal shift (3,) of the COPs that makes the leg forces add the hold's
        acceleration (over the vertical force, at least one body weight)."""
        engage = smooth_step_scalar(float(tau / self.engage_s))[0]
        accel = -engage * (self.kp * (c[:2] - self.goal_m) + self.kd * v[:2])
        shift = -accel * self.mass_kg * height_m / max(fz_total, self.weight_N)
        return np.array([shift[0], shift[1], 0.0])


def held_cops(loads, hold: Hold | None, tau: float, fz, cops, c, v) -> list[np.ndarray]:
    """The feet's nominal COPs ``cops`` at ``tau`` moved by the ``hold`` (flat feet only,
    kept inside their soles less the margin), given their vertical forces ``fz`` and the COM
    state ``c, v``."""
    if hold is None:
        return list(cops)
    fz_total = float(sum(fz))
    if fz_total <= 0.0:
        return list(cops)
    height = float(c[2] - sum(f * p[2] for f, p in zip(fz, cops, strict=True)) / fz_total)
    shift = hold.cop_shift(tau, fz_total, c, v, height)
    out = []
    for load, cop in zip(loads, cops, strict=True):
        contact = load.contact
        if tau < contact.pitch.flat_s:
            out.append(cop)
        else:
            out.append(contact.sole.clip(cop + shift, COP_MARGIN_FRACTION))
    return out


def designed_feet(stance, tau: np.ndarray) -> list[dict]:
    """Each foot's designed vertical force ``fz`` (n,), nominal COP ``cop`` (n, 3; moved by
    the hold) and extra horizontal ratios ``ratio`` (n, 2) at ``tau`` (s from IC), on the
    stance's COM spline."""
    loads = stance.loads
    t_abs = tau + stance.ic_s
    out = []
    for load in loads:
        c = load.contact
        inside = (t_abs >= c.start_s - 1e-9) & (t_abs <= c.end_s + 1e-9)
        ratio = np.stack([load.ratio_x(tau)[0], load.ratio_y(tau)[0] * load.mirror], axis=1)
        out.append({"fz": np.where(inside, load.vertical_N(tau), 0.0),
                    "cop": c.nominal_cops(tau), "ratio": ratio})  # fmt: skip
    if stance.hold is not None:
        for k, x in enumerate(tau):
            c, v, _ = stance.com(x + stance.ic_s)
            fz = [f["fz"][k] for f in out]
            cops = held_cops(loads, stance.hold, x, fz, [f["cop"][k] for f in out], c, v)
            for f, cop in zip(out, cops, strict=True):
                f["cop"][k] = cop
    return out


@dataclass(frozen=True)
class Stance:
    """The designed stance: the COM path (a quintic spline of the time from IC, m), the GRF
    it implies, ``F = M (c'' - g)``, and the designed loads of the feet that split it."""

    ic_s: float
    takeoff_s: float
    mass_kg: float
    com_spline: object
    ends_in_contact: bool = False
    loads: tuple = ()
    hold: Hold | None = None

    def com(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        tau = min(max(float(t - self.ic_s), 0.0), self.takeoff_s - self.ic_s)
        return tuple(np.asarray(self.com_spline(tau, nu), float) for nu in range(3))

    def grf(self, t: float) -> np.ndarray:
        if t <= self.ic_s or (t >= self.takeoff_s and not self.ends_in_contact):
            return np.zeros(3)
        return self.mass_kg * (np.asarray(self.com_spline(t - self.ic_s, 2), float) - G)

    def split(self, t: float, designed: list) -> list[np.ndarray]:
        """The total GRF at ``t`` split between the feet (one (3,) force per entry of
        ``loads``), given each foot's designed vertical force, nominal COP (3,) and extra
        horizontal ratios (2,) at ``t`` (``designed``, one triple per foot): a foot alone in
        contact carries all of it; in double support each foot carries its designed force
        (:class:`FootLoad`; the nominal COPs already moved by the hold), and the
        (round-off) difference
        between the spline's force and their sum is shared in proportion to their vertical
        forces."""
        total = self.grf(t)
        loaded = [k for k, (fz, _, _) in enumerate(designed) if fz > 0.0]
        if len(loaded) <= 1:
            out = [np.zeros(3) for _ in designed]
            out[loaded[0] if loaded else 0] = total
            return out
        c, _, _ = self.com(t)
        fz_total = sum(fz for fz, _, _ in designed)
        forces = []
        for fz, cop, ratio in designed:
            rel = c - cop
            r = rel[:2] / rel[2] + ratio
            forces.append(fz * np.array([r[0], r[1], 1.0]))
        residual = total - sum(forces)
        return [f + (d[0] / fz_total) * residual for f, d in zip(forces, designed, strict=True)]


def _accel_function(mass_kg: float, loads, hold, tau_fine):
    """The COM's acceleration ``a(k, c, v)`` at the ``k``-th time of ``tau_fine``."""
    cops = [ld.contact.nominal_cops(tau_fine) for ld in loads]
    fz = [ld.vertical_N(tau_fine) for ld in loads]
    rx = [ld.ratio_x(tau_fine)[0] for ld in loads]
    ry = [ld.ratio_y(tau_fine)[0] * ld.mirror for ld in loads]

    def accel(k: int, c: np.ndarray, v: np.ndarray) -> np.ndarray:
        out = G
        points = [p[k] for p in cops]
        if hold is not None:
            points = held_cops(loads, hold, tau_fine[k], [f[k] for f in fz], points, c, v)
        for i in range(len(loads)):
            if fz[i][k] == 0.0 and i > 0:
                continue
            rel = c - points[i]
            ratio = rel[:2] / rel[2] + np.array([rx[i][k], ry[i][k]])
            out = out + fz[i][k] / mass_kg * np.array([ratio[0], ratio[1], 1.0])
        return out

    return accel


def design_stance(design: Design, mass_kg: float, loads, hold, com_ic, com_velocity_ic) -> Stance:
    """Integrate the stance COM under the designed GRF of the feet ``loads`` (the injured
    foot's first) and the ``hold`` (or None); see the module docstring."""
    T = contact_span_s(design)
    h = STEP_S / 2
    n = int(round(T / h))
    tau_fine = np.arange(2 * n + 1) * (h / 2)
    accel = _accel_function(mass_kg, loads, hold, tau_fine)
    c = np.asarray(com_ic, float).copy()
    v = np.asarray(com_velocity_ic, float).copy()
    path = [c.copy()]
    for i in range(n):
        k = 2 * i
        a1 = accel(k, c, v)
        a2 = accel(k + 1, c + h / 2 * v, v + h / 2 * a1)
        a3 = accel(k + 1, c + h / 2 * v + h**2 / 4 * a1, v + h / 2 * a2)
        a4 = accel(k + 2, c + h * v + h**2 / 2 * a2, v + h * a3)
        c = c + h * v + h**2 / 6 * (a1 + a2 + a3)
        v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        path.append(c.copy())
    tau = np.arange(n + 1) * h
    spline = make_interp_spline(tau, np.array(path), k=5)
    ends = not design.take_off or (
        design.other_contact is not None and design.other_contact.liftoff_s is None
    )
    return Stance(design.pre_ic_s, design.pre_ic_s + T, mass_kg, spline, ends, tuple(loads), hold)
