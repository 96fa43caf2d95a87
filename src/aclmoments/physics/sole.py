"""The sole points of the feet: their names and their world trajectories over a motion.

The heel, the toe tip and the medial and lateral forefoot of each foot are MJCF sites of the
body model (:mod:`aclmoments.physics.bodymodel`). Contact detection, the centre of pressure, the
truth's checks and the figures read them from here, so that none of those depends on the
load estimator's code.
"""

from __future__ import annotations

import numpy as np

from ..conventions import SIDES

#: Sole points of a foot, in the order of the polygon they span on the ground.
SOLE_POINTS = ("heel", "forefoot_medial", "toe", "forefoot_lateral")


def sole_trajectories(mj, cmap, q: np.ndarray) -> tuple[dict, dict, float]:
    """Sole points (side -> point -> (N, 3)) and foot frames (side -> (position (N, 3),
    rotation (N, 3, 3))) of the model ``mj`` (MuJoCo) over the named coordinates ``q``
    (N, n), world frame, and the model's total mass (kg)."""
    from .engines import site_and_body_trajectories

    names = tuple(f"{s}_{p}" for s in SIDES for p in SOLE_POINTS)
    sites, bodies = site_and_body_trajectories(
        mj, cmap, q, sites=names, bodies=tuple(f"{s}_foot" for s in SIDES)
    )
    sole = {s: {p: sites[f"{s}_{p}"] for p in SOLE_POINTS} for s in SIDES}
    feet = {s: bodies[f"{s}_foot"] for s in SIDES}
    return sole, feet, float(sum(mj.body_mass))


def sole_points(mj, placements: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict:
    """Sole points (side -> point -> (N, 3), world frame) on the feet placed at
    ``placements`` (side -> (rotation (N, 3, 3), origin (N, 3)) of the foot body, e.g. from
    :func:`aclmoments.physics.com.com_pass`): the MJCF sites of the foot in its body frame."""
    sole = {}
    for s in SIDES:
        foot = mj.body(f"{s}_foot").id
        rotation, origin = placements[s]
        sole[s] = {}
        for point in SOLE_POINTS:
            site = mj.site(f"{s}_{point}").id
            if int(mj.site_bodyid[site]) != foot:
                raise ValueError(f"site {s}_{point} is not on the {s} foot")
            local = np.asarray(mj.site_pos[site], float)
            sole[s][point] = origin + np.einsum("kij,j->ki", rotation, local)
    return sole


def lowest_sole_height(points: dict[str, np.ndarray]) -> np.ndarray:
    """Height (N,) of the lowest of a foot's sole points ``points[name]`` (N, 3) at each
    sample."""
    return np.min(np.stack([np.asarray(points[p])[:, 2] for p in SOLE_POINTS]), axis=0)
