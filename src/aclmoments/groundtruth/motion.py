"""The motion of a ground-truth case: designed kinematics that obey Newton's laws exactly.

Only gravity and the contact of the injured foot act on the truth body. The root (pelvis) has no
actuator in any of its six degrees of freedom, and no wrench other than the contact's acts on
any body. The motion is made so that this holds exactly, and the loads are then derived from it
(:mod:`.loads`), instead of being the outcome of a controlled forward simulation.

Unknowns and constraints
    Twelve coordinates are solved for at every instant: the six of the root and six of the
    injured leg (hip flexion, adduction and internal rotation, knee flexion, ankle
    dorsiflexion and inversion). Every other coordinate (trunk, head, arms, the other leg, and
    the injured knee's valgus and rotation and the ankle's rotation) follows its designed
    profile. The twelve accelerations solve twelve linear equations:

    * the injured foot's pose (6): its mid-sole point follows the designed path and the foot
      keeps its designed orientation (flat, at the design's yaw);
    * the whole-body COM (3): ``M a_com = F + M g`` with the designed GRF ``F`` (zero in
      flight, so the COM is ballistic before IC and after take-off);
    * the whole-body angular momentum about the COM (3): ``dH/dt = (p - c) x F + T e_z`` with
      the COP ``p`` and free moment ``T`` (zero in flight: ``H`` is conserved).

    The equations are the constraints differentiated twice (Pinocchio's frame, COM and
    centroidal-momentum Jacobians and their drift terms), with Baumgarte terms that keep the
    integrated positions on the constraints (errors of order 1e-9 m). The state is integrated
    with the classical Runge-Kutta method at :data:`STEP_S`, and every output sample carries
    the acceleration the equations gave at its state.

Design of the constrained quantities
    * GRF: the design's vertical profiles (body weights) summed over the stance, horizontal
      components as ratios of the vertical one; zero at IC and take-off with zero slope, so the
      load rises without a step.
    * COM: ballistic through the design's velocity at IC before IC, the double integral of
      ``F / M + g`` in stance, ballistic after take-off.
    * Injured foot: before IC its mid-sole point moves relative to the COM along a quintic that
      ends at IC with the design's landing velocity (relative to the ground) and zero
      acceleration; over ``settle_s`` a quintic arrests it (the compliance of shoe and
      surface: a few millimetres); it rests until take-off, and after take-off it moves
      relative to the COM along a quintic from the take-off state.
    * COP: the design's nominal path along the foot plus a balance feedback that returns the
      pelvis orientation to its nominal profile, as a player balances on one foot: the COP
      moves by the corrective moment over the vertical force (over the body weight where the
      force is smaller), and a free moment within +-:data:`FREE_MOMENT_PER_FZ_M` times the
      vertical force acts; the feedback takes hold over the first :data:`FEEDBACK_ENGAGE_S`
      of the stance; the COP is kept inside the sole's rectangle (heel to toe, +- half the
      foot breadth, less :data:`COP_MARGIN_FRACTION`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.interpolate import make_interp_spline

from .. import conventions as cv
from ..physics.bodymodel import FOOT_BREADTH_PER_HEIGHT
from .body import TruthBody
from .design import Design
from .profiles import Profile, Quintic, smooth_step

G = cv.GRAVITY_M_S2
#: Integration step (s); output samples every :data:`OUTPUT_STEP_S`.
STEP_S = 0.00025
OUTPUT_STEP_S = 0.001
#: Baumgarte gains of the constraint stabilisation (1/s^2 and 1/s).
KP_CONSTRAINT = 400.0**2
KD_CONSTRAINT = 2 * 400.0
#: The injured knee must stay this flexed (rad): a straight knee is a singular posture.
MIN_KNEE_FLEXION_RAD = np.deg2rad(5.0)
#: Largest condition number of the constraint equations before the design is refused.
MAX_CONDITION = 1e4
#: Largest free moment per newton of vertical force (m).
FREE_MOMENT_PER_FZ_M = 0.004
#: The COP's balance feedback takes hold over this time after IC (s).
FEEDBACK_ENGAGE_S = 0.04
#: The COP stays this fraction of the sole's length (and breadth) inside its edges.
COP_MARGIN_FRACTION = 0.1
SOLVED_LEG = ("hip_flexion", "hip_adduction", "hip_int_rotation", "knee_flexion",
              "ankle_dorsiflexion", "ankle_inversion")  # fmt: skip
#: Midline coordinates (and the pelvis's) whose sign flips when a design is mirrored.
_MIRRORED = (
    "pelvis_rotation",
    "pelvis_list",
    "lumbar_lateral_bending",
    "lumbar_axial_rotation",
    "thoracic_lateral_bending",
    "thoracic_axial_rotation",
    "neck_lateral_bending",
    "neck_axial_rotation",
)
ROOT = tuple(cv.ROOT_TRANSLATIONS) + tuple(name for name, _ in cv.ROOT_ROTATIONS)


def solved_coordinates(side: str) -> tuple[str, ...]:
    return ROOT + tuple(f"{side}_{c}" for c in SOLVED_LEG)


def _mirror(design: Design) -> float:
    """+1 for a right-side design as written, -1 when the injured side is the left."""
    return 1.0 if design.injured_side == "right" else -1.0


def designed_profiles(design: Design) -> dict[str, Profile]:
    """Named coordinate -> profile in radians of time from IC, for every designed coordinate
    and the nominal pelvis orientation."""
    side = design.injured_side
    other = "left" if side == "right" else "right"
    mirror = _mirror(design)
    out = {}
    for key, spec in design.profiles.items():
        if key.startswith("injured_"):
            name = f"{side}_{key.removeprefix('injured_')}"
        elif key.startswith("other_"):
            name = f"{other}_{key.removeprefix('other_')}"
        else:
            name = key
        if name not in cv.COORDINATES or name in cv.ROOT_TRANSLATIONS:
            raise ValueError(f"design {design.name!r}: unknown profile {key!r}")
        if name in solved_coordinates(side)[6:]:
            raise ValueError(f"design {design.name!r}: {name} is solved for, not designed")
        sign = mirror if name in _MIRRORED else 1.0
        out[name] = Profile.from_spec(spec, np.deg2rad(1.0) * sign)
    return out


@dataclass(frozen=True)
class Sole:
    """The injured foot's sole at rest as a rectangle on the ground: its mid-sole point
    ``centre`` (3,), the unit vectors ``along`` (heel to toe) and ``lateral`` (3,), the
    distances of heel and toe from the centre along it (m, heel negative) and the half
    breadth (m)."""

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
        x = np.clip(rel @ self.along, self.heel_m * (1 - margin), self.toe_m * (1 - margin))
        limit = self.half_breadth_m * (1 - margin)
        y = np.clip(rel @ self.lateral, -limit, limit)
        return self.centre + x * self.along + y * self.lateral


def design_sole(design: Design, body: TruthBody, yaw_rad: float) -> Sole:
    side = design.injured_side
    g = body.geometry
    heel = float(g.foot_points[f"{side}_heel"][0])
    toe = float(g.foot_points[f"{side}_toe"][0])
    mid = 0.5 * (heel + toe)
    along = np.array([np.cos(yaw_rad), np.sin(yaw_rad), 0.0])
    left = np.array([-np.sin(yaw_rad), np.cos(yaw_rad), 0.0])
    lateral = -left if side == "right" else left
    half = 0.5 * FOOT_BREADTH_PER_HEIGHT * design.height_m
    return Sole(np.zeros(3), along, lateral, heel - mid, toe - mid, half)


@dataclass(frozen=True)
class Stance:
    """The designed stance: the COM path (a quintic spline of the time from IC, m) and the GRF
    it implies, ``F = M (c'' - g)``."""

    ic_s: float
    takeoff_s: float
    mass_kg: float
    com_spline: object

    def com(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        tau = float(np.clip(t - self.ic_s, 0.0, self.takeoff_s - self.ic_s))
        return tuple(np.asarray(self.com_spline(tau, nu), float) for nu in range(3))

    def grf(self, t: float) -> np.ndarray:
        if t <= self.ic_s or t >= self.takeoff_s:
            return np.zeros(3)
        return self.mass_kg * (np.asarray(self.com_spline(t - self.ic_s, 2), float) - G)


def _integral(t: np.ndarray, f: np.ndarray) -> float:
    from scipy.integrate import simpson

    return float(simpson(f, x=t))


def vertical_grf(design: Design, mass_kg: float, tau: np.ndarray) -> np.ndarray:
    """The designed vertical GRF (N) at ``tau`` (s from IC): the sum of the design's profiles
    in body weights, the last one scaled so that the COM leaves with the designed vertical
    velocity (the impulse equals the momentum change)."""
    T = design.stance_s
    fine = np.linspace(0.0, T, 4001)
    shapes, fine_shapes = [], []
    for spec in design.vertical_grf_bw:
        prof = Profile.from_spec(spec)
        if prof.values[0] != 0.0 or prof.values[-1] != 0.0:
            raise ValueError(f"design {design.name!r}: vertical GRF profiles start and end at 0")
        if prof.times_s[0] < 0.0 or prof.times_s[-1] > T + 1e-12:
            raise ValueError(f"design {design.name!r}: GRF knots outside the stance")
        shapes.append(prof(tau)[0] * mass_kg * -G[2])
        fine_shapes.append(prof(fine)[0] * mass_kg * -G[2])
    if not shapes:
        raise ValueError(f"design {design.name!r}: no vertical GRF profile")
    needed = mass_kg * (
        design.com_vertical_velocity_to_m_s - design.com_velocity_ic_m_s[2] + G[2] * -T
    )
    fixed = sum(_integral(fine, f) for f in fine_shapes[:-1])
    scale = (needed - fixed) / _integral(fine, fine_shapes[-1])
    if scale <= 0.0:
        raise ValueError(
            f"design {design.name!r}: the fixed vertical GRF profiles already exceed the "
            f"impulse of the take-off velocity ({fixed:.0f} of {needed:.0f} N s)"
        )
    return sum(shapes[:-1]) + scale * shapes[-1]


def design_stance(design: Design, mass_kg: float, sole: Sole, com_ic, com_velocity_ic) -> Stance:
    """Integrate the stance COM under the designed GRF. The vertical force is designed
    (:func:`vertical_grf`); the horizontal force points from the nominal COP to the COM (a
    leg force through the COM, which changes no angular momentum) plus the design's extra
    ratios ``grf_ratio_x``/``grf_ratio_y`` of the vertical force."""
    T = design.stance_s
    h = STEP_S / 2
    n = int(round(T / h))
    tau_fine = np.arange(2 * n + 1) * (h / 2)
    fz = vertical_grf(design, mass_kg, tau_fine)
    mirror = _mirror(design)
    rx = Profile.from_spec(design.grf_ratio_x)(tau_fine)[0]
    ry = Profile.from_spec(design.grf_ratio_y)(tau_fine)[0] * mirror
    frac = Profile.from_spec(design.cop_fraction)(tau_fine)[0]
    lat = Profile.from_spec(design.cop_lateral_fraction)(tau_fine)[0]
    cop = np.array([sole.point(f, s) for f, s in zip(frac, lat, strict=True)])

    def accel(k: int, c: np.ndarray) -> np.ndarray:
        rel = c - cop[k]
        ratio = rel[:2] / rel[2] + np.array([rx[k], ry[k]])
        return G + fz[k] / mass_kg * np.array([ratio[0], ratio[1], 1.0])

    c = np.asarray(com_ic, float).copy()
    v = np.asarray(com_velocity_ic, float).copy()
    path = [c.copy()]
    for i in range(n):
        k = 2 * i
        a1 = accel(k, c)
        a2 = accel(k + 1, c + h / 2 * v)
        a3 = accel(k + 1, c + h / 2 * v + h**2 / 4 * a1)
        a4 = accel(k + 2, c + h * v + h**2 / 2 * a2)
        c = c + h * v + h**2 / 6 * (a1 + a2 + a3)
        v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        path.append(c.copy())
    tau = np.arange(n + 1) * h
    spline = make_interp_spline(tau, np.array(path), k=5)
    return Stance(design.pre_ic_s, design.pre_ic_s + T, mass_kg, spline)


@dataclass(frozen=True)
class Targets:
    """The designed COM and foot paths (functions of absolute time) and the sole."""

    design: Design
    stance: Stance
    sole: Sole
    foot_yaw_rad: float
    approach: Quintic
    settle: Quintic
    swing: Quintic | None

    def com(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = self.stance
        if t <= s.ic_s:
            c, v, _ = s.com(s.ic_s)
            tau = t - s.ic_s
            return c + v * tau + 0.5 * G * tau**2, v + G * tau, G.copy()
        if t <= s.takeoff_s:
            return s.com(t)
        c, v, _ = s.com(s.takeoff_s)
        dt = t - s.takeoff_s
        return c + v * dt + 0.5 * G * dt**2, v + G * dt, G.copy()

    def foot(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mid-sole point of the injured foot: position, velocity, acceleration (world)."""
        s = self.stance
        if t < s.ic_s:
            c, v, a = self.com(t)
            d, dd, ddd = self.approach(t)
            return c + d, v + dd, a + ddd
        if t <= s.takeoff_s or self.swing is None:
            return self.settle(t)
        c, v, a = self.com(t)
        d, dd, ddd = self.swing(t)
        return c + d, v + dd, a + ddd


