"""Centre of pressure and free moment of a foot: the foot point on the heel-to-toe line
(:func:`cop_foot_point`), the weighted sole points (:func:`cop_sole_weighted`) and the balance
of angular momentum (:func:`cop_angular_momentum`), kept inside the support region
(:func:`clamp_to_support`) and averaged with the foot point by precision (:func:`fuse_cop`,
:func:`flight_hdot_noise`).

See "Centre of pressure and free moment" in the docstring of :mod:`aclmoments.estimation.grf`.
"""

from __future__ import annotations

import numpy as np

from ..physics.loads import intervals
from ..physics.sole import SOLE_POINTS


def contact_ground_heights(contact: np.ndarray, lowest_m: np.ndarray) -> np.ndarray:
    """Ground height (N,) under a foot: per contact interval, the lowest height its sole
    reaches during that interval (0 outside contact). Pose data often place the floor at
    slightly different heights from step to step; this keeps each COP at its own foot."""
    out = np.zeros(len(contact))
    for start, stop in intervals(contact):
        out[start:stop] = float(np.min(lowest_m[start:stop]))
    return out


def cop_foot_point(
    time_s: np.ndarray,
    contact: np.ndarray,
    heel: np.ndarray,
    toe: np.ndarray,
    ground_m: np.ndarray,
    start_fraction: float,
    end_fraction: float,
) -> np.ndarray:
    """COP (N, 3) moving along the heel-toe line over each contact interval, at the height
    ``ground_m`` (N,) of that contact's ground."""
    cop = np.zeros((len(time_s), 3))
    for start, stop in intervals(contact):
        span = max(time_s[stop - 1] - time_s[start], 1e-12)
        s = (time_s[start:stop] - time_s[start]) / span
        frac = start_fraction + (end_fraction - start_fraction) * s
        cop[start:stop] = heel[start:stop] + frac[:, None] * (toe[start:stop] - heel[start:stop])
    cop[:, 2] = np.where(contact, ground_m, 0.0)
    return cop


#: Where on the heel (0) to toe (1) line a contact open at the record's end bears: mid-sole,
#: where a standing foot's COP lies (0.45-0.55 of the sole in the stick-landing design).
OPEN_CONTACT_COP_FRACTION = 0.5


def hold_open_contacts(
    cop: np.ndarray,
    contact: np.ndarray,
    sole_points: dict[str, np.ndarray],
    ground_m: np.ndarray,
) -> np.ndarray:
    """The foot-point COP (N, 3) with each contact that runs to the record's end held at
    OPEN_CONTACT_COP_FRACTION of its heel-toe line (``sole_points["heel"]``,
    ``sole_points["toe"]`` (N, 3)), at its ground's height ``ground_m`` (N,): its take-off is
    not in the record, so the heel-to-toe progression, which ends at take-off, has no end to
    run to (a landing that ends standing would otherwise roll its COP to the toe by the last
    sample). Mid-sole rather than the sole-weighted COP (:func:`cop_sole_weighted`): a video
    track's sole heights and speeds move that one by centimetres (on the 50 video validation
    draws of seeds 1000-1004 the knee / ankle RMS error over 0-150 ms falls from 4.23 / 4.28
    to 4.16 / 4.06 % BW x height with it, the shipped stick landing's from 4.44 / 4.97 to
    3.52 / 4.05)."""
    n = len(contact)
    open_runs = [(a, b) for a, b in intervals(contact) if b == n]
    if not open_runs:
        return cop
    out = np.array(cop, float, copy=True)
    for a, b in open_runs:
        heel, toe = sole_points["heel"][a:b], sole_points["toe"][a:b]
        out[a:b] = heel + OPEN_CONTACT_COP_FRACTION * (toe - heel)
        out[a:b, 2] = np.asarray(ground_m, float)[a:b]
    return out


#: The forefoot's sole points: where a landing on the ball of the foot bears until the heel
#: comes down.
FOREFOOT_POINTS = ("forefoot_medial", "forefoot_lateral", "toe")
#: Height scale (m) of the forefoot points' weights in :func:`cop_forefoot_first`: a point this
#: far above the contact's ground bears e times less (that of :func:`cop_sole_weighted`).
FOREFOOT_HEIGHT_SCALE_M = 0.01
#: Heel lift (m) over which :func:`cop_forefoot_first` hands the COP from the forefoot to
#: mid-sole as the heel comes down: a few millimetres, the lab pose's noise.
FOREFOOT_HANDOVER_M = 0.005


