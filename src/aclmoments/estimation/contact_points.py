"""The total ground reaction force shared over the sole points of both feet: a small
non-negative least-squares problem per instant (:func:`split_over_sole_points`).

See "Double support" and "Centre of pressure and free moment" in the docstring of
:mod:`aclmoments.estimation.grf`.

Unknowns
    At every sole point ``i`` of a foot in contact (heel, medial and lateral forefoot, toe:
    the corners of the sole's support polygon, on the ground plane of that contact) a force
    ``f_i`` inside the linearised friction cone: ``f_i = sum_k beta_ik d_k`` with
    ``beta_ik >= 0`` over the four edges ``d_k = (+-mu, 0, 1)``, ``(0, +-mu, 1)`` of the
    friction pyramid. So ``F_z >= 0`` and friction hold at every point, and each foot's COP
    (the points' vertical forces' centroid) lies inside its sole polygon.

Equations (weighted least squares)
    * the points' forces sum to the total force ``F`` (the consistent fit's; weight
      ``1 / (FORCE_SD_BW x BW)``: met to a fraction of a newton unless the friction cone
      forbids it);
    * their moment about the COM is the rate of angular momentum ``dH_G/dt`` of the pose
      (weight ``1 / noise`` per axis: the noise of ``dH_G/dt`` measured in flight, where it
      is exactly zero, horizontal and vertical apart; without flight samples these rows are
      left out);
    * a prior on each point's force: zero mean, SD ``|F| a_i`` with the point's availability
      ``a_i = exp(-h_i / contact_height_scale_m)``, ``h_i`` its height above the lowest sole
      point in contact at that instant. A point on the ground may take the whole load; a
      point a few centimetres up takes little, and a foot hovering above the ground beside a
      planted one (a stick landing's other foot) takes almost nothing, however close its
      contact detection puts it.

    * optionally (``cop_prior_m``) a prior COP per loaded foot: the moment of its points'
      vertical forces about that point is zero, SD ``cop_prior_sd_m |F|`` (the workflow gives
      the ``foot_point`` heel-to-toe progression, ``grf.contact_cop_prior_sd_m``).

    The prior decides where the angular momentum is noisy (video), the balance of angular
    momentum where it is clean (lab). No step at a foot's touchdown or lift-off: its points'
    availability changes with their height, continuously.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import nnls

from ..physics.loads import SIDES
from ..physics.sole import SOLE_POINTS

#: Weight of the total-force rows: the points' forces sum to the total force to this many
#: body weights (SD).
FORCE_SD_BW = 1e-4
#: Below this total vertical force (body weights) the split is not solved: the force is
#: shared equally over the available points (no COP is resolvable at zero load).
MIN_SPLIT_FORCE_BW = 1e-3


def pyramid_edges(mu: float) -> np.ndarray:
    """The four edges (4, 3) of the linearised friction cone of coefficient ``mu``."""
    return np.array([[mu, 0.0, 1.0], [-mu, 0.0, 1.0], [0.0, mu, 1.0], [0.0, -mu, 1.0]])


def _skew(r: np.ndarray) -> np.ndarray:
    """The cross-product matrices (P, 3, 3) of the vectors ``r`` (P, 3): ``skew(r) f = r x f``."""
    z = np.zeros(len(r))
    return np.stack(
        [
            np.stack([z, -r[:, 2], r[:, 1]], axis=1),
            np.stack([r[:, 2], z, -r[:, 0]], axis=1),
            np.stack([-r[:, 1], r[:, 0], z], axis=1),
        ],
        axis=1,
    )


def availability(heights_m: np.ndarray, usable: np.ndarray, scale_m: float) -> np.ndarray:
    """Availability (P, N) in (0, 1] of the sole points: ``exp(-h / scale_m)`` with ``h`` the
    height of a point above the lowest ``usable`` point (P, N) bool at that instant; 0 where
    not usable."""
    h = np.where(usable, np.asarray(heights_m, float), np.inf)
    lowest = np.min(h, axis=0)
    rel = np.where(usable, h - np.where(np.isfinite(lowest), lowest, 0.0)[None, :], np.inf)
    return np.where(usable, np.exp(-np.clip(rel, 0.0, None) / scale_m), 0.0)


def _cop_prior_rows(sides: np.ndarray, points_m: np.ndarray, prior_m: dict, n_edges: int):
    """The COP prior's rows (2, M * n_edges) of each loaded foot at one instant: the moment
    of its points' vertical forces (the points ``points_m`` (M, 3) of the feet ``sides`` (M,),
    each force the sum of its ``n_edges`` pyramid edges, all with a unit vertical component)
    about the foot's prior COP ``prior_m[side]`` (3,), horizontal axes."""
    for side in SIDES:
        mine = sides == side
        if mine.any():
            lever = np.where(mine[:, None], points_m[:, :2] - prior_m[side][:2], 0.0)  # (M, 2)
            yield np.repeat(lever.T, n_edges, axis=1)