def design_targets(design: Design, body: TruthBody) -> Targets:
    """COM and foot paths of the design (see the module docstring)."""
    mass_kg = body.mass_kg
    mirror = _mirror(design)
    yaw = np.deg2rad(design.foot_yaw_deg) * mirror
    sole = design_sole(design, body, yaw)
    lateral = -1.0 if design.injured_side == "right" else 1.0  # world y of "toward the side"
    v_c = np.array(design.com_velocity_ic_m_s) * [1.0, mirror, 1.0]
    v_f = np.array(design.foot_velocity_ic_m_s) * [1.0, mirror, 1.0]
    rest = sole.centre
    foot_ic = rest - 0.5 * v_f * design.settle_s
    com_ic = foot_ic + np.array(
        [-design.foot_ahead_m, -lateral * design.foot_lateral_m, design.com_height_ic_m]
    )
    stance = design_stance(design, mass_kg, sole, com_ic, v_c)
    t_ic = design.pre_ic_s
    settle = Quintic.between(t_ic, design.settle_s, (foot_ic, v_f, np.zeros(3)),
                             (rest, np.zeros(3), np.zeros(3)))  # fmt: skip
    d_ic, dd_ic, ddd_ic = foot_ic - com_ic, v_f - v_c, -G
    # The foot's horizontal velocity relative to the COM at the start of the record is
    # -foot_swing_reversal times its value at IC (the swing leg reaching forward before it
    # retracts); the horizontal path between moves it by the mean of the two velocities
    # times the approach; vertically it starts at the design's offset (coming down).
    offset = np.array(design.foot_start_offset_m) * [1.0, lateral, 1.0]
    horizontal = np.array([1.0, 1.0, 0.0])
    dd_0 = -design.foot_swing_reversal * dd_ic * horizontal
    d_0 = d_ic - 0.5 * (dd_0 + dd_ic) * t_ic * horizontal + offset
    approach = Quintic.between(0.0, t_ic, (d_0, dd_0, np.zeros(3)),
                               (d_ic, dd_ic, ddd_ic))  # fmt: skip
    c_to, v_to, _ = stance.com(stance.takeoff_s)
    d_to, dd_to = rest - c_to, -v_to
    # After take-off the foot is picked up: its horizontal velocity relative to the COM goes
    # to -foot_swing_reversal times its take-off value, and it rises by foot_lift_m.
    dd_end = -design.foot_swing_reversal * dd_to * horizontal
    end = d_to + 0.5 * (dd_to + dd_end) * design.post_to_s * horizontal
    end = end + np.array([0.0, 0.0, design.foot_lift_m])
    swing = Quintic.between(stance.takeoff_s, design.post_to_s, (d_to, dd_to, -G),
                            (end, dd_end, np.zeros(3)))  # fmt: skip
    return Targets(design, stance, sole, yaw, approach, settle, swing)


