"""Inverse kinematics of the 16-segment model from 3-D keypoints (global optimisation).

Method (Lu and O'Connor 1999, "Bone position estimation from skin marker co-ordinates using
global optimisation with joint constraints", J Biomech 32:129-134)
    Every frame's generalised coordinates q (the model's 51: root translation, root rotation,
    three Cardan angles per joint; :data:`aclmoments.conventions.COORDINATES`) minimise

        sum_k w_k |p_k(q) - y_k|^2  +  lambda sum_{c in R} q_c^2

    over all keypoints k at once: ``p_k(q)`` the model's place of keypoint k (a point fixed in
    its segment's frame, :class:`KeypointModel`), ``y_k`` the measured position, ``w_k`` its
    weight times its confidence, R the coordinates the keypoints cannot observe (regularised to
    their neutral zero, :func:`unobservable_coordinates`) and ``lambda`` the regularisation
    weight (m^2/rad^2). The joints are spherical (three hinges), so the joint constraints of the
    global method hold by construction; joint limits (``aclmoments/data/ik_joint_limits.yaml``)
    bound the coordinates.

Solver
    Levenberg-Marquardt on the Gauss-Newton normal equations with Marquardt's diagonal
    scaling, steps projected onto the joint limits, warm-started from the previous frame's
    solution (the first frame from the pelvis keypoints). Positions and Jacobians come from
    Pinocchio on the same MJCF the later stages use: ``computeJointJacobians`` once per
    iteration, the keypoints' Jacobians by one vectorised cross product
    ``J_p = J_v + J_w x p`` (world frame) on the supporting columns of their joint.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import yaml

from .. import conventions as cv

log = logging.getLogger(__name__)

LIMITS_FILE = Path(__file__).resolve().parents[1] / "data" / "ik_joint_limits.yaml"
#: Largest change of any coordinate in one iteration (rad or m).
MAX_STEP = 0.1
#: A frame has also converged when an iteration lowers its cost by less than this fraction.
COST_RTOL = 1e-6
#: Weight of a frame's start (m/rad): a direction the keypoints leave free in one frame (a
#: keypoint left out) stays where the start put it instead of drifting; one radian from the
#: start costs as much as a keypoint 1 mm from its place.
STAY_M_PER_RAD = 1e-3

#: Coordinates regularised first when the keypoints leave a direction of the coordinates
#: unobserved: distal and secondary rotations before proximal and primary ones.
_PRIORITY_SUFFIXES = (
    "wrist_int_rotation",
    "wrist_adduction",
    "wrist_flexion",
    "elbow_int_rotation",
    "elbow_adduction",
    "knee_int_rotation",
    "knee_valgus",
    "ankle_int_rotation",
    "ankle_inversion",
    "ankle_dorsiflexion",
    "neck_axial_rotation",
    "neck_lateral_bending",
    "neck_flexion",
    "thoracic_axial_rotation",
    "thoracic_lateral_bending",
    "thoracic_flexion",
    "lumbar_axial_rotation",
    "lumbar_lateral_bending",
    "lumbar_flexion",
    "shoulder_int_rotation",
    "hip_int_rotation",
    "elbow_flexion",
    "shoulder_adduction",
    "shoulder_flexion",
    "hip_adduction",
    "hip_flexion",
    "knee_flexion",
)
PRIORITY = tuple(
    c
    for suffix in _PRIORITY_SUFFIXES
    for c in cv.ANGLE_COORDINATES
    if c.endswith(suffix) and c.removesuffix(suffix) in ("", "left_", "right_")
) + tuple(name for name, _ in cv.ROOT_ROTATIONS)


def joint_limits_rad() -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds (n,) of every coordinate (named order; the root unbounded)."""
    with open(LIMITS_FILE) as fh:
        table = yaml.safe_load(fh)
    lo = np.full(len(cv.COORDINATES), -np.inf)
    hi = np.full(len(cv.COORDINATES), np.inf)
    index = {c: k for k, c in enumerate(cv.COORDINATES)}
    for joint in cv.JOINTS:
        kind = joint.split("_")[-1]
        for (name, _), (a, b) in zip(cv.JOINT_HINGES[joint], table[kind], strict=True):
            lo[index[name]], hi[index[name]] = np.deg2rad(a), np.deg2rad(b)
    return lo, hi


