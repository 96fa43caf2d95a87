"""Inverse dynamics of the whole-body model with the foot loads, in both engines.

Every function takes the motion as ``q, v, a`` (N, n) in the named order of a
:class:`~aclmoments.physics.engines.CoordinateMap` (:data:`aclmoments.conventions.COORDINATES` for
the
body model) and the loads as :class:`~aclmoments.physics.loads.FootLoads` on the same N samples (or
None: no load). A foot's load is applied to the body ``foot_bodies[side]`` at the samples where
``loads.contact[side]`` is True; elsewhere it is ignored (NaN is allowed there).

Generalised forces ``tau`` (N, n), named order, are those the joints must exert for the motion
under gravity and the foot loads: N m for the hinges, N for the slides. For a joint hinge this
is the moment of the proximal segment on the distal one about the hinge's axis, positive when
it acts to increase the coordinate (:mod:`aclmoments.conventions`). For the root (the first six
coordinates) it is the residual: what would have to act on the pelvis from outside for the
motion, the model and the loads to be consistent (:func:`root_residual_wrench`).

The three hinges of one joint share its centre and form a non-orthogonal (Cardan) chain, so
the generalised force of hinge i is the joint moment (a vector, about the joint centre)
dotted with the world direction of hinge i's own axis, not a component in an orthogonal frame.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import mujoco
import numpy as np
import pandas as pd
import pinocchio as pin

from .. import conventions as cv
from .engines import CoordinateMap
from .engines import pinocchio_body_joints as body_joints
from .loads import FootLoads

#: Side -> body carrying that foot's load.
FOOT_BODIES: Mapping[str, str] = MappingProxyType({"left": "left_foot", "right": "right_foot"})

_EZ = np.array([0.0, 0.0, 1.0])


# --------------------------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------------------------


def _states(q, v, a, n_coordinates: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    q, v, a = (np.atleast_2d(np.asarray(x, float)) for x in (q, v, a))
    if not q.shape == v.shape == a.shape or q.shape[1] != n_coordinates:
        raise ValueError(
            f"q, v, a must all be (N, {n_coordinates}); got {q.shape}, {v.shape}, {a.shape}"
        )
    return q, v, a


def _foot_wrenches(
    loads: FootLoads | None, foot_bodies: Mapping[str, str], n: int
) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """(body, force (N, 3), point (N, 3), free moment (N,)) per loaded foot, zero off contact."""
    if loads is None:
        return []
    out = []
    for side, body in foot_bodies.items():
        contact = np.asarray(loads.contact[side], bool)
        if len(contact) != n:
            raise ValueError(f"loads have {len(contact)} samples, the motion {n}")
        force = np.where(contact[:, None], np.asarray(loads.force_N[side], float), 0.0)
        point = np.where(contact[:, None], np.asarray(loads.cop_m[side], float), 0.0)
        free = np.where(contact, np.asarray(loads.free_moment_Nm[side], float), 0.0)
        if not (np.isfinite(force).all() and np.isfinite(point).all() and np.isfinite(free).all()):
            raise ValueError(f"non-finite {side} foot load at samples in contact")
        if contact.any():
            out.append((body, force, point, free))
    return out


# --------------------------------------------------------------------------------------------
# Pinocchio
# --------------------------------------------------------------------------------------------


def _check_chain_placement(
    pm: pin.Model,
    data: pin.Data,
    qk: np.ndarray,
    joint: int,
    rotation: np.ndarray,
    origin: np.ndarray,
) -> None:
    """Raise if a placement taken from ``computeJointJacobian``'s ``data.iMf[0]`` is not the
    joint's world placement by the forward kinematics (a guard on that Pinocchio behaviour).
    Overwrites ``data.oMi``."""
    pin.forwardKinematics(pm, data, qk)
    true = data.oMi[joint]
    if not (
        np.allclose(rotation, true.rotation, rtol=0.0, atol=1e-9)
        and np.allclose(origin, true.translation, rtol=0.0, atol=1e-9)
    ):
        raise RuntimeError(
            f"Pinocchio {pin.__version__}: computeJointJacobian no longer leaves the world "
            f"placement of joint {pm.names[joint]} in data.iMf[0]; the inverse dynamics "
            "need another source of the foot placements"
        )


def pinocchio_inverse_dynamics(
    pm: pin.Model,
    cmap: CoordinateMap,
    body_joint: Mapping[str, int],
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    foot_bodies: Mapping[str, str] = FOOT_BODIES,
    data: pin.Data | None = None,
) -> np.ndarray:
    """Generalised forces (N, n), named order, by Pinocchio's RNEA with the foot loads.

    ``body_joint`` maps body name -> Pinocchio joint index
    (:func:`aclmoments.physics.engines.pinocchio_body_joints`). A foot's load (force F at the
    centre of
    pressure p, free moment T about world z) acts on the foot's joint as the spatial force
    ``f = R^T (F, (p - o) x F + T e_z)`` in the joint's local frame at its origin o (rotation R
    from the world), which is ``oMi.actInv`` of the wrench at the world origin without the
    round trip through the possibly distant world origin. External forces act on the bodies,
    so ``tau = M a + b - sum J^T f``, with J the joint's Jacobian in its local frame.

    Each frame costs one ``rnea`` without external forces and, per loaded foot, one
    ``computeJointJacobian`` (a pass up the foot's chain that also gives the foot's placement);
    the load terms ``J^T f`` of all frames are then array operations. This equals ``rnea`` with
    the wrenches as ``fext`` to round-off (tested) at a fraction of the Python overhead.
    ``data`` (made from ``pm`` if not given) can be passed to reuse one ``pin.Data``.
    """
    q, v, a = _states(q, v, a, len(cmap.names))
    n = len(q)
    qp, vp, ap = cmap.to_pinocchio(q), cmap.to_pinocchio(v), cmap.to_pinocchio(a)
    feet = [(body_joint[body], f, p, t) for body, f, p, t in _foot_wrenches(loads, foot_bodies, n)]
    data = pm.createData() if data is None else data
    rnea, jacobian = pin.rnea, pin.computeJointJacobian
    joints = sorted({joint for joint, *_ in feet})
    # The frames where each foot joint carries a load.
    carries = {j: np.zeros(n, bool) for j in joints}
    for joint, force, _, free in feet:
        carries[joint] |= np.any(force != 0.0, axis=1) | (free != 0.0)
    frames_of = {j: np.flatnonzero(carries[j]) for j in joints}
    # Per foot joint, at its loaded frames: its Jacobian in its own frame and its world rotation
    # and origin. computeJointJacobian composes the joint's placement in the world on its way
    # up the chain (data.iMf[0]); the placement is copied from views of it, checked once per
    # call against the forward kinematics (_check_chain_placement).
    rotation = {j: np.empty((len(frames_of[j]), 3, 3)) for j in joints}
    origin = {j: np.empty((len(frames_of[j]), 3)) for j in joints}
    jac = {j: np.empty((len(frames_of[j]), 6, pm.nv)) for j in joints}
    placement = data.iMf[0]
    rot, pos = placement.rotation, placement.translation
    loaded_at = [[] for _ in range(n)]
    for j in joints:
        for i, k in enumerate(frames_of[j].tolist()):
            loaded_at[k].append((j, i))
    out = np.empty((n, pm.nv))
    for k, (qk, vk, ak, at) in enumerate(zip(qp, vp, ap, loaded_at, strict=True)):
        out[k] = rnea(pm, data, qk, vk, ak)
        for j, i in at:
            jac[j][i] = jacobian(pm, data, qk, j).reshape(6, pm.nv)  # (6,) when nv == 1
            rotation[j][i] = rot
            origin[j][i] = pos
    for j in joints:
        if len(frames_of[j]):
            k = int(frames_of[j][0])
            _check_chain_placement(pm, data, qp[k], j, rotation[j][0], origin[j][0])
    # The loads' share, tau -= J^T f, with f the local wrench at the joint origin,
    # R^T (F, (p - o) x F + T e_z).
    for joint, force, point, free in feet:
        frames = frames_of[joint]
        rot_t = np.swapaxes(rotation[joint], 1, 2)
        f, moment = force[frames], np.cross(point[frames] - origin[joint], force[frames])
        moment[:, 2] += free[frames]
        wrench = np.concatenate(
            [np.einsum("kij,kj->ki", rot_t, f), np.einsum("kij,kj->ki", rot_t, moment)], axis=1
        )
        out[frames] -= np.einsum("kin,ki->kn", jac[joint], wrench)
    return cmap.from_pinocchio(out)


# --------------------------------------------------------------------------------------------
# MuJoCo
# --------------------------------------------------------------------------------------------


def mujoco_inverse_dynamics(
    mj: mujoco.MjModel,
    cmap: CoordinateMap,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    foot_bodies: Mapping[str, str] = FOOT_BODIES,
) -> np.ndarray:
    """Generalised forces (N, n), named order, by MuJoCo's ``mj_inverse`` with the foot loads.

    The loads are put in ``data.xfrc_applied`` of the foot bodies, which acts at the body's
    centre of mass ``xipos``: force F, torque ``(p - xipos) x F + T e_z``. ``mj_inverse`` does
    not subtract them: ``qfrc_inverse`` is the net generalised force the motion needs,
    ``M qacc + qfrc_bias - qfrc_passive - J^T efc_force``, documented (mjdata.h) to equal
    ``qfrc_applied + J^T xfrc_applied + qfrc_actuator``. So the external generalised force
    ``J^T xfrc_applied`` is formed here with ``mj_applyFT`` at ``xipos`` (what MuJoCo's forward
    dynamics does with xfrc_applied) and subtracted: ``tau = qfrc_inverse - J^T xfrc_applied``.
    The analysis model has no contacts, constraints, springs or dampers, so this is the joint
    torque.
    """
    q, v, a = _states(q, v, a, len(cmap.names))
    n = len(q)
    feet = [
        (int(mj.body(body).id), f, p, t) for body, f, p, t in _foot_wrenches(loads, foot_bodies, n)
    ]
    bodies = sorted({body for body, *_ in feet})
    # Each foot's wrench about the world origin, once for all frames: force F and moment
    # p x F + T e_z; about the body's COM c the moment is then (p x F + T e_z) - c x F.
    per_body = {b: (np.zeros((n, 3)), np.zeros((n, 3))) for b in bodies}
    for body, force, point, free in feet:
        per_body[body][0][:] += force
        per_body[body][1][:] += np.cross(point, force) + np.outer(free, _EZ)
    data = mujoco.MjData(mj)
    external = np.zeros(mj.nv)
    out = np.empty((n, len(cmap.names)))
    qpos, qvel, qacc = (cmap.to_mujoco(x) for x in (q, v, a))
    for k in range(n):
        data.qpos[:] = qpos[k]
        data.qvel[:] = qvel[k]
        data.qacc[:] = qacc[k]
        mujoco.mj_inverse(mj, data)
        external[:] = 0.0
        for body in bodies:
            force, moment = per_body[body][0][k], per_body[body][1][k]
            com = data.xipos[body].copy()
            fx, fy, fz = force
            cx, cy, cz = com
            torque = moment - (cy * fz - cz * fy, cz * fx - cx * fz, cx * fy - cy * fx)
            mujoco.mj_applyFT(mj, data, force, torque, com, body, external)
        out[k] = data.qfrc_inverse - external
    return cmap.from_mujoco(out)


def compare_id_engines(
    mj: mujoco.MjModel,
    pm: pin.Model,
    cmap: CoordinateMap,
    body_joint: Mapping[str, int],
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    foot_bodies: Mapping[str, str] = FOOT_BODIES,
) -> dict[str, float | str]:
    """Largest difference between the two engines' generalised forces on the same inputs.

    ``max_abs``: largest absolute difference (N m, or N for the slides) and the coordinate
    ``worst_coordinate`` where it occurs; ``max_tau``: the largest |tau| of either engine;
    ``max_rel = max_abs / max_tau``.
    """
    tau_mj = mujoco_inverse_dynamics(mj, cmap, q, v, a, loads, foot_bodies)
    tau_pin = pinocchio_inverse_dynamics(pm, cmap, body_joint, q, v, a, loads, foot_bodies)
    return engine_difference(tau_mj, tau_pin, cmap.names)


def engine_difference(
    tau_a: np.ndarray, tau_b: np.ndarray, names: tuple[str, ...]
) -> dict[str, float | str]:
    """Largest difference of two (N, n) generalised-force arrays (see compare_id_engines)."""
    diff = np.abs(tau_a - tau_b)
    worst = np.unravel_index(int(np.argmax(diff)), diff.shape)
    scale = max(float(np.abs(tau_a).max()), float(np.abs(tau_b).max()), 1e-300)
    return {
        "max_abs": float(diff[worst]),
        "max_tau": scale,
        "max_rel": float(diff[worst]) / scale,
        "worst_coordinate": names[worst[1]],
    }


# --------------------------------------------------------------------------------------------
# Root residual
# --------------------------------------------------------------------------------------------


def root_hinge_axes(root_angles_rad: np.ndarray) -> np.ndarray:
    """World directions (..., 3, 3) of the root hinges (rows: rotation, tilt, list).

    With ``R = Rz(rotation) Ry(tilt) Rx(list)`` the axes are ``e_z``, ``Rz e_y`` and
    ``Rz Ry e_x``.
    """
    angles = np.asarray(root_angles_rad, float)
    rz = cv.elementary_rotation("z", angles[..., 0])
    ry = cv.elementary_rotation("y", angles[..., 1])
    u1 = np.broadcast_to(_EZ, angles.shape[:-1] + (3,))
    u2 = rz[..., :, 1]
    u3 = (rz @ ry)[..., :, 0]
    return np.stack([u1, u2, u3], axis=-2)


def root_residual_wrench(
    q: np.ndarray, tau: np.ndarray, names: tuple[str, ...] = cv.COORDINATES
) -> tuple[np.ndarray, np.ndarray]:
    """Residual force (N, 3) N and moment (N, 3) N m about the pelvis origin, world frame.

    The wrench that would have to act on the pelvis from outside for the motion to be
    consistent with the model and the loads, from the root generalised forces of ``tau``:
    the three slides lie along the world axes, so their generalised forces are the force;
    the three root hinges pass through the pelvis origin, so the generalised force of hinge i
    is the moment dotted with its world axis (:func:`root_hinge_axes`), a 3 x 3 system
    (singular at pelvis tilt +-90 degrees).
    """
    q, tau = np.atleast_2d(np.asarray(q, float)), np.atleast_2d(np.asarray(tau, float))
    slides = [names.index(c) for c in cv.ROOT_TRANSLATIONS]
    hinges = [names.index(c) for c, _ in cv.ROOT_ROTATIONS]
    force = tau[:, slides]
    axes = root_hinge_axes(q[:, hinges])
    moment = np.linalg.solve(axes, tau[:, hinges][..., None])[..., 0]
    return force, moment


# --------------------------------------------------------------------------------------------
# Bottom-up Newton-Euler of one leg
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LegMoments:
    """Knee and ankle loads of one leg from the foot and shank alone (world frame, SI).

    ``coordinates``: the knee's three then the ankle's three coordinate names;
    ``generalised`` (N, 6) in that order (N m). ``knee_moment_Nm`` and ``ankle_moment_Nm``
    (N, 3): moment of the proximal segment on the distal one about the joint centre;
    ``knee_force_N`` and ``ankle_force_N`` (N, 3): the joint reaction force on the distal one.
    """

    side: str
    coordinates: tuple[str, ...]
    generalised: np.ndarray
    knee_moment_Nm: np.ndarray
    ankle_moment_Nm: np.ndarray
    knee_force_N: np.ndarray
    ankle_force_N: np.ndarray


def cardan_axes_world(joint: str, distal_rotation: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """World directions (3, 3) of the three hinges of ``joint`` (rows in Cardan order).

    From the distal segment's orientation ``R_dist = R_prox R1 R2 R3`` and the joint's
    coordinates: axis 3 is ``R_dist a3``, axis 2 is ``R_dist R3^T a2``, axis 1 is
    ``R_dist R3^T R2^T a1`` (each hinge's axis is fixed in the frame that precedes it).
    """
    (_, a1), (_, a2), (_, a3) = cv.JOINT_HINGES[joint]
    r3 = cv.axis_rotation(a3, angles[2])
    r2 = cv.axis_rotation(a2, angles[1])
    frame3 = distal_rotation
    frame2 = frame3 @ r3.T
    frame1 = frame2 @ r2.T
    return np.stack([frame1 @ a1, frame2 @ a2, frame3 @ a3])


def _segment_kinematics(pm: pin.Model, data: pin.Data, joint: int):
    """Origin, rotation, COM, COM acceleration, angular velocity and acceleration (world) and
    mass, inertia about the COM (world) of the body of ``joint``, after forwardKinematics."""
    placement = data.oMi[joint]
    rot = placement.rotation
    inertia = pm.inertias[joint]
    lever = inertia.lever
    vel, acc = data.v[joint], data.a[joint]
    w = vel.angular
    com_vel = vel.linear + np.cross(w, lever)
    com_acc = acc.linear + np.cross(acc.angular, lever) + np.cross(w, com_vel)
    return {
        "origin": placement.translation.copy(),
        "rotation": rot.copy(),
        "com": placement.translation + rot @ lever,
        "com_acc": rot @ com_acc,
        "omega": rot @ w,
        "alpha": rot @ acc.angular,
        "mass": float(inertia.mass),
        "inertia": rot @ inertia.inertia @ rot.T,
    }


def bottom_up_leg_moments(
    pm: pin.Model,
    cmap: CoordinateMap,
    body_joint: Mapping[str, int],
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    side: str,
    foot_bodies: Mapping[str, str] = FOOT_BODIES,
) -> LegMoments:
    """Ankle then knee loads of one leg by Newton-Euler from the ground up.

    Only the foot (with its ground load) and the shank enter the balance; their kinematics
    (COM accelerations, angular velocities and accelerations) come from the full model via
    Pinocchio's forward kinematics. For a segment of mass m, COM c, COM acceleration a_c and
    rate of angular momentum ``dH = I alpha + omega x I omega`` about c, the proximal joint at
    r carries ``F = m (a_c - g) - F_distal`` and
    ``M = dH + (c - r) x m (a_c - g) - M_distal about r``, where the distal wrench is the
    ground load for the foot and minus the ankle load for the shank. Generalised forces are
    the joint moments dotted with the world hinge axes (:func:`cardan_axes_world`).
    ``loads`` of ``side`` must act on ``foot_bodies[side]``, the leg's foot.
    """
    q, v, a = _states(q, v, a, len(cmap.names))
    n = len(q)
    foot, shank = f"{side}_foot", f"{side}_shank"
    knee, ankle = f"{side}_knee", f"{side}_ankle"
    if foot_bodies.get(side, foot) != foot:
        raise ValueError(f"the {side} load acts on {foot_bodies[side]!r}, not on {foot!r}")
    wrench = _foot_wrenches(loads, {side: foot}, n)
    grf = wrench[0][1:] if wrench else (np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n))
    coords = {j: [c for c, _ in cv.JOINT_HINGES[j]] for j in (knee, ankle)}
    idx = {j: [cmap.names.index(c) for c in coords[j]] for j in (knee, ankle)}
    qp, vp, ap = cmap.to_pinocchio(q), cmap.to_pinocchio(v), cmap.to_pinocchio(a)
    gravity = np.asarray(pm.gravity.linear, float)
    data = pm.createData()
    gen = np.empty((n, 6))
    m_knee, m_ankle, f_knee, f_ankle = (np.empty((n, 3)) for _ in range(4))
    for k in range(n):
        pin.forwardKinematics(pm, data, qp[k], vp[k], ap[k])
        f_seg = _segment_kinematics(pm, data, body_joint[foot])
        s_seg = _segment_kinematics(pm, data, body_joint[shank])
        force, point, free = grf[0][k], grf[1][k], grf[2][k]
        # Foot: ankle load (shank on foot) plus the ground load and gravity.
        r_a = f_seg["origin"]
        net = f_seg["mass"] * (f_seg["com_acc"] - gravity)
        dh = f_seg["inertia"] @ f_seg["alpha"] + np.cross(
            f_seg["omega"], f_seg["inertia"] @ f_seg["omega"]
        )
        f_ankle[k] = net - force
        m_ankle[k] = (
            dh + np.cross(f_seg["com"] - r_a, net) - np.cross(point - r_a, force) - free * _EZ
        )
        # Shank: knee load (thigh on shank) plus minus the ankle load and gravity.
        r_k = s_seg["origin"]
        net = s_seg["mass"] * (s_seg["com_acc"] - gravity)
        dh = s_seg["inertia"] @ s_seg["alpha"] + np.cross(
            s_seg["omega"], s_seg["inertia"] @ s_seg["omega"]
        )
        f_knee[k] = net + f_ankle[k]
        m_knee[k] = dh + np.cross(s_seg["com"] - r_k, net) + m_ankle[k]
        m_knee[k] += np.cross(r_a - r_k, f_ankle[k])
        knee_axes = cardan_axes_world(knee, s_seg["rotation"], q[k, idx[knee]])
        ankle_axes = cardan_axes_world(ankle, f_seg["rotation"], q[k, idx[ankle]])
        gen[k, :3] = knee_axes @ m_knee[k]
        gen[k, 3:] = ankle_axes @ m_ankle[k]
    return LegMoments(
        side=side,
        coordinates=tuple(coords[knee] + coords[ankle]),
        generalised=gen,
        knee_moment_Nm=m_knee,
        ankle_moment_Nm=m_ankle,
        knee_force_N=f_knee,
        ankle_force_N=f_ankle,
    )


# --------------------------------------------------------------------------------------------
# The newton_euler stage of one case
# --------------------------------------------------------------------------------------------


def residual_summary(table: pd.DataFrame, grf: pd.DataFrame, com_height_m: float) -> dict:
    """Peak and RMS of the root residual wrench over contact, with thresholds flagged.

    Thresholds after Hicks et al. (2015, J Biomech Eng 137:020905): residual force below 5 %
    of the peak external force, residual moment below 1 % of COM height times that force.
    """
    contact = (grf["left_contact"] | grf["right_contact"]).to_numpy(bool)
    peak_grf = float(np.max(np.linalg.norm(grf[[f"grf_{a}_N" for a in "xyz"]].to_numpy(), axis=1)))
    out = {
        "peak_grf_N": peak_grf,
        "contact_samples": int(contact.sum()),
        "force_threshold_N": 0.05 * peak_grf,
        "moment_threshold_Nm": 0.01 * com_height_m * peak_grf,
    }
    for kind, unit, limit in (
        ("f", "N", out["force_threshold_N"]),
        ("m", "Nm", out["moment_threshold_Nm"]),
    ):
        values = table[[f"residual_{kind}{a}_{unit}" for a in "xyz"]].to_numpy()[contact]
        norm = np.linalg.norm(values, axis=1) if len(values) else np.zeros(1)
        out[f"residual_{kind}_peak_{unit}"] = float(norm.max())
        out[f"residual_{kind}_rms_{unit}"] = float(np.sqrt(np.mean(norm**2)))
        out[f"residual_{kind}_peak_exceeds_threshold"] = bool(norm.max() > limit)
    return out


def joint_moments_table(
    mj: mujoco.MjModel,
    pm: pin.Model,
    cmap: CoordinateMap,
    time_s: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    tolerance: float,
) -> tuple[pd.DataFrame, dict]:
    """The newton_euler.parquet table and the agreement of the two engines.

    Joint moments ``{coordinate}_Nm`` of every joint hinge by Pinocchio's RNEA, checked
    against MuJoCo's ``mj_inverse`` on the same inputs; the root residual wrench
    ``residual_{fx,fy,fz}_N``, ``residual_{mx,my,mz}_Nm`` (world frame, moment about the
    pelvis origin). Raises RuntimeError if the engines differ by more than ``tolerance`` both
    relative and absolute (N m).
    """
    tau = pinocchio_inverse_dynamics(pm, cmap, body_joints(mj, pm), q, v, a, loads)
    tau_mj = mujoco_inverse_dynamics(mj, cmap, q, v, a, loads)
    d = engine_difference(tau, tau_mj, cmap.names)
    agreement = {
        "max_abs_Nm": d["max_abs"],
        "max_tau_Nm": d["max_tau"],
        "max_rel": d["max_rel"],
        "worst_coordinate": d["worst_coordinate"],
    }
    if agreement["max_abs_Nm"] > tolerance and agreement["max_rel"] > tolerance:
        raise RuntimeError(f"the engines disagree: {agreement}")
    out = {"time_s": np.asarray(time_s, float)}
    for k, name in enumerate(cmap.names):
        if name not in cv.ROOT_TRANSLATIONS and not name.startswith("pelvis_"):
            out[f"{name}_Nm"] = tau[:, k]
    force, moment = root_residual_wrench(q, tau, cmap.names)
    for k, ax in enumerate("xyz"):
        out[f"residual_f{ax}_N"] = force[:, k]
    for k, ax in enumerate("xyz"):
        out[f"residual_m{ax}_Nm"] = moment[:, k]
    return pd.DataFrame(out), agreement


def cop_sensitivity(
    mj: mujoco.MjModel,
    pm: pin.Model,
    cmap: CoordinateMap,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads,
    side: str,
    anterior: np.ndarray,
    medial: np.ndarray,
    shift_m: float = 0.02,
) -> dict[str, np.ndarray]:
    """Generalised forces (N, n) with the COP of ``side``'s foot moved by ``shift_m`` forward,
    backward, medially and laterally (``anterior``, ``medial``: unit vectors of the heading
    frame), keyed ``ap+``, ``ap-``, ``ml+``, ``ml-``; the free moment is kept. The spread of
    these about the estimate is the moments' sensitivity to the COP."""
    out = {}
    joints = body_joints(mj, pm)
    for key, direction in (
        ("ap+", anterior),
        ("ap-", -np.asarray(anterior)),
        ("ml+", medial),
        ("ml-", -np.asarray(medial)),
    ):
        cop = {s: np.array(loads.cop_m[s], float) for s in loads.cop_m}
        cop[side] = cop[side] + shift_m * np.asarray(direction, float)[None, :]
        moved = FootLoads(loads.time_s, loads.force_N, cop, loads.free_moment_Nm, loads.contact)
        out[key] = pinocchio_inverse_dynamics(pm, cmap, joints, q, v, a, moved)
    return out


def cop_band_columns(
    tau_by_shift: dict[str, np.ndarray],
    names: tuple[str, ...],
    published: pd.DataFrame,
    *,
    joints: tuple[str, ...],
    convention: str,
    frame: str,
    angles: pd.DataFrame,
    body_mass_kg: float,
    height_m: float,
) -> pd.DataFrame:
    """The band columns (:func:`aclmoments.conventions.band_columns`, e.g.
    ``right_knee_valgus_ext_cop_lo_Nm`` and ``_cop_hi_Nm``) of every published moment: the
    smallest and largest value over the COP shifts of :func:`cop_sensitivity` and the
    estimate itself."""
    per_shift = []
    for tau in tau_by_shift.values():
        table = pd.DataFrame({f"{c}_Nm": tau[:, k] for k, c in enumerate(names)})
        per_shift.append(
            cv.publish_moments(
                table,
                joints,
                convention=convention,
                frame=frame,
                angles=angles,
                body_mass_kg=body_mass_kg,
                height_m=height_m,
            ).to_numpy()
        )
    stack = np.stack(per_shift + [published.to_numpy()])
    out = {}
    for k, col in enumerate(published.columns):
        lo, hi = cv.band_columns(col)
        out[lo] = stack[:, :, k].min(axis=0)
        out[hi] = stack[:, :, k].max(axis=0)
    return pd.DataFrame(out, index=published.index)
