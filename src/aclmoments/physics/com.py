"""Centre-of-mass kinematics and whole-body angular momentum from the smoothed coordinates.

Velocities and accelerations go through the model (Pinocchio): ``v_G = J_G qdot`` and
``a_G = J_G qddot + Jdot_G qdot``, with the smoothed qdot and qddot of kinematics.parquet, not
by differentiating positions again. The angular momentum ``H_G`` about the whole-body COM (world
axes) and its rate ``dH_G/dt`` come from Pinocchio's centroidal momentum and its time variation.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pinocchio as pin

from .. import conventions as cv
from ..columns import column_stack
from ..formats.pose import coordinate_columns
from .engines import CoordinateMap


def state_arrays(kinematics: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qdot, qddot), each (N, n) in :data:`cv.COORDINATES` order, from kinematics.parquet."""
    cols = coordinate_columns()
    q = column_stack(kinematics, cols)
    v = column_stack(kinematics, [f"{c}_s" for c in cols])
    a = column_stack(kinematics, [f"{c}_s2" for c in cols])
    return q, v, a


def com_columns(segments: tuple[str, ...] = cv.SEGMENTS) -> list[str]:
    cols = ["time_s"]
    cols += [f"com_{ax}_m" for ax in "xyz"]
    cols += [f"com_{ax}_m_s" for ax in "xyz"]
    cols += [f"com_{ax}_m_s2" for ax in "xyz"]
    cols += [f"angular_momentum_{ax}_kg_m2_s" for ax in "xyz"]
    cols += [f"angular_momentum_rate_{ax}_Nm" for ax in "xyz"]
    cols += [f"{seg}_com_{ax}_m" for seg in segments for ax in "xyz"]
    return cols


def com_kinematics(
    pm: pin.Model,
    cmap: CoordinateMap,
    body_joint: dict[str, int],
    time_s: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
) -> pd.DataFrame:
    """COM position, velocity, acceleration, angular momentum and its rate, segment COMs.

    ``q, v, a`` (N, n) in named order; ``body_joint`` maps segment -> Pinocchio joint index.
    Returns the columns of :func:`com_columns`, world frame, SI units.
    """
    return com_pass(pm, cmap, body_joint, time_s, q, v, a)[0]


def com_pass(
    pm: pin.Model,
    cmap: CoordinateMap,
    body_joint: dict[str, int],
    time_s: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    *,
    momentum: bool = True,
    segments: bool = True,
    data: pin.Data | None = None,
) -> tuple[pd.DataFrame, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """One Pinocchio pass per frame: the COM kinematics and the placements of the feet.

    With ``momentum``, ``pin.computeCentroidalMomentumTimeVariation`` gives the COM, the
    centroidal momentum and its rate (6-vectors, linear part first): the COM velocity and
    acceleration are the linear momentum and its rate over the mass (what
    ``pin.centerOfMass`` computes), the angular momentum about the COM and its rate the
    angular parts. Without it (a COP method that does not read the angular momentum),
    ``pin.centerOfMass`` with the acceleration, and the angular columns are NaN. With
    ``segments``, the segment COMs (``{segment}_com_{x,y,z}_m``) from the same pass.

    Returns the table (the columns of :func:`com_columns`, without the segment columns when
    not ``segments``) and the world placement of each foot joint, side -> (rotation
    (N, 3, 3), origin (N, 3)) (the foot's hinges sit at its body origin, so the joint frame is
    the foot's body frame; :func:`aclmoments.physics.sole.sole_points` places the sole on it).
    """
    data = pm.createData() if data is None else data
    qp, vp, ap = cmap.to_pinocchio(q), cmap.to_pinocchio(v), cmap.to_pinocchio(a)
    n = len(time_s)
    com = np.empty((n, 3, 3))
    hg, dhg = np.empty((n, 6)), np.empty((n, 6))
    feet = {s: body_joint[f"{s}_foot"] for s in cv.SIDES}
    rotation = {s: np.empty((n, 3, 3)) for s in cv.SIDES}
    origin = {s: np.empty((n, 3)) for s in cv.SIDES}
    joints = [body_joint[s] for s in cv.SEGMENTS] if segments else []
    levers = [pm.inertias[j].lever for j in joints]
    seg_com = np.empty((n, len(joints), 3))
    mass = pin.computeTotalMass(pm)
    # Views of the results in ``data``, which every pass updates in place (wrapping them anew
    # per frame costs more than the pass).
    c, vc, ac = data.com[0], data.vcom[0], data.acom[0]
    h, dh = data.hg.vector, data.dhg.vector
    foot_views = [(rotation[s], origin[s], data.oMi[j]) for s, j in feet.items()]
    foot_views = [(r, o, m.rotation, m.translation) for r, o, m in foot_views]
    for k in range(n):
        if momentum:
            pin.computeCentroidalMomentumTimeVariation(pm, data, qp[k], vp[k], ap[k])
            com[k, 0], hg[k], dhg[k] = c, h, dh
        else:
            pin.centerOfMass(pm, data, qp[k], vp[k], ap[k])
            com[k, 0], com[k, 1], com[k, 2] = c, vc, ac
        for rot, pos, rot_view, pos_view in foot_views:
            rot[k] = rot_view
            pos[k] = pos_view
        for i, (j, lever) in enumerate(zip(joints, levers, strict=True)):
            seg_com[k, i] = data.oMi[j].act(lever)
    if momentum:
        com[:, 1], com[:, 2] = hg[:, :3] / mass, dhg[:, :3] / mass
        angular, angular_rate = hg[:, 3:], dhg[:, 3:]
    else:
        angular = angular_rate = np.full((n, 3), np.nan)
    out = {"time_s": np.asarray(time_s, float)}
    for i, suffix in enumerate(("_m", "_m_s", "_m_s2")):
        for ax in range(3):
            out[f"com_{'xyz'[ax]}{suffix}"] = com[:, i, ax]
    for ax in range(3):
        out[f"angular_momentum_{'xyz'[ax]}_kg_m2_s"] = angular[:, ax]
    for ax in range(3):
        out[f"angular_momentum_rate_{'xyz'[ax]}_Nm"] = angular_rate[:, ax]
    for i, seg in enumerate(cv.SEGMENTS if segments else ()):
        for ax in range(3):
            out[f"{seg}_com_{'xyz'[ax]}_m"] = seg_com[:, i, ax]
    placements = {s: (rotation[s], origin[s]) for s in cv.SIDES}
    return pd.DataFrame(out), placements


def com_positions(pm: pin.Model, cmap: CoordinateMap, q: np.ndarray) -> np.ndarray:
    """Whole-body COM (N, 3), world frame, m, of the named coordinates ``q`` (N, n): e.g. of
    the raw pose frames, before any smoothing."""
    data = pm.createData()
    qp = cmap.to_pinocchio(np.asarray(q, float))
    return np.stack([pin.centerOfMass(pm, data, qp[k]).copy() for k in range(len(qp))])