def split_over_sole_points(
    total_N: np.ndarray,
    hdot_Nm: np.ndarray | None,
    com_m: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    contact: dict[str, np.ndarray],
    floor_m: dict[str, np.ndarray],
    body_weight_N: float,
    mu: float,
    height_scale_m: float,
    hdot_noise_Nm: float | None,
    samples: np.ndarray | None = None,
    cop_prior_m: dict[str, np.ndarray] | None = None,
    cop_prior_sd_m: float = 0.0,
) -> dict:
    """Each foot's force (N, 3), COP (N, 3) and free moment (N,) from the total force
    ``total_N`` (N, 3), shared over the sole points (see the module docstring).

    ``hdot_Nm`` (N, 3): rate of angular momentum about the COM ``com_m`` (N, 3); used with
    weight ``1 / hdot_noise_Nm`` (N m; a number, or one per axis (3,); None: not used).
    ``sole[side][point]`` (N, 3): sole points; ``contact[side]`` (N,) bool: the feet that may carry
    load; ``floor_m[side]`` (N,): the ground height under each foot (the points act on it). Returns
    ``force``, ``cop``, ``free_moment`` (dicts by side), ``residual_force_N`` (N,): the norm of
    total force not carried (the friction cone), ``share`` (dict by side, (N,): each foot's
    share of the vertical force) and ``fallback`` (N,) bool: samples whose problem did not
    converge, where the vertical force is split by the prior alone (the availability squared).
    ``samples`` (N,) bool: solve only there (default: wherever a foot is in contact); elsewhere
    the outputs are zero. ``cop_prior_m[side]`` (N, 3) with ``cop_prior_sd_m`` > 0: a prior
    COP of each foot (e.g. the heel-to-toe progression of ``cop_method: foot_point``): two
    rows per loaded foot, the moment of its points' vertical forces about that point,
    ``sum_i f_iz (p_i - c)_h = 0`` with SD ``cop_prior_sd_m |F|`` (the foot's COP within
    about ``cop_prior_sd_m`` of the prior where nothing else decides).
    """
    n = len(total_N)
    points = [(s, p) for s in SIDES for p in SOLE_POINTS]
    pos = np.stack([np.asarray(sole[s][p], float) for s, p in points])  # (P, N, 3)
    usable = np.stack([np.asarray(contact[s], bool) for s, _ in points])  # (P, N)
    ground = np.stack([np.asarray(floor_m[s], float) for s, _ in points])  # (P, N)
    avail = availability(pos[:, :, 2], usable, height_scale_m)
    edges = pyramid_edges(mu)  # (4, 3)
    n_pts, n_edges = len(points), len(edges)
    force = {s: np.zeros((n, 3)) for s in SIDES}
    cop = {s: np.zeros((n, 3)) for s in SIDES}
    free = {s: np.zeros(n) for s in SIDES}
    residual = np.zeros(n)
    fallback = np.zeros(n, bool)
    noise = None if hdot_noise_Nm is None else np.broadcast_to(np.asarray(hdot_noise_Nm, float), 3)
    use_moment = hdot_Nm is not None and noise is not None and bool(np.all(noise > 0))
    f_sd = FORCE_SD_BW * body_weight_N
    side_of = np.array([s for s, _ in points])
    todo = usable.any(axis=0) if samples is None else usable.any(axis=0) & samples
    for k in np.flatnonzero(todo):
        on = np.flatnonzero(usable[:, k])
        f_total = np.asarray(total_N[k], float)
        ground_pts = pos[on, k].copy()
        ground_pts[:, 2] = ground[on, k]
        if f_total[2] < MIN_SPLIT_FORCE_BW * body_weight_N:
            betas = np.zeros((len(on), n_edges))
        else:
            block_f = np.tile(edges.T, (1, len(on)))  # (3, M*4)
            rows = [block_f / f_sd]
            rhs = [f_total / f_sd]
            if use_moment:
                arms = _skew(ground_pts - com_m[k])  # (M, 3, 3)
                block_m = np.concatenate([arms[j] @ edges.T for j in range(len(on))], axis=1)
                rows.append(block_m / noise[:, None])
                rhs.append(np.asarray(hdot_Nm[k], float) / noise)
            if cop_prior_m is not None and cop_prior_sd_m > 0:
                prior = {s: c[k] for s, c in cop_prior_m.items()}
                for row in _cop_prior_rows(side_of[on], ground_pts, prior, n_edges):
                    rows.append(row / (cop_prior_sd_m * np.linalg.norm(f_total)))
                    rhs.append(np.zeros(2))
            sd = np.linalg.norm(f_total) * np.repeat(avail[on, k], n_edges)
            rows.append(np.diag(1.0 / np.maximum(sd, 1e-12 * body_weight_N)))
            rhs.append(np.zeros(len(sd)))
            try:
                beta, _ = nnls(np.vstack(rows), np.concatenate(rhs), maxiter=50 * len(sd))
                betas = beta.reshape(len(on), n_edges)
            except RuntimeError:  # no convergence: the prior's split of the vertical force
                fallback[k] = True
                share = avail[on, k] ** 2 / np.sum(avail[on, k] ** 2)
                betas = np.repeat(share[:, None] * f_total[2] / n_edges, n_edges, axis=1)
        f_pts = betas @ edges  # (M, 3)
        residual[k] = float(np.linalg.norm(f_pts.sum(axis=0) - f_total))
        for s in SIDES:
            mine = side_of[on] == s
            if not mine.any():
                continue
            f_foot = f_pts[mine].sum(axis=0)
            force[s][k] = f_foot
            p = ground_pts[mine]
            fz = f_pts[mine, 2]
            if f_foot[2] > 1e-9 * body_weight_N:
                c = (fz[:, None] * p).sum(axis=0) / f_foot[2]
            else:
                w = avail[on[mine], k]
                c = (w[:, None] * p).sum(axis=0) / w.sum()
            cop[s][k] = c
            r = p - c
            free[s][k] = float(np.sum(r[:, 0] * f_pts[mine, 1] - r[:, 1] * f_pts[mine, 0]))
    vertical = force["left"][:, 2] + force["right"][:, 2]
    share = {
        s: np.divide(
            force[s][:, 2], vertical, out=np.zeros(n), where=vertical > 1e-9 * body_weight_N
        )
        for s in SIDES
    }
    return {
        "force": force,
        "cop": cop,
        "free_moment": free,
        "residual_force_N": residual,
        "share": share,
        "points": n_pts,
        "fallback": fallback,
    }
