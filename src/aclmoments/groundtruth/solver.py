"""Solving a ground-truth motion: the constraint equations and their integration.

:class:`Solver` evaluates, at a state of the solved coordinates, the accelerations that keep
every solved foot on its designed pose, the COM on its designed path and the angular momentum
on its designed rate (the equations of :mod:`.motion`), and :func:`solve_motion` integrates
them (classical Runge-Kutta at :data:`.stance.STEP_S`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import conventions as cv
from .body import TruthBody
from .design import Design
from .feet import COP_MARGIN_FRACTION
from .motion import ROOT, Motion, Targets, design_solved_coordinates, design_targets
from .motion import designed_profiles as _designed_profiles
from .stance import STEP_S, designed_feet

G = cv.GRAVITY_M_S2
#: Output samples every :data:`OUTPUT_STEP_S` (s).
OUTPUT_STEP_S = 0.001
#: Baumgarte gains of the constraint stabilisation (1/s^2 and 1/s).
KP_CONSTRAINT = 400.0**2
KD_CONSTRAINT = 2 * 400.0
#: A solved knee must stay this flexed (rad): a straight knee is a singular posture.
MIN_KNEE_FLEXION_RAD = np.deg2rad(5.0)
#: Largest condition number of the constraint equations before the design is refused.
MAX_CONDITION = 1e4
#: Largest free moment per newton of vertical force (m).
FREE_MOMENT_PER_FZ_M = 0.004


class Solver:
    """Evaluates the accelerations of the solved coordinates (see :mod:`.motion`)."""

    def __init__(self, design: Design, body: TruthBody, targets: Targets, t_end: float):
        self.design, self.body, self.targets = design, body, targets
        self.model = body.model
        self.data = self.model.createData()
        self.side = design.injured_side
        names = list(cv.COORDINATES)
        solved = design_solved_coordinates(design)
        self.n_unknowns = len(solved)
        self.u_named = np.array([names.index(c) for c in solved])
        self.pin_idx = np.asarray(body.cmap.pinocchio)
        self.u_pin = self.pin_idx[self.u_named]
        self.profiles = _designed_profiles(design)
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
        self.contacts = [p.contact for p in targets.paths]
        self.frames = [body.sole_frame[c.side] for c in self.contacts]
        self.knees = [names.index(f"{c.side}_knee_flexion") for c in self.contacts]
        self.mass = body.mass_kg
        height = design.height_m
        self.inertia = self.mass * (0.3 * height / 1.8) ** 2
        w = 2 * np.pi * design.balance_hz
        self.kp_bal, self.kd_bal = w**2, 2 * design.balance_damping * w
        grid = len(self.contacts) > 1 or targets.stance.hold is not None
        self.feet_grid = self._feet_grid(tau) if grid else None

    def _feet_grid(self, tau: np.ndarray) -> list[dict]:
        """Each foot's designed vertical force, nominal COP, extra horizontal ratios and
        feedback engagement on the half-step grid (two solved feet, or a COM hold)."""
        out = designed_feet(self.targets.stance, tau)
        for grid, contact in zip(out, self.contacts, strict=True):
            grid["engage"] = contact.engages(tau)
        return out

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

    def _pinocchio(self, q_named, v_named=None, a_named=None):
        m = self.model
        out = []
        for x, size in ((q_named, m.nq), (v_named, m.nv), (a_named, m.nv)):
            if x is None:
                break
            y = np.empty(size)
            y[self.pin_idx] = x
            out.append(y)
        return out

    def cops_and_free_moments(self, t, i, q, v, forces):
        """Each solved foot's COP (3,) on the ground and free moment (N m) as the balance
        feedback sets them, given the feet's ``forces``."""
        tau = t - self.design.pre_ic_s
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
        free_cmd = -self.inertia * 0.3 * self.kd_bal * derr[0]
        # A COP shift d under the vertical force adds the moment d x (0, 0, Fz); below one
        # body weight the shift is that of one body weight, so that the COP does not run to
        # the sole's edge as the load fades at IC and take-off.
        fz_total = sum(f[2] for f in forces)
        weight = self.mass * -G[2]
        f_ref = max(fz_total, weight)
        shift = np.array([-m_corr[1] / f_ref, m_corr[0] / f_ref, 0.0])
        out = []
        for k, (contact, force) in enumerate(zip(self.contacts, forces, strict=True)):
            grid = None if self.feet_grid is None else self.feet_grid[k]
            nominal = contact.nominal_cop(tau) if grid is None else grid["cop"][i]
            fz = force[2]
            if fz <= 1e-9:
                out.append((contact.base_cop(nominal), 0.0))
                continue
            # The feedback takes hold over the first FEEDBACK_ENGAGE_S after the foot is
            # down and flat (a smooth step), so that the COP starts on its nominal path and
            # does not sweep the sole within a few milliseconds of IC, however fast the load
            # rises; a pitched foot's COP stays on the edge that bears the load.
            engage = contact.engage(tau) if grid is None else grid["engage"][i]
            target = contact.sole.clip(nominal + shift, COP_MARGIN_FRACTION)
            cop = contact.base_cop(nominal)
            cop = cop + engage * (target - cop)
            share = free_cmd if len(forces) == 1 else free_cmd * (fz / fz_total)
            limit = FREE_MOMENT_PER_FZ_M * fz
            out.append((cop, engage * float(np.clip(share, -limit, limit))))
        return out

    def _kinematics(self, q, v, a0):
        """Jacobians, drifts, poses and velocities of the solved feet's mid-sole frames,
        the COM's and the centroidal momentum's, at ``q, v`` with accelerations ``a0``."""
        m, d = self.model, self.data
        pin.computeJointJacobians(m, d, q)
        jacs = []
        for frame in self.frames:
            pin.updateFramePlacement(m, d, frame)
            jacs.append(pin.getFrameJacobian(m, d, frame, pin.LOCAL_WORLD_ALIGNED))
        j_com = pin.jacobianCenterOfMass(m, d, q, False)
        pin.ccrba(m, d, q, v)
        ag = d.Ag[3:6].copy()
        h = d.hg.angular.copy()
        pin.forwardKinematics(m, d, q, v, a0)
        feet = []
        for frame in self.frames:
            pin.updateFramePlacement(m, d, frame)
            acc0 = pin.getFrameClassicalAcceleration(m, d, frame, pin.LOCAL_WORLD_ALIGNED)
            vel = pin.getFrameVelocity(m, d, frame, pin.LOCAL_WORLD_ALIGNED)
            placement = d.oMf[frame]
            feet.append((acc0, vel, placement.translation.copy(), placement.rotation.copy()))
        pin.centerOfMass(m, d, q, v, a0)
        com, vcom, acom0 = d.com[0].copy(), d.vcom[0].copy(), d.acom[0].copy()
        pin.computeCentroidalMomentumTimeVariation(m, d, q, v, a0)
        dh0 = d.dhg.angular.copy()
        return jacs, feet, j_com, ag, h, (com, vcom, acom0), dh0

    def _check_knees(self, t, q_named, condition=None):
        for knee in self.knees:
            angle = q_named[knee]
            if condition is None and not MIN_KNEE_FLEXION_RAD < angle < np.pi - 0.2:
                raise FloatingPointError(
                    f"design {self.design.name!r}: the motion diverged at {t:.4f} s "
                    f"({cv.COORDINATES[knee]} {np.rad2deg(angle):.1f} deg): the designed "
                    "paths are out of the leg's reach"
                )
        if condition is not None and condition > MAX_CONDITION:
            flexion = ", ".join(f"{np.rad2deg(q_named[k]):.1f}" for k in self.knees)
            raise ValueError(
                f"design {self.design.name!r}: a solved leg reaches a singular posture at "
                f"{t:.3f} s (knee flexion {flexion} deg, condition {condition:.0f}); the "
                "designed COM is out of the leg's reach"
            )

    def accelerations(self, t, qu, vu, h_target):
        """Solved accelerations, the rate of the target angular momentum (3,), each foot's
        (force, COP, free moment) and the constraint errors at state (qu, vu)."""
        q_named, v_named, a_named, i = self.full_state(t, qu, vu)
        q, v, a0 = self._pinocchio(q_named, v_named, a_named)
        jacs, feet, j_com, ag, h, (com, vcom, acom0), dh0 = self._kinematics(q, v, a0)
        c_des, vc_des, ac_des = self.targets.com(t)
        stance = self.targets.stance
        if len(self.contacts) == 1:
            forces = [stance.grf(t)]
        else:
            designed = [(g["fz"][i], g["cop"][i], g["ratio"][i]) for g in self.feet_grid]
            forces = stance.split(t, designed)
        cops = self.cops_and_free_moments(t, i, q_named, v_named, forces)
        (cop, free), force = cops[0], forces[0]
        dh_target = cv.cross(cop - com, force) + np.array([0.0, 0.0, free])
        for (cop, free), force in zip(cops[1:], forces[1:], strict=True):
            dh_target = dh_target + cv.cross(cop - com, force) + np.array([0.0, 0.0, free])
        kp, kd = KP_CONSTRAINT, KD_CONSTRAINT
        a_com = ac_des + kd * (vc_des - vcom) + kp * (c_des - com)
        rhs, errors = [], {"foot_position_m": 0.0, "foot_rotation_rad": 0.0}
        for k, (acc0, vel, position, rotation) in enumerate(feet):
            p_des, vp_des, ap_des, rot_des, w_des, dw_des = self.targets.foot_pose(k, t)
            a_lin = ap_des + kd * (vp_des - vel.linear) + kp * (p_des - position)
            rot_err = pin.log3(rotation @ rot_des.T)
            if self.contacts[k].pitched:
                a_ang = dw_des + kd * (w_des - vel.angular) - kp * rot_err
            else:
                a_ang = -kd * vel.angular - kp * rot_err
            rhs += [a_lin - acc0.linear, a_ang - acc0.angular]
            errors["foot_position_m"] = max(errors["foot_position_m"],
                                            float(np.linalg.norm(p_des - position)))  # fmt: skip
            errors["foot_rotation_rad"] = max(errors["foot_rotation_rad"],
                                              float(np.linalg.norm(rot_err)))  # fmt: skip
        dh = dh_target + kd * (h_target - h)
        rows = np.vstack([*(j[:, self.u_pin] for j in jacs), j_com[:, self.u_pin],
                          ag[:, self.u_pin]])  # fmt: skip
        rhs = np.concatenate([*rhs, a_com - acom0, dh - dh0])
        if not np.isfinite(rhs).all():
            raise FloatingPointError(f"design {self.design.name!r}: the motion diverged at {t} s")
        self._check_knees(t, q_named)
        au = np.linalg.solve(rows, rhs)
        errors["com_m"] = float(np.linalg.norm(c_des - com))
        errors["angular_momentum_kg_m2_s"] = float(np.linalg.norm(h_target - h))
        errors["condition"] = float(np.linalg.cond(rows)) if self._grid(t) % 8 == 0 else 0.0
        self._check_knees(t, q_named, errors["condition"])
        loads = [(f, c, m) for f, (c, m) in zip(forces, cops, strict=True)]
        return au, dh_target, loads, errors

    def _guess(self, knee_deg: float, c_des: np.ndarray) -> np.ndarray:
        qu = np.zeros(self.n_unknowns)
        qu[3:6] = self.nominal_root[0][0]
        qu[0:3] = c_des - np.array([0.0, 0.0, 0.1])
        for leg in range(len(self.frames)):
            base = 6 + 6 * leg
            qu[base + 3] = np.deg2rad(knee_deg)
            qu[base] = np.deg2rad(knee_deg / 2)
            qu[base + 4] = np.deg2rad(knee_deg / 3)
        return qu

    def _posture(self, c_des, poses) -> np.ndarray:
        """Solved coordinates at t = 0 on the position constraints (Newton's method)."""
        m, d = self.model, self.data
        eye = np.eye(self.n_unknowns)[3:6]
        for knee_guess in (30.0, 60.0, 90.0, 15.0):
            qu = self._guess(knee_guess, c_des)
            for _ in range(100):
                q_named, _, _, _ = self.full_state(0.0, qu, np.zeros(self.n_unknowns))
                (q,) = self._pinocchio(q_named)
                pin.computeJointJacobians(m, d, q)
                res, rows = [], []
                for frame, pose in zip(self.frames, poses, strict=True):
                    pin.updateFramePlacement(m, d, frame)
                    rows.append(pin.getFrameJacobian(m, d, frame, pin.LOCAL_WORLD_ALIGNED))
                    placement = d.oMf[frame]
                    res += [pose[0] - placement.translation,
                            -pin.log3(placement.rotation @ pose[3].T)]  # fmt: skip
                j_com = pin.jacobianCenterOfMass(m, d, q, False)
                res = np.concatenate([*res, c_des - d.com[0], self.nominal_root[0][0] - qu[3:6]])
                rows = np.vstack([*(j[:, self.u_pin] for j in rows), j_com[:, self.u_pin], eye])
                step = np.linalg.lstsq(rows, res, rcond=None)[0]
                qu = qu + np.clip(step, -0.2, 0.2)
                if np.linalg.norm(step) < 1e-13:
                    break
            knees = qu[[6 + 6 * leg + 3 for leg in range(len(self.frames))]]
            if np.linalg.norm(res) < 1e-9 and np.all(
                (MIN_KNEE_FLEXION_RAD < knees) & (knees < np.pi - 0.2)
            ):
                return qu
        raise ValueError(
            f"design {self.design.name!r}: no posture with flexed knees puts the feet and "
            "the COM where the design wants them at the start of the record"
        )

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Solved coordinates and rates at t = 0 on the constraints, the pelvis orientation and
        its rate at their nominal values (Newton's method, then a linear solve)."""
        m, d = self.model, self.data
        c_des, vc_des, _ = self.targets.com(0.0)
        poses = [self.targets.foot_pose(k, 0.0) for k in range(len(self.frames))]
        qu = self._posture(c_des, poses)
        q_named, _, _, _ = self.full_state(0.0, qu, np.zeros(self.n_unknowns))
        vd = self.design_v[0]
        (q,) = self._pinocchio(q_named)
        pin.computeJointJacobians(m, d, q)
        jacs = [pin.getFrameJacobian(m, d, f, pin.LOCAL_WORLD_ALIGNED) for f in self.frames]
        j_com = pin.jacobianCenterOfMass(m, d, q, False)
        v_design = np.zeros(m.nv)
        v_design[self.pin_idx] = np.where(np.isin(np.arange(len(vd)), self.u_named), 0.0, vd)
        rows = np.vstack([*(j[:, self.u_pin] for j in jacs), j_com[:, self.u_pin],
                          np.eye(self.n_unknowns)[3:6]])  # fmt: skip
        rhs = []
        for k, (j_sole, pose) in enumerate(zip(jacs, poses, strict=True)):
            rhs.append(pose[1] - j_sole[:3] @ v_design)
            if self.contacts[k].pitched:
                rhs.append(pose[4] - j_sole[3:] @ v_design)
            else:
                rhs.append(-j_sole[3:] @ v_design)
        rhs = np.concatenate([*rhs, vc_des - j_com @ v_design, self.nominal_root[1][0]])
        vu = np.linalg.solve(rows, rhs)
        return qu, vu

    def angular_momentum(self, t, qu, vu) -> np.ndarray:
        q_named, v_named, _, _ = self.full_state(t, qu, vu)
        q, v = self._pinocchio(q_named, v_named)
        pin.ccrba(self.model, self.data, q, v)
        return self.data.hg.angular.copy()


def solve_motion(design: Design, body: TruthBody) -> Motion:
    """Integrate the design's motion (see the module docstring)."""
    targets = design_targets(design, body)
    t_end = design.record_s
    solver = Solver(design, body, targets, t_end)
    qu, vu = solver.initial_state()
    h = solver.angular_momentum(0.0, qu, vu)
    n_steps = int(round(t_end / STEP_S))
    every = int(round(OUTPUT_STEP_S / STEP_S))
    n_out = n_steps // every + 1
    names = cv.COORDINATES
    nu = solver.n_unknowns
    n_feet = len(targets.paths)
    out_q = np.zeros((n_out, len(names)))
    out_v, out_a = np.zeros_like(out_q), np.zeros_like(out_q)
    forces, cops, frees = (np.zeros((n_feet, n_out, 3)), np.zeros((n_feet, n_out, 3)),
                           np.zeros((n_feet, n_out)))  # fmt: skip
    worst: dict[str, float] = {}

    def rhs(t, x):
        au, dh, loads, err = solver.accelerations(t, x[:nu], x[nu : 2 * nu], x[2 * nu :])
        return np.concatenate([x[nu : 2 * nu], au, dh]), loads, err

    x = np.concatenate([qu, vu, h])
    for k in range(n_steps + 1):
        t = k * STEP_S
        k1, loads, err = rhs(t, x)
        for key, value in err.items():
            worst[key] = max(worst.get(key, 0.0), value)
        if k % every == 0:
            j = k // every
            q_named, v_named, a_named, _ = solver.full_state(t, x[:nu], x[nu : 2 * nu])
            a_named[solver.u_named] = k1[nu : 2 * nu]
            out_q[j], out_v[j], out_a[j] = q_named, v_named, a_named
            for f, (force, cop, free) in enumerate(loads):
                forces[f, j], cops[f, j], frees[f, j] = force, cop, free
        if k == n_steps:
            break
        h2 = STEP_S / 2
        k2 = rhs(t + h2, x + h2 * k1)[0]
        k3 = rhs(t + h2, x + h2 * k2)[0]
        k4 = rhs(t + STEP_S, x + STEP_S * k3)[0]
        x = x + STEP_S / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    time = np.arange(n_out) * OUTPUT_STEP_S
    contacts = {p.contact.side: (p.contact.start_s, p.contact.end_s) for p in targets.paths}
    designed = {p.contact.side: (forces[f], cops[f], frees[f])
                for f, p in enumerate(targets.paths)}  # fmt: skip
    return Motion(time, out_q, out_v, out_a, cops[0], frees[0], design.pre_ic_s,
                  design.pre_ic_s + design.stance_s, worst, contacts, designed)  # fmt: skip