@dataclass(frozen=True)
class IkSettings:
    """The fit's settings (config ``import.keypoints``): iterations per frame (the first frame
    of a pass gets four times as many), the largest step (rad or m) at which a frame has
    converged, and the regularisation weight of unobserved coordinates (m/rad: one radian from
    neutral costs as much as a keypoint that far from its measured place)."""

    max_iterations: int
    tolerance: float
    regularisation_m_per_rad: float


class KeypointModel:
    """The Pinocchio model of one MJCF with keypoints fixed in its segments.

    ``locals_m`` (K, 3): each keypoint's place in its segment's frame (m); ``segments`` (K):
    its segment. Positions and Jacobians are in named coordinate order (cv.COORDINATES)."""

    def __init__(self, pm: pin.Model, cmap, body_joints: dict, segments, locals_m):
        self.pm = pm
        self.data = pm.createData()
        self.cmap = cmap
        self.segments = list(segments)
        self.locals_m = np.asarray(locals_m, float).reshape(-1, 3)
        self.joint_ids = np.array([body_joints[s] for s in self.segments], int)
        self.used = np.unique(self.joint_ids)
        self.slot = {j: k for k, j in enumerate(self.used)}
        self.kp_slot = np.array([self.slot[j] for j in self.joint_ids], int)
        # Support mask (K, n) in named order: the coordinates that move each keypoint.
        mask_pin = np.zeros((len(self.segments), pm.nv))
        for k, j in enumerate(self.joint_ids):
            for s in pm.supports[int(j)]:
                if s > 0:
                    joint = pm.joints[int(s)]
                    mask_pin[k, joint.idx_v : joint.idx_v + joint.nv] = 1.0
        self.mask = mask_pin[:, cmap.pinocchio]
        self.lo, self.hi = joint_limits_rad()

    def with_locals(self, locals_m) -> KeypointModel:
        """The same model with other keypoint places (K, 3)."""
        out = object.__new__(KeypointModel)
        out.__dict__.update(self.__dict__)
        out.data = self.pm.createData()
        out.locals_m = np.asarray(locals_m, float).reshape(-1, 3)
        return out

    def _frames(self) -> tuple[np.ndarray, np.ndarray]:
        rot = np.array([self.data.oMi[int(j)].rotation for j in self.used])
        pos = np.array([self.data.oMi[int(j)].translation for j in self.used])
        return rot, pos

    def segment_poses(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotations (J, 3, 3) and origins (J, 3) of the keypoints' joints at ``q`` (n,)."""
        pin.forwardKinematics(self.pm, self.data, self.cmap.to_pinocchio(q))
        return self._frames()

    def positions(self, q: np.ndarray) -> np.ndarray:
        """World positions (K, 3) of the keypoints at the named coordinates ``q`` (n,)."""
        rot, pos = self.segment_poses(q)
        s = self.kp_slot
        return np.einsum("kij,kj->ki", rot[s], self.locals_m) + pos[s]

    def positions_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (K, 3) and their Jacobian (K, 3, n) with respect to named ``q``."""
        pin.computeJointJacobians(self.pm, self.data, self.cmap.to_pinocchio(q))
        rot, pos = self._frames()
        s = self.kp_slot
        p = np.einsum("kij,kj->ki", rot[s], self.locals_m) + pos[s]
        jac = np.asarray(self.data.J)[:, self.cmap.pinocchio]  # (6, n), world frame
        lin, ang = jac[:3].T, jac[3:].T  # (n, 3)
        jp = lin[None] + np.cross(ang[None], p[:, None, :])  # (K, n, 3)
        return p, np.swapaxes(jp, 1, 2) * self.mask[:, None, :]


def reference_pose() -> np.ndarray:
    """A typical bent pose (n,) for the observability test: hips 25 deg flexed and 5 deg
    abducted, knees 35, ankles 5 deg dorsiflexed, shoulders 20 deg flexed and 20 abducted,
    elbows 40 deg flexed, trunk and wrists 10 deg flexed."""
    q = np.zeros(len(cv.COORDINATES))
    index = {c: k for k, c in enumerate(cv.COORDINATES)}
    values = {
        "hip_flexion": 25,
        "hip_adduction": -5,
        "knee_flexion": 35,
        "ankle_dorsiflexion": 5,
        "shoulder_flexion": 20,
        "shoulder_adduction": -20,
        "elbow_flexion": 40,
        "wrist_flexion": 10,
    }
    for side in cv.SIDES:
        for name, deg in values.items():
            q[index[f"{side}_{name}"]] = np.deg2rad(deg)
    for joint in ("lumbar", "thoracic"):
        q[index[f"{joint}_flexion"]] = np.deg2rad(10.0)
    q[index["pelvis_z"]] = 1.0
    return q


def unobservable_coordinates(
    model: KeypointModel,
    weights: np.ndarray,
    declared: tuple[str, ...] = (),
    *,
    q: np.ndarray | None = None,
    relative_tolerance: float = 1e-4,
) -> tuple[list[str], list[str]]:
    """The coordinates to regularise: the ``declared`` ones, then, while the weighted keypoint
    Jacobian at the reference pose (:func:`reference_pose`) with those columns removed is rank
    deficient (a singular value below ``relative_tolerance`` of the largest, columns scaled to
    unit norm), the first coordinate of :data:`PRIORITY` with a share of at least 0.05 in the
    null space. Returns (declared, detected) coordinate names."""
    q = reference_pose() if q is None else q
    _, jac = model.positions_and_jacobian(q)
    w = np.sqrt(np.repeat(np.asarray(weights, float), 3))
    jac = jac.reshape(-1, jac.shape[-1]) * w[:, None]
    names = list(cv.COORDINATES)
    chosen = [c for c in declared if c in names]
    detected = []
    for _ in range(len(names)):
        free = [k for k, c in enumerate(names) if c not in chosen]
        cols = jac[:, free]
        norm = np.linalg.norm(cols, axis=0)
        dead = [names[free[i]] for i in np.flatnonzero(norm < 1e-9)]
        if dead:
            pick = min(dead, key=lambda c: PRIORITY.index(c) if c in PRIORITY else len(PRIORITY))
        else:
            _, s, vt = np.linalg.svd(cols / norm, full_matrices=True)
            s = np.concatenate([s, np.zeros(len(free) - len(s))])
            null = vt[s < relative_tolerance * s[0]]
            if not len(null):
                break
            share = np.sqrt(np.sum(null**2, axis=0))
            involved = {names[free[i]] for i in np.flatnonzero(share >= 0.05)}
            pick = next((c for c in PRIORITY if c in involved), sorted(involved)[0])
        chosen.append(pick)
        detected.append(pick)
    return [c for c in declared if c in names], detected


def initial_pose(hips: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Coordinates (n,) of a first frame: the pelvis at the mid-hip point (``hips``: left and
    right hip centres (3,)), its yaw from the hips' lateral direction, every angle zero."""
    left, right = hips
    q = np.zeros(len(cv.COORDINATES))
    q[:3] = 0.5 * (left + right)
    lateral = left - right
    forward = np.cross(lateral, [0.0, 0.0, 1.0])
    q[3] = np.arctan2(forward[1], forward[0])
    return q


def _solve_frame(model, y, w, q, reg, lam, lo, hi, max_iter, tol):
    """LM iterations of one frame from the start ``q`` (n,): keypoints ``y`` (K, 3) with
    weights ``w`` (K,), regularised coordinate indices ``reg`` with weight ``lam`` (m^2),
    bounds ``lo``, ``hi`` (n,). Returns the coordinates (n,), the iterations used, the
    positions (K, 3) at the solution and its cost (m^2)."""
    sw = np.sqrt(w)[:, None]
    q0 = q.copy()
    lam0 = STAY_M_PER_RAD**2

    def penalty(x):
        return lam * np.sum(x[reg] ** 2) + lam0 * np.sum((x - q0) ** 2)

    p, jac = model.positions_and_jacobian(q)
    r = (sw * (p - y)).ravel()
    cost = r @ r + penalty(q)
    mu = 1e-6
    it = 0
    while it < max_iter:
        it += 1
        jw = (jac * sw[:, :, None]).reshape(-1, len(q))
        h = jw.T @ jw
        g = jw.T @ r
        h[reg, reg] += lam
        g[reg] += lam * q[reg]
        h[np.diag_indices_from(h)] += lam0
        g += lam0 * (q - q0)
        diag = np.diag(h).copy() + 1e-9
        # Coordinates at a limit that the gradient pushes outward stay there this iteration
        # (a projected step: the others move freely).
        held = ((q <= lo) & (g > 0)) | ((q >= hi) & (g < 0))
        free = ~held
        accepted = False
        for _ in range(30):
            step = np.zeros_like(q)
            step[free] = np.linalg.solve((h + mu * np.diag(diag))[np.ix_(free, free)], -g[free])
            # A trust region: no coordinate moves by more than MAX_STEP in one iteration (a
            # long Gauss-Newton step along a weakly observed direction jumps into another
            # basin, e.g. a foot rolled over): more damping until the step fits.
            if np.max(np.abs(step)) > MAX_STEP:
                mu *= 10.0
                continue
            trial = np.clip(q + step, lo, hi)
            p_t = model.positions(trial)
            r_t = (sw * (p_t - y)).ravel()
            cost_t = r_t @ r_t + penalty(trial)
            if cost_t <= cost:
                accepted = True
                break
            mu *= 10.0
        if not accepted:
            break
        done = np.max(np.abs(trial - q)) < tol or cost - cost_t <= COST_RTOL * cost + 1e-14
        q, cost = trial, cost_t
        mu = max(mu / 10.0, 1e-9)
        if done:
            break
        p, jac = model.positions_and_jacobian(q)
        r = (sw * (p - y)).ravel()
    return q, it, model.positions(q), cost


def solve_ik(
    model: KeypointModel,
    positions_m: np.ndarray,
    weights: np.ndarray,
    regularised: list[str],
    settings: IkSettings,
    *,
    q_start: np.ndarray | None = None,
    first: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, dict]:
    """Frame-by-frame fit (see the module docstring).

    ``positions_m`` (F, K, 3) world frame (no NaN), ``weights`` (F, K) >= 0, ``regularised``
    coordinate names. ``q_start`` (F, n): a start per frame (a previous pass) instead of the
    warm start; ``first`` (n,): the first frame's start. Returns the coordinates (F, n), the
    residual distances (F, K) in metres, and the fit's statistics (iterations, frames per s).
    """
    n_frames = positions_m.shape[0]
    names = list(cv.COORDINATES)
    reg = np.array([names.index(c) for c in regularised], int)
    lam = float(settings.regularisation_m_per_rad) ** 2
    lo, hi = model.lo, model.hi
    out = np.zeros((n_frames, len(names)))
    resid = np.zeros(positions_m.shape[:2])
    iters = np.zeros(n_frames, int)
    q = np.clip(first if first is not None else np.zeros(len(names)), lo, hi)
    clock = time.perf_counter()
    retries, last_cost = 0, np.inf
    for f in range(n_frames):
        if q_start is not None:
            start = q_start[f]
        elif f >= 2:
            # Warm start: the previous frame's solution moved on at its rate of change.
            start = np.clip(2.0 * out[f - 1] - out[f - 2], lo, hi)
        else:
            start = q
        budget = settings.max_iterations * (4 if f == 0 and q_start is None else 1)
        args = (positions_m[f], weights[f])
        rest = (reg, lam, lo, hi, budget, settings.tolerance)
        q, iters[f], p, cost = _solve_frame(model, *args, start.copy(), *rest)
        if f and cost > 1.5 * last_cost:
            # A poor fit (a worse basin from the extrapolated start): try the previous frame's
            # solution as the start and keep the better fit.
            retry = _solve_frame(model, *args, out[f - 1].copy(), *rest)
            retries += 1
            if retry[3] < cost:
                q, iters[f], p, cost = retry
        last_cost = cost
        out[f] = q
        resid[f] = np.linalg.norm(p - positions_m[f], axis=1)
    elapsed = time.perf_counter() - clock
    at_limit = np.isclose(out, lo, atol=1e-9) | np.isclose(out, hi, atol=1e-9)
    stats = {
        "frames": int(n_frames),
        "iterations_mean": float(iters.mean()),
        "iterations_max": int(iters.max()),
        "restarts": int(retries),
        "frames_at_joint_limit": {
            names[k]: int(at_limit[:, k].sum()) for k in np.flatnonzero(at_limit.any(axis=0))
        },
    }
    # The solver's speed goes to the log only: the track's metadata stays deterministic.
    log.info("IK: %d frames in %.2f s (%.0f frames/s)", n_frames, elapsed,
             n_frames / elapsed if elapsed > 0 else 0.0)  # fmt: skip
    return out, resid, stats
