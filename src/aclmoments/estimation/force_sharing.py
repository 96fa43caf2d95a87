"""The total ground reaction force shared between the feet: the friction cone of a foot
(:func:`friction_clip`), the double-support share (:func:`share_forces`, the lever rule with
:func:`contact_envelope` or the ramp rule) and the support point of the lean prior
(:func:`support_point`).

See "Double support" in the docstring of :mod:`aclmoments.estimation.grf`.
"""

from __future__ import annotations

import numpy as np

from ..physics.loads import SIDES, intervals

#: The lever rule's smallest foot-to-COM distance (m): a foot right under the COM.
LEVER_MIN_DISTANCE_M = 0.01


def friction_clip(force_N: np.ndarray, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """Keep a foot's force inside the friction cone: ``F_z >= 0`` and ``|F_h| <= mu F_z``.

    The horizontal part is scaled down onto the cone (its direction kept); a negative vertical
    force becomes zero (and so does the horizontal part). Returns the force and the flags of
    the changed samples.
    """
    f = np.asarray(force_N, float).copy()
    fz = f[:, 2]
    horizontal = np.linalg.norm(f[:, :2], axis=1)
    limit = mu * np.clip(fz, 0.0, None)
    clipped = (fz < 0) | (horizontal > limit * (1.0 + 1e-12))
    scale = np.where(horizontal > limit, limit / np.maximum(horizontal, 1e-300), 1.0)
    f[:, :2] *= scale[:, None]
    f[:, 2] = np.clip(fz, 0.0, None)
    return f, clipped


def contact_envelope(contact: np.ndarray, ramp_samples: int) -> np.ndarray:
    """A foot's contact as a weight (N,) in [0, 1]: 1 inside each contact interval, rising
    from 0 as ``0.5 (1 - cos)`` over its first ``ramp_samples`` and falling likewise over its
    last ones (an interval that starts or ends with the trial has no ramp there); 0 outside."""
    out = np.zeros(len(contact))
    n_all = len(contact)
    k = max(1, int(ramp_samples))
    for a, b in intervals(contact):
        i = np.arange(a, b, dtype=float)
        rise = np.ones_like(i) if a == 0 else np.minimum(1.0, (i - a + 1) / k)
        fall = np.ones_like(i) if b == n_all else np.minimum(1.0, (b - i) / k)
        out[a:b] = 0.5 * (1.0 - np.cos(np.pi * np.minimum(rise, fall)))
    return out


def share_forces(
    total_N: np.ndarray,
    contact: dict[str, np.ndarray],
    lever_distance_m: dict[str, np.ndarray] | None = None,
    ramp_samples: int = 1,
) -> tuple[dict, np.ndarray]:
    """Per-foot forces and the double-support flag.

    ``lever_distance_m`` given (``double_support: lever``): each foot's weight is its contact
    envelope (:func:`contact_envelope`, ``ramp_samples`` long ramps) over its horizontal
    distance to the COM (``lever_distance_m[side]`` (N,), at least ``LEVER_MIN_DISTANCE_M``),
    and its share is its weight over the sum: the lever rule of a body resting on two
    supports (the share of each foot is the other's distance over the sum of both), entered
    and left smoothly. A foot alone in contact carries the whole force; a swing foot that
    passes near the ground far from the COM takes little.

    Without it (``double_support: ramp``), over each double-support interval the left foot's
    share goes linearly from its share just before the interval to its share just after it
    (1 if only the left foot is down, 0 if only the right one, 0.5 if both or neither): a
    transfer from one foot to the other. When the same single foot is down before and after
    (the other foot touches briefly), the visiting foot's share rises and falls as
    ``0.5 sin(pi s)`` instead, so neither foot's force steps at the ends of the interval.
    """
    both = contact["left"] & contact["right"]
    n_all = len(both)
    share = {s: contact[s].astype(float) for s in SIDES}
    if lever_distance_m is not None:
        weight = {
            s: contact_envelope(contact[s], ramp_samples)
            / np.maximum(np.asarray(lever_distance_m[s], float), LEVER_MIN_DISTANCE_M)
            for s in SIDES
        }
        total = weight["left"] + weight["right"]
        ok = both & (total > 0)  # the envelope is positive on every contact sample
        share["left"][ok] = weight["left"][ok] / total[ok]
        share["right"][ok] = weight["right"][ok] / total[ok]
        forces = {s: total_N * share[s][:, None] for s in SIDES}
        return forces, both

    def left_share(index: int) -> float:
        if index < 0 or index >= n_all:
            return 0.5
        left, right = bool(contact["left"][index]), bool(contact["right"][index])
        return 1.0 if left and not right else 0.0 if right and not left else 0.5

    for start, stop in intervals(both):
        n = stop - start
        s = np.linspace(0.0, 1.0, n + 2)[1:-1]
        a, b = left_share(start - 1), left_share(stop)
        if a == b and a in (0.0, 1.0):
            ramp_left = a + (0.5 - a) * np.sin(np.pi * s)
        else:
            ramp_left = a + (b - a) * s
        share["left"][start:stop] = ramp_left
        share["right"][start:stop] = 1.0 - ramp_left
    forces = {s: total_N * share[s][:, None] for s in SIDES}
    return forces, both


def foot_midpoints(
    sole: dict[str, dict[str, np.ndarray]], com_m: np.ndarray
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per foot: the midpoint (N, 3) of heel and toe and its horizontal distance (N,) to the
    COM, the lever arm of the double-support rules."""
    out = {}
    for s in SIDES:
        mid = 0.5 * (np.asarray(sole[s]["heel"]) + np.asarray(sole[s]["toe"]))
        out[s] = mid, np.linalg.norm(mid[:, :2] - np.asarray(com_m)[:, :2], axis=1)
    return out


def support_point(
    sole: dict[str, dict[str, np.ndarray]],
    contact: dict[str, np.ndarray],
    com_m: np.ndarray,
    ground_m: float,
) -> np.ndarray:
    """The point (N, 3) the ground force acts through when no better COP is known: the
    midpoint of heel and toe of the foot in contact on the ground, in double support the
    feet's midpoints weighted by the lever rule (each by the inverse of its horizontal
    distance to the COM); the COM's ground projection where no foot is down."""
    weights, points = [], []
    for s, (mid, dist) in foot_midpoints(sole, com_m).items():
        weights.append(np.asarray(contact[s], float) / np.maximum(dist, LEVER_MIN_DISTANCE_M))
        points.append(mid)
    total = weights[0] + weights[1]
    out = np.column_stack([com_m[:, 0], com_m[:, 1], np.full(len(com_m), ground_m)])
    on = total > 0
    out[on, :2] = (
        weights[0][on, None] * points[0][on, :2] + weights[1][on, None] * points[1][on, :2]
    ) / total[on, None]
    return out