def forefoot_landings(
    contact: np.ndarray, sole_points: dict[str, np.ndarray], lift_m: float
) -> list[tuple[int, int, int, np.ndarray]]:
    """The contacts of one foot (``contact`` (N,) bool) that begin on the forefoot, as
    :func:`cop_forefoot_first` finds them: ``(start, stop, heel_down, lift)`` with the
    contact's sample range ``start:stop``, the first sample of the heel down (``stop`` if it
    never comes down) and the heel's lift (m) over the contact (the heel point's height over
    the mean of the two forefoot points, less its median over the contact)."""
    heel_z = np.asarray(sole_points["heel"], float)[:, 2]
    fore_z = 0.5 * (
        np.asarray(sole_points["forefoot_medial"], float)[:, 2]
        + np.asarray(sole_points["forefoot_lateral"], float)[:, 2]
    )
    out = []
    for a, b in intervals(contact):
        lift = heel_z[a:b] - fore_z[a:b]
        lift = lift - np.median(lift)
        if lift[0] >= lift_m:
            down = np.flatnonzero(lift <= 0.0)
            out.append((a, b, a + (int(down[0]) if down.size else b - a), lift))
    return out


def cop_forefoot_first(
    cop: np.ndarray,
    contact: np.ndarray,
    sole_points: dict[str, np.ndarray],
    ground_m: np.ndarray,
    lift_m: float,
    time_s: np.ndarray,
    end_fraction: float,
) -> np.ndarray:
    """The foot-point COP (N, 3) with each contact that begins on the forefoot borne there
    until the heel comes down, then rolling from mid-sole.

    The heel's lift is the height of the heel point over the mean of the two forefoot points,
    less its median over the contact (the foot's flat posture on this pose, whatever the
    model's sole geometry). A contact begins on the forefoot when its first sample's lift is
    at least ``lift_m`` (the heel clearly up: a pose's flat landing stays within a centimetre
    or so). Until the first sample where the lift is back to zero (the heel down) the COP is
    ``p c_f + (1 - p) c_m`` with ``p = clip(lift / FOREFOOT_HANDOVER_M, 0, 1)``, ``c_f`` the
    forefoot points (:data:`FOREFOOT_POINTS`) weighted by ``exp(-h / FOREFOOT_HEIGHT_SCALE_M)``,
    ``h`` their height above the contact's ground ``ground_m`` (N,) (the ball of the foot or
    the toes, whichever the pose has on the ground), and ``c_m`` the mid-sole point
    (:data:`OPEN_CONTACT_COP_FRACTION` of the heel-to-toe line, where a flat foot bears).
    From the heel's coming down the COP rolls from mid-sole to ``end_fraction`` of the line
    at the contact's last sample (time ``time_s`` (N,)); a contact open at the record's end
    keeps the given COP (:func:`hold_open_contacts`: mid-sole). The heel never struck, so the
    progression's start at the heel does not apply. A heel strike or a flat landing is left as
    it is; a heel lifted later in the contact (push-off) is the progression's own. On the
    forefoot landings of the validation draws the progression alone starts at the heel, the
    foot's heel-to-forefoot length behind the truth's COP until the heel comes down."""
    out = np.array(cop, float, copy=True)
    ground = np.asarray(ground_m, float)
    t = np.asarray(time_s, float)
    heel = np.asarray(sole_points["heel"], float)
    toe = np.asarray(sole_points["toe"], float)
    fore = np.stack([np.asarray(sole_points[p], float) for p in FOREFOOT_POINTS])  # (3, N, 3)
    for a, b, k, lift in forefoot_landings(contact, sole_points, lift_m):
        frac = np.full(b - a, OPEN_CONTACT_COP_FRACTION)
        if b < len(contact) and k < b - 1:  # rolls from mid-sole to the end of the line
            s = (t[k:b] - t[k]) / (t[b - 1] - t[k])
            frac[k - a :] += (end_fraction - OPEN_CONTACT_COP_FRACTION) * s
        path = heel[a:b] + frac[:, None] * (toe[a:b] - heel[a:b])
        path[:, 2] = ground[a:b]
        if b < len(contact):
            out[a:b] = path
        h = np.clip(fore[:, a:k, 2] - ground[None, a:k], 0.0, None)
        w = np.exp(-h / FOREFOOT_HEIGHT_SCALE_M)
        on_fore = (w[:, :, None] * fore[:, a:k]).sum(axis=0) / w.sum(axis=0)[:, None]
        on_fore[:, 2] = ground[a:k]
        p = np.clip(lift[: k - a] / FOREFOOT_HANDOVER_M, 0.0, 1.0)[:, None]
        out[a:k] = p * on_fore + (1.0 - p) * path[: k - a]
    return out


