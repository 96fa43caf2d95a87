"""The loads of a ground-truth motion, derived from it exactly.

With only gravity and the feet's contacts acting on the body, the sum of the contact wrenches is
the whole body's rate of momentum less its weight (Newton-Euler of the whole body):

* force ``F = M (a_com - g)`` (Pinocchio's COM acceleration of the exact ``q, v, a``);
* moment about the COM ``dH_G/dt`` (Pinocchio's centroidal momentum rate).

While one foot is down it carries all of it. In double support the split is the designed one
(:mod:`.stance`): the other foot carries the wrench the motion was solved with (its force, COP
and free moment) plus its share (its part of the designed vertical load) of the difference
between the exact total and the designed sum (the integration's round-off), and the injured
foot carries the rest, so the two wrenches sum to the exact total.

A force plate reports a foot's wrench as the COP on the ground plane ``z = z0`` and the free
moment ``T`` about the vertical through it: with the moment ``M_c`` about the COM ``c``,
``M_p = M_c - (p - c) x F`` must be vertical at ``p``, which gives
``p_x = c_x - ((c_z - z0) F_x + M_y) / F_z``, ``p_y = c_y + (M_x - (c_z - z0) F_y) / F_z`` and
``T = M_z - ((p - c) x F)_z``. The COP is defined where the foot's vertical force exceeds
:data:`COP_MIN_FZ_BW` body weights; elsewhere the plate reports no COP (NaN) and the free
moment is that of the foot's wrench about the vertical through its mid-sole point.

The joint moments are the generalised forces of the hinges: ``tau = RNEA(q, v, a) - sum_i
J_i^T w_i`` with each foot's wrench ``w_i`` at its foot frame (so a leg's moments depend only
on its own foot's wrench), which leaves the root's six generalised forces at zero to round-off
(checked, and reported as the truth's residual).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .. import conventions as cv
from ..physics.loads import FootLoads
from .body import TruthBody
from .motion import Motion

G = cv.GRAVITY_M_S2
#: The COP is reported where the vertical force exceeds this many body weights.
COP_MIN_FZ_BW = 0.05
#: A foot is in contact where its vertical force exceeds this (N).
CONTACT_MIN_FZ_N = 1.0


@dataclass(frozen=True)
class FootTruth:
    """One foot's loads on the output grid, world frame: ``force_N`` (N, 3), ``moment_com_Nm``
    (N, 3) about the COM, ``cop_m`` (N, 3; NaN where unloaded), ``free_moment_Nm`` (N,),
    ``contact`` (N,) bool (vertical force above :data:`CONTACT_MIN_FZ_N` inside the designed
    contact) and ``in_contact`` (N,) bool (the designed contact interval)."""

    force_N: np.ndarray
    moment_com_Nm: np.ndarray
    cop_m: np.ndarray
    free_moment_Nm: np.ndarray
    contact: np.ndarray
    in_contact: np.ndarray


@dataclass(frozen=True)
class TruthLoads:
    """Loads on the output grid, world frame: the total contact ``force_N`` (N, 3) and
    ``moment_com_Nm`` (N, 3) about the COM, ``com_m``/``com_m_s``/``com_m_s2`` (N, 3),
    ``tau_Nm`` (N, n) generalised forces in :data:`cv.COORDINATES` order (root entries are
    the residual), and ``feet``: side -> :class:`FootTruth`."""

    force_N: np.ndarray
    moment_com_Nm: np.ndarray
    com_m: np.ndarray
    com_m_s: np.ndarray
    com_m_s2: np.ndarray
    tau_Nm: np.ndarray
    feet: dict


def cop_from_wrench(force, moment_com, com, ground_z: float):
    """COP (N, 3) on ``z = ground_z`` and free moment (N,) of the wrench ``force`` (N, 3) with
    moment ``moment_com`` (N, 3) about ``com`` (N, 3); NaN COP where ``F_z`` is not positive."""
    force, moment_com, com = (np.atleast_2d(np.asarray(x, float)) for x in (force, moment_com, com))
    fz = force[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        h = com[:, 2] - ground_z
        px = com[:, 0] - (h * force[:, 0] + moment_com[:, 1]) / fz
        py = com[:, 1] + (moment_com[:, 0] - h * force[:, 1]) / fz
    cop = np.stack([px, py, np.full_like(px, ground_z)], axis=1)
    cop[~(fz > 0)] = np.nan
    free = moment_com[:, 2] - np.cross(cop - com, force)[:, 2]
    return cop, free


def _split(motion: Motion, k: int, force, moment, com, side: str, masks: dict) -> dict:
    """The wrenches (force, moment about the COM) of the feet at sample ``k`` (module doc);
    ``masks``: side -> designed contact (N,) bool."""
    zero = (np.zeros(3), np.zeros(3))
    other = "left" if side == "right" else "right"
    down = {s: bool(masks[s][k]) for s in motion.contacts}
    if other not in motion.contacts or not down[other]:
        return {side: (force, moment), other: zero}
    if not down[side]:
        return {side: zero, other: (force, moment)}
    designed = {}
    for s in (side, other):
        f, p, t = (x[k] for x in motion.designed_loads[s])
        designed[s] = (f, np.cross(p - com, f) + np.array([0.0, 0.0, t]))
    fz = designed[side][0][2] + designed[other][0][2]
    share = designed[other][0][2] / fz if fz > 0.0 else 0.0
    f_o = designed[other][0] + share * (force - designed[side][0] - designed[other][0])
    m_o = designed[other][1] + share * (moment - designed[side][1] - designed[other][1])
    return {side: (force - f_o, moment - m_o), other: (f_o, m_o)}


def truth_loads(motion: Motion, body: TruthBody, side: str) -> TruthLoads:
    """The contact wrenches, COPs, free moments and joint moments of ``motion`` (module doc).

    Outside every designed contact (``motion.contacts``) no contact exists: the wrench is set
    to zero there (Newton-Euler of the solved flight gives the integration's round-off, of
    the order of 1e-3 N, which thus appears as the truth's root residual), and the joint
    moments are those of the reported wrenches."""
    m = body.model
    d = m.createData()
    idx = np.asarray(body.cmap.pinocchio)
    n = len(motion.time_s)
    mass = body.mass_kg
    force, moment = np.zeros((n, 3)), np.zeros((n, 3))
    com, vcom, acom = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    tau = np.zeros((n, len(cv.COORDINATES)))
    feet = {s: {"force": np.zeros((n, 3)), "moment": np.zeros((n, 3)), "mid": np.zeros((n, 3))}
            for s in cv.SIDES}  # fmt: skip
    masks = {s: motion.in_contact(s) for s in cv.SIDES}
    in_any = masks["left"] | masks["right"]
    for k in range(n):
        q, v, a = (np.empty(m.nq) for _ in range(3))
        q[idx], v[idx], a[idx] = motion.q[k], motion.v[k], motion.a[k]
        pin.centerOfMass(m, d, q, v, a)
        com[k], vcom[k], acom[k] = d.com[0], d.vcom[0], d.acom[0]
        pin.computeCentroidalMomentumTimeVariation(m, d, q, v, a)
        force[k] = mass * (acom[k] - G) if in_any[k] else 0.0
        moment[k] = d.dhg.angular if in_any[k] else 0.0
        full = pin.rnea(m, d, q, v, a)
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        external = np.zeros(m.nv)
        for s, (f, m_c) in _split(motion, k, force[k], moment[k], com[k], side, masks).items():
            feet[s]["force"][k], feet[s]["moment"][k] = f, m_c
            feet[s]["mid"][k] = d.oMf[body.sole_frame[s]].translation
            if s != side and not f.any() and not m_c.any():
                continue
            origin = d.oMf[body.foot_frame[s]].translation
            jac = pin.getFrameJacobian(m, d, body.foot_frame[s], pin.LOCAL_WORLD_ALIGNED)
            # The foot's wrench at its foot frame's origin.
            m_origin = m_c + np.cross(com[k] - origin, f)
            external = external + (jac[:3].T @ f + jac[3:].T @ m_origin)
        tau[k] = (full - external)[idx]
    out = {}
    for s in cv.SIDES:
        out[s] = _foot_truth(feet[s], com, mass, masks[s])
    return TruthLoads(force, moment, com, vcom, acom, tau, out)


def _foot_truth(foot: dict, com: np.ndarray, mass: float, in_contact: np.ndarray) -> FootTruth:
    f, m_c = foot["force"], foot["moment"]
    fz = f[:, 2]
    cop, free = cop_from_wrench(f, m_c, com, 0.0)
    unloaded = ~(fz > COP_MIN_FZ_BW * mass * -G[2])
    cop[unloaded] = np.nan
    # Without a COP, the free moment is the wrench's vertical moment about the mid-sole point.
    free_mid = m_c[:, 2] - np.cross(foot["mid"] - com, f)[:, 2]
    free = np.where(unloaded, free_mid, free)
    return FootTruth(f, m_c, cop, free, (fz > CONTACT_MIN_FZ_N) & in_contact, in_contact)


def truth_foot_loads(table) -> FootLoads:
    """The loads of a ``truth.parquet`` table as :class:`FootLoads` for inverse dynamics,
    exact wherever the foot carries a positive vertical force: the COP and free moment are
    recomputed from the plate's complete wrench (force and moment about the world origin), so
    that they exist also below the reporting threshold of the ``_cop_`` columns."""
    time = table["time_s"].to_numpy(float)
    force, cop, free, contact = {}, {}, {}, {}
    for side in cv.SIDES:
        f = table[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy(float)
        m_o = table[[f"{side}_plate_moment_{a}_Nm" for a in "xyz"]].to_numpy(float)
        loaded = f[:, 2] > 0.0
        p, t = cop_from_wrench(f, m_o, np.zeros_like(f), 0.0)
        force[side] = np.where(loaded[:, None], f, 0.0)
        cop[side] = np.where(loaded[:, None], p, 0.0)
        free[side] = np.where(loaded, t, 0.0)
        contact[side] = loaded
    return FootLoads(time, force, cop, free, contact)