@dataclass(frozen=True)
class Motion:
    """The solved motion on the output grid: ``time_s`` (N,), ``q``, ``v``, ``a`` (N, n) in
    :data:`cv.COORDINATES` order; the designed COP ``cop_m`` (N, 3) and free moment
    ``free_moment_Nm`` (N,) the balance feedback chose; the largest constraint errors."""

    time_s: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    cop_m: np.ndarray
    free_moment_Nm: np.ndarray
    ic_s: float
    takeoff_s: float
    constraint_error: dict


class _Solver:
    """Evaluates the accelerations of the twelve solved coordinates (see the module doc)."""

    def __init__(self, design: Design, body: TruthBody, targets: Targets, t_end: float):
        self.design, self.body, self.targets = design, body, targets
        self.model = body.model
        self.data = self.model.createData()
        self.side = design.injured_side
        names = list(cv.COORDINATES)
        solved = solved_coordinates(self.side)
        self.u_named = np.array([names.index(c) for c in solved])
        self.pin_idx = np.asarray(body.cmap.pinocchio)
        self.u_pin = self.pin_idx[self.u_named]
        self.profiles = designed_profiles(design)
        # Designed coordinates on the half-step grid (every Runge-Kutta stage time is on it).
        self.grid_dt = STEP_S / 2
        n = int(round(t_end / self.grid_dt)) + 3
        tau = np.arange(n) * self.grid_dt - design.pre_ic_s
        self.design_q = np.zeros((n, len(names)))
        self.design_v = np.zeros_like(self.design_q)
        self.design_a = np.zeros_like(self.design_q)
        for name, prof in self.profiles.items():
            k = names.index(name)
            self.design_q[:, k], self.design_v[:, k], self.design_a[:, k] = prof(tau)
        self.nominal_root = (
            np.stack([self.design_q[:, names.index(c)] for c in ROOT[3:]], axis=1),
            np.stack([self.design_v[:, names.index(c)] for c in ROOT[3:]], axis=1),
        )
        self.sole = body.sole_frame[self.side]
        self.rot_des = cv.elementary_rotation("z", targets.foot_yaw_rad)
        self.mass = body.mass_kg
        height = design.height_m
        self.inertia = self.mass * (0.3 * height / 1.8) ** 2
        w = 2 * np.pi * design.balance_hz
        self.kp_bal, self.kd_bal = w**2, 2 * design.balance_damping * w
        self.knee_index = names.index(f"{self.side}_knee_flexion")
        self.nominal_cop = Profile.from_spec(design.cop_fraction)
        self.nominal_cop_lateral = Profile.from_spec(design.cop_lateral_fraction)

    def _grid(self, t: float) -> int:
        k = t / self.grid_dt
        i = int(round(k))
        if abs(k - i) > 1e-6:
            raise ValueError(f"time {t} is not on the integration grid")
        return i

    def full_state(self, t: float, qu: np.ndarray, vu: np.ndarray):
        i = self._grid(t)
        q, v, a = self.design_q[i].copy(), self.design_v[i].copy(), self.design_a[i].copy()
        q[self.u_named], v[self.u_named] = qu, vu
        a[self.u_named] = 0.0
        return q, v, a, i

    def cop_and_free_moment(self, t, i, q, v, force, com):
        """The COP (3,) on the ground and the free moment (N m) the balance feedback sets."""
        tau = t - self.design.pre_ic_s
        sole = self.targets.sole
        frac = float(self.nominal_cop(tau)[0][()])
        lat = float(self.nominal_cop_lateral(tau)[0][()])
        nominal_cop = sole.point(frac, lat)
        fz = force[2]
        root, rate = q[[3, 4, 5]], v[[3, 4, 5]]
        err = root - self.nominal_root[0][i]
        derr = rate - self.nominal_root[1][i]
        # Corrective moment (world): pitch (tilt) about the heading's y, roll (list) about x.
        rz = cv.elementary_rotation("z", root[0])
        tilt_axis, list_axis = rz[:, 1], rz[:, 0]
        m_corr = -self.inertia * (
            (self.kp_bal * err[1] + self.kd_bal * derr[1]) * tilt_axis
            + (self.kp_bal * err[2] + self.kd_bal * derr[2]) * list_axis
        )
        free = -self.inertia * 0.3 * self.kd_bal * derr[0]
        if fz <= 1e-9:
            return sole.clip(nominal_cop, COP_MARGIN_FRACTION), 0.0
        # A COP shift d under the vertical force adds the moment d x (0, 0, Fz); below one
        # body weight the shift is that of one body weight, so that the COP does not run to
        # the sole's edge as the load fades at IC and take-off.
        weight = self.mass * -G[2]
        f_ref = max(fz, weight)
        # The feedback takes hold over the first FEEDBACK_ENGAGE_S of the stance (a smooth
        # step), so that the COP starts on its nominal path and does not sweep the sole within
        # a few milliseconds of IC, however fast the load rises.
        engage = float(smooth_step(np.array(tau / FEEDBACK_ENGAGE_S))[0])
        shift = np.array([-m_corr[1] / f_ref, m_corr[0] / f_ref, 0.0])
        target = sole.clip(nominal_cop + shift, COP_MARGIN_FRACTION)
        cop = sole.clip(nominal_cop, COP_MARGIN_FRACTION)
        cop = cop + engage * (target - cop)
        free = engage * float(np.clip(free, -FREE_MOMENT_PER_FZ_M * fz, FREE_MOMENT_PER_FZ_M * fz))
        return cop, free

    def accelerations(self, t, qu, vu, h_target):
        """Solved accelerations (12,), the rate of the target angular momentum (3,), the COP
        and free moment, and the constraint errors at state (qu, vu)."""
        m, d = self.model, self.data
        q_named, v_named, a_named, i = self.full_state(t, qu, vu)
        q = np.empty(m.nq)
        v = np.empty(m.nv)
        a0 = np.empty(m.nv)
        q[self.pin_idx], v[self.pin_idx], a0[self.pin_idx] = q_named, v_named, a_named
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacement(m, d, self.sole)
        j_sole = pin.getFrameJacobian(m, d, self.sole, pin.LOCAL_WORLD_ALIGNED)
        j_com = pin.jacobianCenterOfMass(m, d, q, False)
        pin.ccrba(m, d, q, v)
        ag = d.Ag[3:6]
        h = d.hg.angular.copy()
        pin.forwardKinematics(m, d, q, v, a0)
        pin.updateFramePlacement(m, d, self.sole)
        acc0 = pin.getFrameClassicalAcceleration(m, d, self.sole, pin.LOCAL_WORLD_ALIGNED)
        vel = pin.getFrameVelocity(m, d, self.sole, pin.LOCAL_WORLD_ALIGNED)
        placement = d.oMf[self.sole]
        pin.centerOfMass(m, d, q, v, a0)
        com, vcom, acom0 = d.com[0].copy(), d.vcom[0].copy(), d.acom[0].copy()
        pin.computeCentroidalMomentumTimeVariation(m, d, q, v, a0)
        dh0 = d.dhg.angular.copy()

        c_des, vc_des, ac_des = self.targets.com(t)
        p_des, vp_des, ap_des = self.targets.foot(t)
        force = self.targets.stance.grf(t)
        cop, free = self.cop_and_free_moment(t, i, q_named, v_named, force, com)
        dh_target = np.cross(cop - com, force) + np.array([0.0, 0.0, free])

        kp, kd = KP_CONSTRAINT, KD_CONSTRAINT
        a_com = ac_des + kd * (vc_des - vcom) + kp * (c_des - com)
        a_lin = ap_des + kd * (vp_des - vel.linear) + kp * (p_des - placement.translation)
        rot_err = pin.log3(placement.rotation @ self.rot_des.T)
        a_ang = -kd * vel.angular - kp * rot_err
        dh = dh_target + kd * (h_target - h)
        rows = np.vstack([j_sole[:, self.u_pin], j_com[:, self.u_pin], ag[:, self.u_pin]])
        rhs = np.concatenate([a_lin - acc0.linear, a_ang - acc0.angular, a_com - acom0,
                              dh - dh0])  # fmt: skip
        knee = q_named[self.knee_index]
        if not np.isfinite(rhs).all() or not MIN_KNEE_FLEXION_RAD < knee < np.pi - 0.2:
            knee = np.rad2deg(q_named[list(cv.COORDINATES).index(f"{self.side}_knee_flexion")])
            raise FloatingPointError(
                f"design {self.design.name!r}: the motion diverged at {t:.4f} s (knee flexion "
                f"{knee:.1f} deg): the designed paths are out of the leg's reach"
            )
        au = np.linalg.solve(rows, rhs)
        errors = {
            "foot_position_m": float(np.linalg.norm(p_des - placement.translation)),
            "foot_rotation_rad": float(np.linalg.norm(rot_err)),
            "com_m": float(np.linalg.norm(c_des - com)),
            "angular_momentum_kg_m2_s": float(np.linalg.norm(h_target - h)),
            "condition": float(np.linalg.cond(rows)) if self._grid(t) % 8 == 0 else 0.0,
        }
        if errors["condition"] > MAX_CONDITION:
            knee = np.rad2deg(q_named[list(cv.COORDINATES).index(f"{self.side}_knee_flexion")])
            raise ValueError(
                f"design {self.design.name!r}: the injured leg reaches a singular posture at "
                f"{t:.3f} s (knee flexion {knee:.1f} deg, condition {errors['condition']:.0f}); "
                "the designed COM is out of the leg's reach"
            )
        return au, dh_target, cop, free, errors

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Solved coordinates and rates at t = 0 on the constraints, the pelvis orientation and
        its rate at their nominal values (Newton's method, then a linear solve)."""
        m, d = self.model, self.data
        t = 0.0
        c_des, vc_des, _ = self.targets.com(t)
        p_des, vp_des, _ = self.targets.foot(t)
        for knee_guess in (30.0, 60.0, 90.0, 15.0):
            qu = np.zeros(12)
            qu[3:6] = self.nominal_root[0][0]
            qu[0:3] = c_des - np.array([0.0, 0.0, 0.1])
            qu[9] = np.deg2rad(knee_guess)
            qu[6] = np.deg2rad(knee_guess / 2)
            qu[10] = np.deg2rad(knee_guess / 3)
            for _ in range(100):
                q_named, _, _, _ = self.full_state(t, qu, np.zeros(12))
                q = np.empty(m.nq)
                q[self.pin_idx] = q_named
                pin.computeJointJacobians(m, d, q)
                pin.updateFramePlacement(m, d, self.sole)
                j_sole = pin.getFrameJacobian(m, d, self.sole, pin.LOCAL_WORLD_ALIGNED)
                j_com = pin.jacobianCenterOfMass(m, d, q, False)
                placement = d.oMf[self.sole]
                res = np.concatenate([
                    p_des - placement.translation,
                    -pin.log3(placement.rotation @ self.rot_des.T),
                    c_des - d.com[0],
                    self.nominal_root[0][0] - qu[3:6],
                ])  # fmt: skip
                rows = np.vstack([j_sole[:, self.u_pin], j_com[:, self.u_pin], np.eye(12)[3:6]])
                step = np.linalg.lstsq(rows, res, rcond=None)[0]
                qu = qu + np.clip(step, -0.2, 0.2)
                if np.linalg.norm(step) < 1e-13:
                    break
            if np.linalg.norm(res) < 1e-9 and MIN_KNEE_FLEXION_RAD < qu[9] < np.pi - 0.2:
                break
        else:
            raise ValueError(
                f"design {self.design.name!r}: no posture with a flexed knee puts the foot and "
                "the COM where the design wants them at the start of the record"
            )
        q_named, _, _, _ = self.full_state(t, qu, np.zeros(12))
        vd = self.design_v[0]
        q = np.empty(m.nq)
        q[self.pin_idx] = q_named
        pin.computeJointJacobians(m, d, q)
        j_sole = pin.getFrameJacobian(m, d, self.sole, pin.LOCAL_WORLD_ALIGNED)
        j_com = pin.jacobianCenterOfMass(m, d, q, False)
        v_design = np.zeros(m.nv)
        v_design[self.pin_idx] = np.where(np.isin(np.arange(len(vd)), self.u_named), 0.0, vd)
        rows = np.vstack([j_sole[:, self.u_pin], j_com[:, self.u_pin], np.eye(12)[3:6]])
        rhs = np.concatenate([
            vp_des - j_sole[:3] @ v_design,
            -j_sole[3:] @ v_design,
            vc_des - j_com @ v_design,
            self.nominal_root[1][0],
        ])  # fmt: skip
        vu = np.linalg.solve(rows, rhs)
        return qu, vu

    def angular_momentum(self, t, qu, vu) -> np.ndarray:
        q_named, v_named, _, _ = self.full_state(t, qu, vu)
        q = np.empty(self.model.nq)
        v = np.empty(self.model.nv)
        q[self.pin_idx], v[self.pin_idx] = q_named, v_named
        pin.ccrba(self.model, self.data, q, v)
        return self.data.hg.angular.copy()


def solve_motion(design: Design, body: TruthBody) -> Motion:
    """Integrate the design's motion (see the module docstring)."""
    targets = design_targets(design, body)
    t_end = design.pre_ic_s + design.stance_s + design.post_to_s
    solver = _Solver(design, body, targets, t_end)
    qu, vu = solver.initial_state()
    h = solver.angular_momentum(0.0, qu, vu)
    n_steps = int(round(t_end / STEP_S))
    every = int(round(OUTPUT_STEP_S / STEP_S))
    n_out = n_steps // every + 1
    names = cv.COORDINATES
    out_q = np.zeros((n_out, len(names)))
    out_v, out_a = np.zeros_like(out_q), np.zeros_like(out_q)
    cops, frees = np.zeros((n_out, 3)), np.zeros(n_out)
    worst: dict[str, float] = {}

    def rhs(t, x):
        au, dh, cop, free, err = solver.accelerations(t, x[:12], x[12:24], x[24:27])
        return np.concatenate([x[12:24], au, dh]), cop, free, err

    x = np.concatenate([qu, vu, h])
    for k in range(n_steps + 1):
        t = k * STEP_S
        k1, cop, free, err = rhs(t, x)
        for key, value in err.items():
            worst[key] = max(worst.get(key, 0.0), value)
        if k % every == 0:
            j = k // every
            q_named, v_named, a_named, _ = solver.full_state(t, x[:12], x[12:24])
            a_named[solver.u_named] = k1[12:24]
            out_q[j], out_v[j], out_a[j] = q_named, v_named, a_named
            cops[j], frees[j] = cop, free
        if k == n_steps:
            break
        h2 = STEP_S / 2
        k2 = rhs(t + h2, x + h2 * k1)[0]
        k3 = rhs(t + h2, x + h2 * k2)[0]
        k4 = rhs(t + STEP_S, x + STEP_S * k3)[0]
        x = x + STEP_S / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    time = np.arange(n_out) * OUTPUT_STEP_S
    return Motion(time, out_q, out_v, out_a, cops, frees, design.pre_ic_s,
                  design.pre_ic_s + design.stance_s, worst)  # fmt: skip