def forefoot_landing_times(
    time_s: np.ndarray,
    contact: dict[str, np.ndarray],
    sole: dict[str, dict[str, np.ndarray]],
    settings,
) -> dict[str, list]:
    """By side, ``[start, heel_down]`` (s) of each contact that begins on the forefoot
    (:func:`forefoot_landings`; ``heel_down`` None where the heel never comes down): where
    the prior COP was held on the forefoot. Empty where ``settings`` (``GrfSettings``) has no
    ``forefoot_lift_m`` or a COP method that keeps the progression as it is (``foot_point``,
    ``sole_weighted``)."""
    lift_m = settings.forefoot_lift_m
    if not lift_m or settings.cop_method in ("foot_point", "sole_weighted"):
        return {}
    t = np.asarray(time_s, float)
    out = {}
    for side, on in contact.items():
        runs = forefoot_landings(on, sole[side], lift_m)
        if runs:
            out[side] = [[float(t[a]), float(t[k]) if k < b else None] for a, b, k, _ in runs]
    return out


def progression_prior(
    cop: np.ndarray,
    contact: np.ndarray,
    sole_points: dict[str, np.ndarray],
    ground_m: np.ndarray,
    forefoot_lift_m: float | None,
    time_s: np.ndarray,
    end_fraction: float,
) -> np.ndarray:
    """The foot-point progression ``cop`` (N, 3) as the prior of the other COP methods: a
    contact open at the record's end held at mid-sole (:func:`hold_open_contacts`), a contact
    that begins on the forefoot borne there until the heel comes down and rolling from
    mid-sole to ``end_fraction`` after it (:func:`cop_forefoot_first`, times ``time_s``;
    ``forefoot_lift_m`` None or 0: not)."""
    out = hold_open_contacts(cop, contact, sole_points, ground_m)
    if forefoot_lift_m:
        out = cop_forefoot_first(
            out, contact, sole_points, ground_m, forefoot_lift_m, time_s, end_fraction
        )
    return out


def cop_sole_weighted(
    contact: np.ndarray,
    sole_points: dict[str, np.ndarray],
    ground_m: np.ndarray,
    dt_s: float,
    height_scale_m: float = 0.01,
    speed_scale_m_s: float = 0.5,
) -> np.ndarray:
    """COP (N, 3) as the weighted mean of the sole points' ground projections.

    A sole point weighs ``exp(-h / height_scale_m) / (1 + (v / speed_scale_m_s)^2)`` with its
    height ``h`` above the contact's ground (``ground_m`` (N,)) and its speed ``v``: the points
    that are on the ground and at rest carry the load (heel at heel strike, forefoot at push
    off). The COP lies in the convex hull of the sole points, at the ground's height.
    """
    pts = np.stack([np.asarray(sole_points[p], float) for p in SOLE_POINTS])  # (P, N, 3)
    h = np.clip(pts[:, :, 2] - np.asarray(ground_m)[None, :], 0.0, None)
    v = np.linalg.norm(np.gradient(pts, dt_s, axis=1), axis=2)
    w = np.exp(-h / height_scale_m) / (1.0 + (v / speed_scale_m_s) ** 2)
    w = w / np.maximum(w.sum(axis=0), 1e-300)
    cop = np.einsum("pn,pnk->nk", w, pts)
    cop[:, 2] = ground_m
    cop[~np.asarray(contact, bool)] = 0.0
    return cop


