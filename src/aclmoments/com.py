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

from . import conventions as cv
from .columns import column_stack
from .engines import CoordinateMap
from .pose import coordinate_columns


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
    data = pm.createData()
    qp, vp, ap = cmap.to_pinocchio(q), cmap.to_pinocchio(v), cmap.to_pinocchio(a)
    n = len(time_s)
    com = np.empty((n, 3, 3))
    momentum = np.empty((n, 2, 3))
    seg_com = np.empty((n, len(cv.SEGMENTS), 3))
    joints = [body_joint[s] for s in cv.SEGMENTS]
    levers = [pm.inertias[j].lever for j in joints]
    for k in range(n):
        pin.centerOfMass(pm, data, qp[k], vp[k], ap[k])
        com[k] = (data.com[0], data.vcom[0], data.acom[0])
        pin.computeCentroidalMomentumTimeVariation(pm, data, qp[k], vp[k], ap[k])
        momentum[k] = (data.hg.angular, data.dhg.angular)
        for i, (j, lever) in enumerate(zip(joints, levers, strict=True)):
            seg_com[k, i] = data.oMi[j].act(lever)
    out = {"time_s": np.asarray(time_s, float)}
    for i, suffix in enumerate(("_m", "_m_s", "_m_s2")):
        for ax in range(3):
            out[f"com_{'xyz'[ax]}{suffix}"] = com[:, i, ax]
    for ax in range(3):
        out[f"angular_momentum_{'xyz'[ax]}_kg_m2_s"] = momentum[:, 0, ax]
    for ax in range(3):
        out[f"angular_momentum_rate_{'xyz'[ax]}_Nm"] = momentum[:, 1, ax]
    for i, seg in enumerate(cv.SEGMENTS):
        for ax in range(3):
            out[f"{seg}_com_{'xyz'[ax]}_m"] = seg_com[:, i, ax]
    return pd.DataFrame(out)[com_columns()]


def com_positions(pm: pin.Model, cmap: CoordinateMap, q: np.ndarray) -> np.ndarray:
    """Whole-body COM (N, 3), world frame, m, of the named coordinates ``q`` (N, n): e.g. of
    the raw pose frames, before any smoothing."""
    data = pm.createData()
    qp = cmap.to_pinocchio(np.asarray(q, float))
    return np.stack([pin.centerOfMass(pm, data, qp[k]).copy() for k in range(len(qp))])