def cop_angular_momentum(
    force_N: np.ndarray, hdot_Nm: np.ndarray, com_m: np.ndarray, ground_m: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """COP on the plane z = ground and free moment from ``dH_G/dt = (p - G) x F + T e_z``.

    All (N, 3) world, ``ground_m`` scalar or (N,); returns cop (N, 3) and free moment (N,).
    Requires F_z != 0.
    """
    f = np.asarray(force_N, float)
    dz = ground_m - com_m[:, 2]
    dy = (hdot_Nm[:, 0] + dz * f[:, 1]) / f[:, 2]
    dx = (dz * f[:, 0] - hdot_Nm[:, 1]) / f[:, 2]
    cop = np.stack([com_m[:, 0] + dx, com_m[:, 1] + dy, dz + com_m[:, 2]], axis=1)
    free = hdot_Nm[:, 2] - (dx * f[:, 1] - dy * f[:, 0])
    return cop, free


def fuse_cop(
    prior_m: np.ndarray, measured_m: np.ndarray, prior_sd_m: float, measured_sd_m: np.ndarray
) -> np.ndarray:
    """The precision-weighted mean (N, 3) of a prior COP (SD ``prior_sd_m``) and a measured
    one (SD ``measured_sd_m`` (N,)): ``prior + w (measured - prior)`` with
    ``w = prior_sd^2 / (prior_sd^2 + measured_sd^2)``. Both inside a convex support region
    keeps the mean inside it."""
    var = np.square(np.asarray(measured_sd_m, float))
    w = prior_sd_m**2 / (prior_sd_m**2 + var)
    prior = np.asarray(prior_m, float)
    return prior + w[:, None] * (np.asarray(measured_m, float) - prior)


def runs_within(mask: np.ndarray) -> list[tuple[int, int]]:
    """The runs of ``mask`` (N,) bool as index ranges (a, b) of its True samples alone (the
    contacts of :func:`fit_cop_offset`, given the samples of ``mask``)."""
    runs, start = [], 0
    for a, b in intervals(mask):
        runs.append((start, start + b - a))
        start += b - a
    return runs


def fit_cop_offset(
    prior_m: np.ndarray,
    measured_m: np.ndarray,
    weight: np.ndarray,
    runs: list[tuple[int, int]],
    order: int,
    prior_sd_m: float,
) -> np.ndarray:
    """The prior COP path (K, 3) plus a smooth horizontal offset fitted in time to the
    measured one: over each run ``(a, b)`` of the K samples (one contact), a polynomial of
    ``order`` in the run's time (scaled to -1..1) per horizontal axis, by weighted least
    squares on ``measured - prior`` (weights (K,), the measured COP's precision, 1/m^2), its
    coefficients with the prior SD ``prior_sd_m`` (m) about zero. Runs of fewer than three
    samples keep the prior. A per-sample average (:func:`fuse_cop`) leaves the measured COP's
    noise in every sample; the fit pools it over the contact, so a noisy rate of angular
    momentum still moves the COP path where its whole contact says so."""
    out = np.array(prior_m, float, copy=True)
    offset = np.asarray(measured_m, float)[:, :2] - out[:, :2]
    w = np.asarray(weight, float)
    for a, b in runs:
        if b - a < 3:
            continue
        tau = np.linspace(-1.0, 1.0, b - a)
        basis = np.stack([tau**k for k in range(order + 1)], axis=1)
        normal = basis.T @ (basis * w[a:b, None]) + np.eye(order + 1) / prior_sd_m**2
        coef = np.linalg.solve(normal, basis.T @ (offset[a:b] * w[a:b, None]))
        out[a:b, :2] += basis @ coef
    return out


#: Fewest flight samples for a noise estimate of the rate of angular momentum.
MIN_FLIGHT_SAMPLES = 20


def flight_hdot_noise(hdot_Nm: np.ndarray, flight: np.ndarray) -> float | None:
    """The noise (N m) of the horizontal rate of angular momentum about the COM: in flight it
    is exactly zero, so what the kinematics show there is their error (robust SD, 1.4826
    times the median absolute value, of the x and y components pooled). None with fewer
    than MIN_FLIGHT_SAMPLES flight samples."""
    values = np.asarray(hdot_Nm, float)[np.asarray(flight, bool), :2].ravel()
    if values.size < 2 * MIN_FLIGHT_SAMPLES:
        return None
    return float(1.4826 * np.median(np.abs(values)))


def flight_hdot_noise_axes(hdot_Nm: np.ndarray, flight: np.ndarray) -> np.ndarray | None:
    """The noise (3,), N m, of the rate of angular momentum about the COM: the horizontal
    components' pooled (:func:`flight_hdot_noise`) and the vertical one's own (robust SD
    over the flight samples, where it is exactly zero). None with fewer than
    MIN_FLIGHT_SAMPLES flight samples."""
    horizontal = flight_hdot_noise(hdot_Nm, flight)
    if horizontal is None:
        return None
    vertical = np.asarray(hdot_Nm, float)[np.asarray(flight, bool), 2]
    return np.array([horizontal, horizontal, float(1.4826 * np.median(np.abs(vertical)))])


def clamp_to_support(
    cop: np.ndarray, polygons: np.ndarray, mask: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Keep the COP (N, 3) inside the convex support polygons (N, K, 2) where ``mask``: a COP
    outside its polygon moves to the polygon's nearest boundary point. Returns the COP and
    the flags (N,) of the moved samples."""
    out = np.array(cop, float, copy=True)
    active = np.zeros(len(out), bool)
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return out, active
    poly = np.asarray(polygons, float)[idx]  # (M, K, 2)
    point = out[idx, :2][:, None, :]  # (M, 1, 2)
    edges = np.roll(poly, -1, axis=1) - poly
    rel = point - poly
    cross = edges[..., 0] * rel[..., 1] - edges[..., 1] * rel[..., 0]
    inside = np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)
    # The nearest point of every edge; the nearest of those.
    t = np.clip(
        np.sum(rel * edges, axis=2) / np.maximum(np.sum(edges * edges, axis=2), 1e-300), 0.0, 1.0
    )
    candidates = poly + t[..., None] * edges  # (M, K, 2)
    dist = np.linalg.norm(point - candidates, axis=2)
    nearest = candidates[np.arange(len(idx)), np.argmin(dist, axis=1)]
    moved = ~inside
    out[idx[moved], :2] = nearest[moved]
    active[idx[moved]] = True
    return out, active
