"""Ground reaction force and centre of pressure from whole-body kinematics (Newton's second law).

Total force
    ``estimator: consistent`` (default): :func:`consistent_grf`, a fit of the COM of the raw
    pose frames under the laws of motion (ballistic in flight, ``F_z >= 0``, no step at IC),
    its roughness weight configured or chosen by generalised cross-validation, relieved over
    the first ``consistent_impact_s`` of each contact (the impact transient), and the
    horizontal force drawn toward the lean prior (a force from the support point through the
    COM) with ``lean_weight``; the injured foot's stance ends by force and height, refined on
    the fitted force, or (``takeoff: fit``, and wherever force and height leave the stance
    open to the end of the record) where the COM path turns ballistic
    (:func:`consistent_takeoff`).
    ``estimator: newton_filtered`` (the paper's):
    ``F = M (a_G - g)`` with the whole-body COM acceleration ``a_G`` and ``g = (0, 0, -9.81)``
    m/s^2. In flight the same expression is the kinematic error (a perfect flight phase gives
    zero); it is reported by :func:`flight_check`, and the force applied in flight is zero.

Contact phases
    Per foot, from its four sole points (heel, toe, medial and lateral forefoot): the foot is in
    contact where at least one of them is both within ``height_threshold_m`` of the ground and
    slower than ``speed_threshold_m_s`` (a heel strike touches with the heel, a push-off ends
    on the toe); contact intervals shorter than ``min_contact_s`` are dropped, gaps shorter than
    ``min_gap_s`` filled. The ground height is ``ground_height_m`` or, when not given, the
    ``GROUND_PERCENTILE`` th percentile over the trial of the lowest sole point of both feet.
    For the injured foot, a given initial contact (IC) time starts its first contact and a
    given end time ends it (else the end is detected). IC is the start of the injured foot's
    first contact. IC is known to a pose frame (the first frame with the foot down), so the
    stance starts ``ic_lead_frames`` pose frames before it: the contact began after the last
    frame seen in flight, and the consistent fit places the onset of force inside that
    interval. Times after IC stay relative to the given IC.

Double support
    ``double_support: lever`` (the workflow's default): each foot's weight is its contact
    envelope (rising and falling over ``share_ramp_s`` at the ends of its contact) over its
    horizontal distance to the COM, and its share of the total force is its weight over the
    sum: the lever rule of a body on two supports, entered and left without a step. A swing
    foot that passes near the ground far from the COM takes little.
    ``double_support: ramp``: over each double-support interval the share of the foot that
    was in contact before falls from 1 to 0 and the other foot's share rises from 0 to 1
    (both shares 0.5 if both feet touched down together); a foot that touches down briefly
    while the other stays takes a share rising and falling as ``0.5 sin(pi s)``.
    Both in :func:`share_forces`; samples are flagged ``double_support``.

Centre of pressure and free moment (per case)
    The COP lies at the height of the contact's ground: the lowest height the foot's sole
    reaches during that contact interval.
    ``foot_point``: the COP moves from a point of the heel-to-toe line at
    ``cop_start_fraction`` to one at ``cop_end_fraction`` (0 = heel, 1 = toe), linearly in time
    over each contact interval; no free moment.
    ``angular_momentum`` (the workflow's default): in single support the COP on the ground
    plane and the free moment solve ``dH_G/dt = (r_cop - r_G) x F + T e_z`` (three equations,
    three unknowns); when the vertical force is below ``min_vertical_force_bw`` body weights
    the method falls back to ``foot_point`` (flag ``cop_fallback``). The COP is then kept
    inside the foot's support region (the quadrilateral of its sole points projected on the
    ground): outside it is moved to the nearest point of the region (flag
    ``cop_bound_active``). With ``cop_prior_sd_m > 0`` it is then averaged with the
    ``foot_point`` COP by precision (:func:`fuse_cop`): the foot point has that SD, the
    angular-momentum COP the noise of ``dH_G/dt`` (measured in flight, where it is zero:
    :func:`flight_hdot_noise`) over ``F_z``, so a noisy pose leans on the foot point and a
    clean one on the balance of angular momentum. The free moment is recomputed with that
    COP and kept within ``free_moment_limit_m F_z`` (the torsional friction of a sole; flag
    ``free_moment_clipped``). Double support uses ``foot_point`` for each foot.
    ``sole_weighted``: the mean of the sole points weighted by nearness to the ground and
    rest (:func:`cop_sole_weighted`); no free moment.

Heading frame
    Vertical is world z; anterior the horizontal COM velocity direction at IC (the mean
    horizontal COM velocity when the case has no IC); medial points from the injured foot
    toward the midline: ``e_z x anterior`` (the body's left) for a right injured leg, its
    opposite for a left one.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
import pandas as pd

from . import conventions as cv
from .columns import column_stack
from .conventions import G_M_S2
from .loads import SIDES, FootLoads, intervals
from .sole import SOLE_POINTS

GRAVITY = cv.GRAVITY_M_S2
#: Ground height when not configured: this percentile of the lowest sole point of both feet
#: over the trial (robust to the few samples that filter edges or noise push lower).
GROUND_PERCENTILE = 5.0
#: With a given IC the ground height is the injured foot's over this long after IC (s).
GROUND_STANCE_S = 0.1
#: A detected contact of the injured foot that starts this long after its stance's force and
#: height end is its next step; closer, it is the same stance broken by pose noise (s).
NEXT_STEP_GAP_S = 0.05
#: GRF estimators: the paper's M (a_G - g) of the filtered kinematics, and the dynamically
#: consistent fit of the COM trajectory (:func:`consistent_grf`).
ESTIMATORS = ("newton_filtered", "consistent")
COP_METHODS = ("foot_point", "angular_momentum", "sole_weighted")
#: How double support shares the total force (:func:`share_forces`).
DOUBLE_SUPPORT_RULES = ("lever", "ramp")
#: The lever rule's smallest foot-to-COM distance (m): a foot right under the COM.
LEVER_MIN_DISTANCE_M = 0.01


@dataclass(frozen=True)
class GrfSettings:
    """Contact detection, COP and estimator settings (see the module docstring and
    config/README.md). Built from the ``grf`` keys a case reads (:func:`from_config`); the
    defaults are the config schema's alone (``aclmoments.pipeline.settings.
    schema_defaults``). A key the case does not read (a setting of another method) is None,
    so that reading it fails instead of taking a value nobody configured."""

    height_threshold_m: float | None
    speed_threshold_m_s: float | None
    min_contact_s: float | None
    min_gap_s: float | None
    ground_height_m: float | None
    cop_method: str | None
    cop_start_fraction: float | None
    cop_end_fraction: float | None
    min_vertical_force_bw: float | None
    stance_end_force_bw: float | None
    stance_rise_m: float | None
    stance_force_window_s: float | None
    friction_mu: float | None
    estimator: str | None
    consistent_knot_s: float | None
    consistent_smoothing: float | str | None
    ic_peak_window_s: float | None
    takeoff: str | None
    double_support: str | None
    share_ramp_s: float | None
    ic_lead_frames: float | None
    free_moment_limit_m: float | None
    cop_prior_sd_m: float | None
    lean_weight: float | None
    consistent_impact_s: float | None
    consistent_impact_relief: float | None

    @classmethod
    def from_config(cls, config_grf: dict, cop_method: str | None = None) -> GrfSettings:
        """From the ``grf`` keys of a case (a case's own ``cop_method`` wins); keys that are
        not settings of the estimator (``by_quality``, the measured force's) are ignored."""
        names = [f.name for f in fields(cls)]
        values = {k: config_grf.get(k) for k in names}
        values["cop_method"] = cop_method or config_grf.get("cop_method")
        return cls(**values)


# --------------------------------------------------------------------------------------------
# Contact phases
# --------------------------------------------------------------------------------------------


def clean_mask(mask: np.ndarray, dt_s: float, min_on_s: float, min_off_s: float) -> np.ndarray:
    """Fill gaps shorter than ``min_off_s``, then drop runs shorter than ``min_on_s``."""
    out = np.asarray(mask, bool).copy()
    for start, stop in intervals(~out):
        if start > 0 and stop < len(out) and (stop - start) * dt_s < min_off_s:
            out[start:stop] = True
    for start, stop in intervals(out):
        if (stop - start) * dt_s < min_on_s:
            out[start:stop] = False
    return out


def detect_contact(
    heights_m: np.ndarray,
    speeds_m_s: np.ndarray,
    ground_m: float,
    dt_s: float,
    settings: GrfSettings,
) -> np.ndarray:
    """Contact of one foot: some sole point is both near the ground and slow.

    ``heights_m`` and ``speeds_m_s`` (P, N): height and speed of each of the P sole points.
    """
    near = (np.asarray(heights_m) - ground_m) < settings.height_threshold_m
    slow = np.asarray(speeds_m_s) < settings.speed_threshold_m_s
    return clean_mask(np.any(near & slow, axis=0), dt_s, settings.min_contact_s, settings.min_gap_s)


def contact_phases(
    time_s: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    injured_side: str,
    settings: GrfSettings,
    ic_time_s: float | None = None,
    contact_end_s: float | None = None,
    newton_fz_N: np.ndarray | None = None,
    body_weight_N: float | None = None,
) -> tuple[dict[str, np.ndarray], dict]:
    """Contact masks of both feet and what decided them.

    ``sole[side][point]`` (N, 3): world positions of the sole points over time. With
    ``newton_fz_N`` (the vertical Newton force ``M (a_G - g)_z``, N) and ``body_weight_N`` the
    injured foot's stance is one interval: from IC (given, else the start of its first detected
    contact) to the given end, else to :func:`stance_end` (force or height, with hysteresis).
    """
    dt = float(np.median(np.diff(time_s)))
    heights = {s: np.stack([sole[s][p][:, 2] for p in SOLE_POINTS]) for s in SIDES}
    speeds = {
        s: np.stack(
            [np.linalg.norm(np.gradient(sole[s][p], dt, axis=0), axis=1) for p in SOLE_POINTS]
        )
        for s in SIDES
    }
    lowest = np.min(np.concatenate([heights[s] for s in SIDES]), axis=0)
    if settings.ground_height_m is not None:
        ground, ground_source = float(settings.ground_height_m), "config"
    elif ic_time_s is not None:
        # The floor is where the injured foot stands: the median of its lowest sole point
        # over the first GROUND_STANCE_S after the given IC (robust to the filter's edges
        # and to a foot that pose error puts below the floor elsewhere).
        first = (time_s >= ic_time_s - 1e-9) & (time_s <= ic_time_s + GROUND_STANCE_S)
        ground = float(np.median(np.min(heights[injured_side][:, first], axis=0)))
        ground_source = (
            f"median of the injured foot's lowest sole point over {GROUND_STANCE_S:g} s after IC"
        )
    else:
        ground = float(np.percentile(lowest, GROUND_PERCENTILE))
        ground_source = f"{GROUND_PERCENTILE:g}th percentile of the lowest sole point"
    contact = {s: detect_contact(heights[s], speeds[s], ground, dt, settings) for s in SIDES}
    info = {"ground_height_m": ground, "ground_height_source": ground_source}
    if newton_fz_N is not None and body_weight_N is not None:
        runs = intervals(contact[injured_side])
        if ic_time_s is not None:
            i0 = int(np.searchsorted(time_s, ic_time_s - 1e-9))
        elif runs:
            i0 = runs[0][0]
        else:
            i0 = None
        if i0 is not None:
            lowest_inj = np.min(heights[injured_side], axis=0)
            if contact_end_s is not None:
                i1, end_source = int(np.searchsorted(time_s, contact_end_s + 1e-9)), "cases sheet"
            else:
                i1, end_source = stance_end(
                    i0,
                    np.asarray(newton_fz_N, float),
                    lowest_inj - ground,
                    dt,
                    body_weight_N,
                    settings,
                )
            mask = contact[injured_side].copy()
            mask[:] = False
            # Detected contacts of the injured foot before IC and after the stance stay
            # (earlier and later steps).
            gap = max(1, int(round(settings.min_gap_s / dt)))
            for a, b in intervals(contact[injured_side]):
                if b <= i0 - gap or a >= i1 + gap:
                    mask[a:b] = True
            mask[i0:i1] = True
            contact[injured_side] = mask
            info["stance_indices"] = [int(i0), int(i1)]
            info["contact_end_source"] = end_source
            info["stance_rule"] = (
                f"one interval from IC; ends where the Newton vertical force stays below "
                f"{settings.stance_end_force_bw:g} BW for {settings.min_gap_s:g} s or the "
                f"lowest sole point rises {settings.stance_rise_m:g} m above the ground"
            )
        if ic_time_s is not None:
            info["ic_source"] = "cases sheet"
    elif ic_time_s is not None:
        near = clean_mask(
            np.any(heights[injured_side] - ground < settings.height_threshold_m, axis=0),
            dt,
            settings.min_contact_s,
            settings.min_gap_s,
        )
        contact[injured_side], end_source = _contact_from_ic(
            time_s, contact[injured_side], ic_time_s, contact_end_s, dt, near
        )
        info["ic_source"] = "cases sheet"
        info["contact_end_source"] = end_source
    runs = intervals(contact[injured_side])
    if ic_time_s is None:
        info["ic_source"] = "detected" if runs else "none: the injured foot never touches"
    info["ic_time_s"] = (
        float(ic_time_s) if ic_time_s is not None else float(time_s[runs[0][0]]) if runs else None
    )
    info["ic_index"] = (
        int(np.searchsorted(time_s, info["ic_time_s"] - 1e-9))
        if info["ic_time_s"] is not None
        else None
    )
    info["contact_intervals_s"] = {
        s: [[float(time_s[a]), float(time_s[b - 1])] for a, b in intervals(contact[s])]
        for s in SIDES
    }
    return contact, info


def stance_end(
    i0: int,
    newton_fz_N: np.ndarray,
    lowest_above_ground_m: np.ndarray,
    dt_s: float,
    body_weight_N: float,
    settings: GrfSettings,
) -> tuple[int, str]:
    """End (exclusive index) of a stance that starts at ``i0``, and what ended it.

    Hysteresis: the stance started on the foot's position (or a given IC) and ends only on
    force or height: the first sample, at least ``min_contact_s`` after IC, from which the
    vertical Newton force, averaged over a centred window of ``stance_force_window_s``, stays
    below ``stance_end_force_bw`` body weights for ``min_gap_s``, or at which the lowest sole
    point is ``stance_rise_m`` above the ground. Sole speed plays no part (video noise makes
    soles "move"); the average keeps the noise of a differentiated video COM from ending it.
    """
    n = len(newton_fz_N)
    first = min(n, i0 + max(1, int(round(settings.min_contact_s / dt_s))))
    hold = max(1, int(round(settings.min_gap_s / dt_s)))
    width = max(1, int(round(settings.stance_force_window_s / dt_s)) | 1)
    fz = np.asarray(newton_fz_N, float)
    padded = np.pad(fz, width // 2, mode="edge")
    mean = np.convolve(padded, np.ones(width) / width, mode="valid")
    low = mean < settings.stance_end_force_bw * body_weight_N
    risen = np.asarray(lowest_above_ground_m) > settings.stance_rise_m
    # run length of `low` from each sample on
    run = np.zeros(n + 1, int)
    for i in range(n - 1, -1, -1):
        run[i] = run[i + 1] + 1 if low[i] else 0
    for i in range(first, n):
        if risen[i]:
            return i, "detected: the foot rises"
        if run[i] >= min(hold, n - i):
            return i, "detected: the vertical force falls below the threshold"
    return n, "end of the trial"


def refine_stance_end(
    stance: np.ndarray, fitted_fz_N: np.ndarray, threshold_N: float
) -> int | None:
    """Index where the (last) stance interval of ``stance`` ends by the fitted vertical force:
    the first sample after the force's peak in that interval from which it stays below
    ``threshold_N`` to the interval's end; None if it never does (or the interval is the
    trial's end with force still on)."""
    runs = intervals(stance)
    if not runs:
        return None
    a, b = runs[-1]
    fz = np.asarray(fitted_fz_N)[a:b]
    k = int(np.argmax(fz))
    above = np.flatnonzero(fz[k:] >= threshold_N)
    end = a + k + (int(above[-1]) + 1 if above.size else 0)
    return end if end < b else None


def _contact_from_ic(
    time_s: np.ndarray,
    detected: np.ndarray,
    ic_time_s: float,
    contact_end_s: float | None,
    dt: float,
    near: np.ndarray | None = None,
) -> tuple[np.ndarray, str]:
    """The injured foot's contact with a given IC: from IC to the given end, or to the end of
    the detected contact that overlaps the first 100 ms after IC; where noisy kinematics make
    the sole too fast for the speed criterion, to the end of the first run of ``near`` (a sole
    point near the ground, height alone) that overlaps that window. Detected contact just
    before IC that runs into it is replaced by the given IC. Returns the mask and how the end
    was found."""
    i0 = int(np.searchsorted(time_s, ic_time_s - 1e-9))
    source = "cases sheet"
    if contact_end_s is not None:
        i1 = int(np.searchsorted(time_s, contact_end_s + 1e-9))
    else:
        window = int(np.searchsorted(time_s, ic_time_s + 0.1))
        runs = [(a, b) for a, b in intervals(detected) if b > i0 and a < window]
        source = "detected"
        if not runs and near is not None:
            runs = [(a, b) for a, b in intervals(near) if b > i0 and a < window]
            source = "detected from sole height alone (the sole is never slow)"
        if not runs:
            raise ValueError(
                f"initial contact is given at {ic_time_s} s but no foot contact is detected in "
                "the 100 ms after it; give contact_end_s in the cases sheet or check the "
                "contact thresholds"
            )
        i1 = runs[0][1]
    out = detected.copy()
    for a, b in intervals(detected):
        if a < i0 <= b:  # a detected run leading into IC
            out[a:i0] = False
        if a < i1 < b and b > i0:  # a detected run going on past the given end
            out[i1:b] = False
    out[i0:i1] = True
    return out, source


# --------------------------------------------------------------------------------------------
# Forces
# --------------------------------------------------------------------------------------------


def total_grf(mass_kg: float, com_acc_m_s2: np.ndarray) -> np.ndarray:
    """``M (a_G - g)`` (N, 3), newtons, world frame."""
    return mass_kg * (np.asarray(com_acc_m_s2, float) - GRAVITY)


def _hat_basis(time_s: np.ndarray, knots_s: np.ndarray) -> np.ndarray:
    """Piecewise-linear (hat) functions of the (increasing) knots evaluated on ``time_s``
    inside ``[knots_s[0], knots_s[-1]]``: (N, K)."""
    knots = np.asarray(knots_s, float)
    t = np.asarray(time_s, float)
    basis = np.zeros((len(t), len(knots)))
    i = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    w = (t - knots[i]) / (knots[i + 1] - knots[i])
    rows = np.arange(len(t))
    basis[rows, i] = 1.0 - w
    basis[rows, i + 1] = w
    return basis


def _interp_rows(x_new: np.ndarray, x: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``np.interp`` of every column of ``values`` (N, K) from ``x`` (N,) to ``x_new``."""
    i = np.clip(np.searchsorted(x, x_new, side="right") - 1, 0, len(x) - 2)
    w = np.clip((x_new - x[i]) / (x[i + 1] - x[i]), 0.0, 1.0)[:, None]
    return values[i] * (1.0 - w) + values[i + 1] * w


def _double_integral(time_s: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Double cumulative trapezoid integral of the columns of ``f`` (N, K) from time_s[0]."""
    dt = np.diff(time_s)[:, None]
    first = np.vstack([np.zeros((1, f.shape[1])), np.cumsum(0.5 * (f[1:] + f[:-1]) * dt, axis=0)])
    return np.vstack(
        [np.zeros((1, f.shape[1])), np.cumsum(0.5 * (first[1:] + first[:-1]) * dt, axis=0)]
    )


#: Below this penalty weight per fitted sample the bounded fit is not solved through its
#: normal equations (squaring the design's condition number), only by bounded least squares.
NORMAL_EQUATIONS_MIN_WEIGHT = 1e-6


def _penalised_solve(design, d2, target, lam, lower):
    """argmin |design x - target|^2 + lam |d2 x|^2 subject to x >= lower (elementwise).

    Without bounds ``target`` may hold several right-hand sides (columns); with a penalty
    (``lam > 0``, which makes them regular) the normal equations are solved, else (or where
    they are singular) the least-squares problem. With bounds, the unconstrained minimum is
    the answer where it satisfies them (the problem is convex), the common case of a stance
    force: it is taken from the normal equations where the penalty is at least
    :data:`NORMAL_EQUATIONS_MIN_WEIGHT` per fitted sample (well conditioned there); otherwise,
    and wherever a bound is active, SciPy's bounded least squares (BVLS) solves it."""
    a_mat = np.vstack([design, np.sqrt(lam) * d2])
    target = np.asarray(target, float)
    rhs = np.concatenate([target, np.zeros((len(d2),) + target.shape[1:])])
    if np.all(np.isneginf(lower)):
        if lam > 0:  # without the penalty the model may be rank deficient: least squares
            try:
                return np.linalg.solve(a_mat.T @ a_mat, a_mat.T @ rhs)
            except np.linalg.LinAlgError:
                pass
        return np.linalg.lstsq(a_mat, rhs, rcond=None)[0]
    if lam >= NORMAL_EQUATIONS_MIN_WEIGHT * len(design):
        try:
            x = np.linalg.solve(a_mat.T @ a_mat, a_mat.T @ rhs)
        except np.linalg.LinAlgError:
            x = None
        if x is not None and np.all(x >= lower):
            return x
    from scipy.optimize import lsq_linear

    upper = np.full(len(lower), np.inf)
    return lsq_linear(a_mat, rhs, bounds=(lower, upper), method="bvls").x


def gcv_smoothing(design: np.ndarray, d2: np.ndarray, targets: np.ndarray, grid) -> tuple:
    """The roughness weight that minimises the generalised cross-validation score
    ``n |r|^2 / (n - tr H)^2`` of the unconstrained penalised fit, summed over the columns of
    ``targets`` (n, 3) (one weight for the three axes: they share the noise of the pose).
    Returns the weight and the scores over ``grid``."""
    n = design.shape[0]
    xtx, dtd = design.T @ design, d2.T @ d2
    rhs = np.hstack([xtx, design.T @ targets])  # [X'X, X'y]
    p = xtx.shape[1]
    scores = []
    for lam in grid:
        system = xtx + lam * dtd
        try:  # (X'X + lam D'D)^-1 [X'X, X'y]; the pseudo-inverse where it is singular
            solved = np.linalg.solve(system, rhs)
        except np.linalg.LinAlgError:
            solved = np.linalg.pinv(system) @ rhs
        hat_trace = float(np.trace(solved[:, :p]))  # trace(X inv X') = trace(inv X'X)
        resid = targets - design @ solved[:, p:]
        scores.append(n * float(np.sum(resid**2)) / max(n - hat_trace, 1e-9) ** 2)
    return float(grid[int(np.argmin(scores))]), np.asarray(scores)


#: The take-off search of :func:`compute_grf` scores every this-many-th candidate end first
#: (:func:`consistent_takeoff`), then the candidates around the best of them: fewer than
#: half of the candidates are scored, and the end is the exhaustive search's where the score
#: falls smoothly toward its minimum.
TAKEOFF_COARSE = 4

#: Roughness weights the GCV choice searches (m^2 per BW^2 per fitted sample).
GCV_GRID = np.logspace(-9, 0, 37)


def _consistent_design(t, fit_t, loaded, knot_s, bw, mass_kg, impact=(0.0, 1.0)):
    """The linear model of :func:`consistent_grf` for one contact mask: the force basis on
    ``t`` (n, F), the design matrix at ``fit_t`` (K, 2 + F) and the second-difference
    penalty (R, 2 + F) and the free knots' times; None if nothing is loaded.

    The penalty runs over every knot of each loaded interval, the zero knots at its ends
    included (so a force that jumps from zero at contact is as rough as one that jumps
    inside the stance), and never across two intervals. ``impact`` (duration s, factor):
    the rows centred within that long after the start of an interval weigh ``factor``
    (the impact transient of a landing rises and falls within tens of milliseconds)."""
    n = len(t)
    knots, fixed_zero = [], []
    for a, b in intervals(loaded):
        ta, tb = t[a], t[min(b, n - 1)] if b < n else t[n - 1]
        if a > 0:
            ta = t[a - 1]  # the last flight sample: force zero there
        m = max(2, int(np.ceil((tb - ta) / knot_s)) + 1)
        fixed_zero.append(np.array([a > 0] + [False] * (m - 2) + [b < n]))
        knots.append(np.linspace(ta, tb, m))
    if not knots:
        return None
    free = ~np.concatenate(fixed_zero)
    n_all = sum(len(k) for k in knots)
    basis = np.zeros((n, n_all))
    n_rows = sum(len(k) - 2 for k in knots)
    d2_all = np.zeros((n_rows, n_all))
    offset = row = 0
    for k in knots:
        inside = (t >= k[0]) & (t <= k[-1])
        basis[inside, offset : offset + len(k)] = _hat_basis(t[inside], k)
        m = len(k) - 2
        if m > 0:
            weight = np.sqrt(np.where(k[1:-1] - k[0] < impact[0], impact[1], 1.0))
            r = np.arange(row, row + m)
            first = offset + np.arange(m)
            for j, c in enumerate((1.0, -2.0, 1.0)):
                d2_all[r, first + j] = c * weight
        offset += len(k)
        row += m
    basis = basis[:, free]
    integral = _double_integral(t, basis) * (bw / mass_kg)  # knot values in body weights
    at_fit = _interp_rows(fit_t, t, integral)
    design = np.hstack([np.ones((len(fit_t), 1)), fit_t[:, None], at_fit])
    d2 = np.hstack([np.zeros((n_rows, 2)), d2_all[:, free]])
    return basis, design, d2, np.concatenate(knots)[free]


def _fit_samples(time_s, com_m, fit_time_s, fit_com_m):
    """Times (from time_s[0]) and COM positions the consistent fit uses, and time_s - t0."""
    t_abs = np.asarray(time_s, float)
    t = t_abs - float(t_abs[0])
    if fit_time_s is None:
        return t, t, np.asarray(com_m, float)
    fit_t = np.asarray(fit_time_s, float) - float(t_abs[0])
    pos = np.asarray(fit_com_m, float)
    inside = (fit_t >= -1e-9) & (fit_t <= t[-1] + 1e-9)
    return t, fit_t[inside], pos[inside]


def _ballistic_targets(fit_t, pos):
    return np.stack([pos[:, ax] - 0.5 * GRAVITY[ax] * fit_t**2 for ax in range(3)], axis=1)


def consistent_grf(
    time_s: np.ndarray,
    com_m: np.ndarray,
    mass_kg: float,
    loaded: np.ndarray,
    knot_s: float = 0.005,
    smoothing: float | str = "gcv",
    fit_time_s: np.ndarray | None = None,
    fit_com_m: np.ndarray | None = None,
    support_point_m: np.ndarray | None = None,
    lean_weight: float = 0.0,
    impact: tuple[float, float] = (0.0, 1.0),
) -> tuple[np.ndarray, dict]:
    """A dynamically consistent total GRF (N, 3) on ``time_s``: a regularised least-squares fit
    of the COM trajectory under the laws of motion.

    Model: ``M p'' = M g + F(t)`` with ``F`` piecewise linear on knots ``knot_s`` apart inside
    every loaded interval (``loaded`` on ``time_s``: some foot in contact) and exactly zero
    outside it (the COM is ballistic in flight), zero at the ends of an interval that lie
    inside the trial (no step at contact or take-off), and ``F_z >= 0``. The model is fitted
    to the COM positions ``fit_com_m`` (K, 3) at ``fit_time_s`` (K,): the COM of the raw pose
    frames, so the pose noise is independent from sample to sample and no filter has spread
    the impact before the fit (default: ``com_m`` on ``time_s``). The unknowns (initial
    position and velocity, force at the knots) minimise
    ``|p_model - com|^2 + smoothing K |D2 F / (M g)|^2`` (m^2; D2 the second difference of
    the knot forces in body weights); ``smoothing="gcv"`` chooses the weight by generalised
    cross-validation (:func:`gcv_smoothing`, on the unconstrained fit). By construction the
    momentum change over a contact equals its impulse. Returns the force and diagnostics.
    """
    t, fit_t, pos = _fit_samples(time_s, com_m, fit_time_s, fit_com_m)
    n = len(t)
    bw = mass_kg * G_M_S2
    model = _consistent_design(t, fit_t, loaded, knot_s, bw, mass_kg, impact)
    if model is None:
        return np.zeros((n, 3)), {"consistent_knots": 0}
    basis, design, d2, knot_t = model
    n_f = basis.shape[1]
    targets = _ballistic_targets(fit_t, pos)
    k_fit = len(fit_t)
    if smoothing == "gcv":
        lam, _ = gcv_smoothing(design, d2, targets, GCV_GRID * k_fit)
        weight, source = lam / k_fit, "generalised cross-validation"
    else:
        weight, source = float(smoothing), "configured"
    force = np.zeros((n, 3))
    rms = [0.0, 0.0, 0.0]
    lean = support_point_m is not None and lean_weight > 0
    if lean:
        # The lean prior: the force points from the support point to the COM (no rate of
        # angular momentum about the COM), F_h = F_z (G - p)_h / (G - p)_z, at each knot
        # with the fitted vertical force (so the vertical axis is solved first).
        lever_k = np.stack(
            [
                np.interp(knot_t, t, com_m[:, k] - np.asarray(support_point_m)[:, k])
                for k in range(3)
            ],
            axis=1,
        )
        scale = np.sqrt(lean_weight * k_fit / n_f)
        lean_rows = np.vstack([design, np.hstack([np.zeros((n_f, 2)), np.eye(n_f)]) * scale])
    # The vertical axis first (F_z >= 0; the lean prior needs it), then both horizontal axes
    # in one solve: they share the design, the penalty and the prior's rows.
    lower = np.full(2 + n_f, -np.inf)
    lower[2:] = 0.0
    x = _penalised_solve(design, d2, targets[:, 2], weight * k_fit, lower)
    force[:, 2] = basis @ x[2:] * bw
    rms[2] = float(np.sqrt(np.mean((design @ x - targets[:, 2]) ** 2)))
    a_mat, rhs = design, targets[:, :2]
    if lean:
        fz_k = np.interp(knot_t, t, force[:, 2]) / bw
        prior = fz_k[:, None] * lever_k[:, :2] / np.maximum(lever_k[:, 2:], 0.3)
        a_mat, rhs = lean_rows, np.concatenate([rhs, prior * scale])
    x = _penalised_solve(a_mat, d2, rhs, weight * k_fit, np.full(2 + n_f, -np.inf))
    for axis in (0, 1):
        force[:, axis] = basis @ x[2:, axis] * bw
        rms[axis] = float(np.sqrt(np.mean((design @ x[:, axis] - targets[:, axis]) ** 2)))
    return force, {
        "consistent_knots": int(n_f),
        "consistent_fit_samples": int(k_fit),
        "consistent_smoothing": weight,
        "consistent_smoothing_source": source,
        "consistent_fit_rms_m": float(np.sqrt(np.mean(np.square(rms)))),
    }


def consistent_takeoff(
    time_s: np.ndarray,
    com_m: np.ndarray,
    mass_kg: float,
    other_loaded: np.ndarray,
    i0: int,
    first_end: int,
    last_end: int,
    knot_s: float = 0.005,
    fit_time_s: np.ndarray | None = None,
    fit_com_m: np.ndarray | None = None,
    step_s: float = 0.005,
    smoothing: float | str = "gcv",
    impact: tuple[float, float] = (0.0, 1.0),
    coarse: int = 1,
) -> tuple[int, dict]:
    """The end (exclusive index on ``time_s``) of a stance that starts at ``i0``, chosen where
    the laws of motion say it ends: the COM is ballistic after take-off.

    For every candidate end from ``first_end`` to ``last_end`` (``step_s`` apart), the
    consistent model (:func:`consistent_grf`) with the stance ``[i0, end)`` plus
    ``other_loaded`` (the other foot's contact) is fitted to the COM samples, and its
    generalised cross-validation score is taken at the roughness weight ``smoothing`` (or its
    minimum over the weights, for ``"gcv"``). The candidate
    with the smallest score wins: an end too early forces a ballistic path on a COM still
    pushed by the ground; an end too late spends degrees of freedom on fitting noise.
    ``coarse`` > 1 scores every ``coarse``-th candidate first and then only the candidates
    around the best of them (the score falls smoothly toward its minimum). Returns the
    index and diagnostics (the winning score, the candidates and how many were scored).
    """
    t, fit_t, pos = _fit_samples(time_s, com_m, fit_time_s, fit_com_m)
    n = len(t)
    bw = mass_kg * G_M_S2
    targets = _ballistic_targets(fit_t, pos)
    k_fit = len(fit_t)
    step = max(1, int(round(step_s / float(np.median(np.diff(t))))))
    last_end = min(last_end, n)
    candidates = list(range(min(first_end, last_end), last_end, step)) + [last_end]
    grid = GCV_GRID if smoothing == "gcv" else np.array([float(smoothing)])
    scores = {}

    def score(k):
        if k not in scores:
            loaded = np.asarray(other_loaded, bool).copy()
            loaded[i0 : candidates[k]] = True
            model = _consistent_design(t, fit_t, loaded, knot_s, bw, mass_kg, impact)
            _, grid_scores = gcv_smoothing(model[1], model[2], targets, grid * k_fit)
            scores[k] = float(np.min(grid_scores))
        return scores[k]

    # Coarse to fine: every ``coarse``-th candidate (and the last), then every candidate
    # within ``coarse`` of the best of those.
    coarse = max(1, int(coarse))
    best = min([*range(0, len(candidates), coarse), len(candidates) - 1], key=score)
    near = range(max(0, best - coarse + 1), min(len(candidates), best + coarse))
    best = min(near, key=score)
    return candidates[best], {
        "takeoff_gcv_score_m2": scores[best],
        "takeoff_candidates": len(candidates),
        "takeoff_candidates_scored": len(scores),
        "takeoff_step_s": step * float(np.median(np.diff(t))),
    }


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


def heading_frame(
    com_vel_m_s: np.ndarray, ic_index: int | None, injured_side: str
) -> tuple[np.ndarray, np.ndarray, str]:
    """Unit anterior and medial vectors (3,) of the heading frame, and how anterior was set."""
    horizontal = com_vel_m_s[:, :2]
    if ic_index is not None:
        v, source = horizontal[ic_index], "COM velocity at IC"
    else:
        v, source = horizontal.mean(axis=0), "mean COM velocity (no IC)"
    if np.linalg.norm(v) < 1e-6:
        v, source = np.array([1.0, 0.0]), "world x (the COM does not move horizontally)"
    anterior = np.array([*(v / np.linalg.norm(v)), 0.0])
    left = np.cross([0.0, 0.0, 1.0], anterior)
    medial = left if injured_side == "right" else -left
    return anterior, medial, source


def flight_check(
    flight: np.ndarray,
    com_acc_m_s2: np.ndarray,
    mass_kg: float,
    dt_s: float,
    margin_s: float = 0.03,
) -> dict:
    """Kinematic error in flight: mean and RMS of ``a_G - g`` and the implied force.

    Also the mean vertical COM acceleration in the flight core, ``margin_s`` away from every
    contact, where the smoothing of the landing and take-off transients matters least.
    """
    if not flight.any():
        return {"flight_samples": 0}
    err = com_acc_m_s2[flight] - GRAVITY
    bw = mass_kg * G_M_S2
    mean = err.mean(axis=0)
    rms = float(np.sqrt(np.mean(np.sum(err**2, axis=1))))
    margin = int(round(margin_s / dt_s))
    core = flight.copy()
    for start, stop in intervals(flight):
        core[start : min(start + margin, stop)] = False
        core[max(stop - margin, start) : stop] = False
    core_mean = float(com_acc_m_s2[core, 2].mean()) if core.any() else float("nan")
    return {
        "flight_samples": int(flight.sum()),
        "flight_core_samples": int(core.sum()),
        "flight_core_mean_com_acc_z_m_s2": core_mean,
        "flight_mean_error_x_m_s2": float(mean[0]),
        "flight_mean_error_y_m_s2": float(mean[1]),
        "flight_mean_error_z_m_s2": float(mean[2]),
        "flight_mean_com_acc_z_m_s2": float(com_acc_m_s2[flight, 2].mean()),
        "flight_rms_error_m_s2": rms,
        "flight_rms_force_N": mass_kg * rms,
        "flight_rms_force_BW": mass_kg * rms / bw,
    }


# --------------------------------------------------------------------------------------------
# The stage
# --------------------------------------------------------------------------------------------


def compute_grf(
    time_s: np.ndarray,
    com: pd.DataFrame,
    sole: dict[str, dict[str, np.ndarray]],
    mass_kg: float,
    injured_side: str,
    settings: GrfSettings,
    ic_time_s: float | None = None,
    contact_end_s: float | None = None,
    raw_com: tuple[np.ndarray, np.ndarray] | None = None,
    pose_frame_s: float | None = None,
) -> tuple[pd.DataFrame, dict]:
    """The grf.parquet table and a dict of diagnostics.

    ``raw_com``: (time (K,), COM (K, 3)) of the raw pose frames, which the consistent
    estimator fits (default: the smoothed COM of ``com``). ``pose_frame_s``: the pose frame
    interval (s) of the IC lead (default: that of ``raw_com``, else the sample interval).

    ``com``: com.parquet on the same ``time_s``; ``sole[side][point]`` (N, 3) world positions
    of the sole points heel, toe, forefoot_medial, forefoot_lateral.
    """
    if settings.cop_method not in COP_METHODS:
        raise ValueError(f"unknown COP method {settings.cop_method!r}")
    if settings.estimator not in ESTIMATORS:
        raise ValueError(f"unknown GRF estimator {settings.estimator!r}; use one of {ESTIMATORS}")
    acc = column_stack(com, [f"com_{a}_m_s2" for a in "xyz"])
    pos = column_stack(com, [f"com_{a}_m" for a in "xyz"])
    vel = column_stack(com, [f"com_{a}_m_s" for a in "xyz"])
    hdot = column_stack(com, [f"angular_momentum_rate_{a}_Nm" for a in "xyz"])
    newton = total_grf(mass_kg, acc)
    bw = mass_kg * G_M_S2
    if settings.double_support not in DOUBLE_SUPPORT_RULES:
        raise ValueError(
            f"unknown double-support rule {settings.double_support!r}; use one of "
            f"{DOUBLE_SUPPORT_RULES}"
        )
    contact, info = contact_phases(
        time_s, sole, injured_side, settings, ic_time_s, contact_end_s, newton[:, 2], bw
    )
    dt = float(np.median(np.diff(time_s)))
    if pose_frame_s is not None:
        frame_s = float(pose_frame_s)
    else:
        frame_s = float(np.median(np.diff(raw_com[0]))) if raw_com is not None else dt
    if info.get("stance_indices") and settings.ic_lead_frames > 0:
        # IC is the first pose frame with the foot down: the contact itself began after the
        # frame before. The stance (and the fit's loaded interval) starts there, so the fit
        # is free to place the onset of force inside that frame interval.
        i0, i1 = info["stance_indices"]
        lead = int(round(settings.ic_lead_frames * frame_s / dt))
        earlier = [b for a, b in intervals(contact[injured_side]) if b <= i0 - 1]
        start = max(0, i0 - lead, earlier[-1] + 1 if earlier else 0)
        contact[injured_side][start:i0] = True
        info["stance_indices"] = [int(start), int(i1)]
        info["stance_lead_s"] = float((i0 - start) * dt)
        info["contact_intervals_s"][injured_side] = [
            [float(time_s[a]), float(time_s[b - 1])] for a, b in intervals(contact[injured_side])
        ]
    if settings.estimator == "consistent":

        def fit_loads():
            return consistent_grf(
                time_s,
                pos,
                mass_kg,
                contact["left"] | contact["right"],
                settings.consistent_knot_s,
                settings.consistent_smoothing,
                *(raw_com if raw_com is not None else (None, None)),
                support_point_m=support_point(sole, contact, pos, info["ground_height_m"]),
                lean_weight=settings.lean_weight,
                impact=(settings.consistent_impact_s, settings.consistent_impact_relief),
            )

        # With takeoff "force", a stance that the force and height rule runs to the end of
        # the record (the filtered force is biased toward body weight at the record's end,
        # so the rule cannot see a take-off in a short tail) ends where the fit does.
        open_end = bool(info.get("stance_indices")) and info["stance_indices"][1] >= len(time_s)
        searched = (
            contact_end_s is None
            and bool(info.get("stance_rule"))
            and (settings.takeoff == "fit" or open_end)
        )
        if searched:
            # The stance end where the laws of motion put it: the COM is ballistic after
            # take-off (the force and height rule above only bounds the search from below).
            i0, i1 = info["stance_indices"]
            other = "left" if injured_side == "right" else "right"
            first = i0 + max(1, int(round(settings.min_contact_s / dt)))
            # The search ends where the injured foot's next step begins: a detected contact
            # that starts more than NEXT_STEP_GAP_S after the force-and-height end (a contact
            # closer than that is the same stance, broken by pose noise).
            gap = int(round(NEXT_STEP_GAP_S / dt))
            later = [a for a, _ in intervals(contact[injured_side]) if a > i1 + gap]
            last = later[0] if later else len(time_s)
            i_end, takeoff = consistent_takeoff(
                time_s,
                pos,
                mass_kg,
                contact[other],
                i0,
                first,
                last,
                settings.consistent_knot_s,
                *(raw_com if raw_com is not None else (None, None)),
                smoothing=settings.consistent_smoothing,
                impact=(settings.consistent_impact_s, settings.consistent_impact_relief),
                coarse=TAKEOFF_COARSE,
            )
            contact[injured_side][i0:last] = False
            contact[injured_side][i0:i_end] = True
            info["stance_indices"] = [int(i0), int(i_end)]
            info["contact_end_source"] = (
                "detected: the take-off that best explains the COM path (generalised "
                "cross-validation of the consistent fit over candidate ends)"
                if i_end < len(time_s)
                else "end of the trial (the consistent fit finds no take-off)"
            )
            info["stance_rule"] = (
                "one interval from IC; ends at the take-off after which the COM path is "
                "ballistic (consistent fit)"
                + ("" if settings.takeoff == "fit" else ", where force and height did not end it")
            )
            info.update(takeoff)
            info["contact_intervals_s"][injured_side] = [
                [float(time_s[a]), float(time_s[b - 1])]
                for a, b in intervals(contact[injured_side])
            ]
        total, fit = fit_loads()
        refine = contact_end_s is None and info.get("stance_rule") and not searched
        if refine and settings.takeoff == "force":
            # The stance end found on the averaged Newton force, refined on the fitted force:
            # with the COM ballistic after it, the fit's own vertical force shows take-off.
            i0, i1 = info["stance_indices"]
            stance = np.zeros(len(time_s), bool)
            stance[i0:i1] = True
            i_end = refine_stance_end(stance, total[:, 2], settings.stance_end_force_bw * bw)
            if i_end is not None:
                contact[injured_side][i_end:i1] = False
                info["stance_indices"] = [int(i0), int(i_end)]
                stop = intervals(contact[injured_side])
                info["contact_end_source"] += "; refined on the consistent fit's force"
                info["contact_intervals_s"][injured_side] = [
                    [float(time_s[a]), float(time_s[b - 1])] for a, b in stop
                ]
                total, fit = fit_loads()
        info.update(fit)
    else:
        total = newton
    lever = None
    if settings.double_support == "lever":
        lever = {s: dist for s, (_, dist) in foot_midpoints(sole, pos).items()}
    forces, double = share_forces(total, contact, lever, int(round(settings.share_ramp_s / dt)))
    friction = np.zeros(len(time_s), bool)
    for s in SIDES:
        forces[s], clipped = friction_clip(forces[s], settings.friction_mu)
        friction |= clipped & contact[s]
    flight = ~(contact["left"] | contact["right"])
    lowest = {s: np.min(np.stack([sole[s][p][:, 2] for p in SOLE_POINTS]), axis=0) for s in SIDES}
    floor = {s: contact_ground_heights(contact[s], lowest[s]) for s in SIDES}
    cop = {
        s: cop_foot_point(
            time_s,
            contact[s],
            sole[s]["heel"],
            sole[s]["toe"],
            floor[s],
            settings.cop_start_fraction,
            settings.cop_end_fraction,
        )
        for s in SIDES
    }
    if settings.cop_method == "sole_weighted":
        dt = float(np.median(np.diff(time_s)))
        cop = {s: cop_sole_weighted(contact[s], sole[s], floor[s], dt) for s in SIDES}
    free = {s: np.zeros(len(time_s)) for s in SIDES}
    bound = np.zeros(len(time_s), bool)
    fallback = np.zeros(len(time_s), bool)
    free_clipped = np.zeros(len(time_s), bool)
    hdot_noise = None
    if settings.cop_method == "angular_momentum" and settings.cop_prior_sd_m > 0:
        hdot_noise = flight_hdot_noise(hdot, ~(contact["left"] | contact["right"]))
        info["flight_hdot_noise_Nm"] = hdot_noise
    if settings.cop_method == "angular_momentum":
        bw = mass_kg * G_M_S2
        for s in SIDES:
            single = contact[s] & ~double
            ok = single & (forces[s][:, 2] > settings.min_vertical_force_bw * bw)
            fallback |= single & ~ok
            if not ok.any():
                continue
            p, t_free = cop_angular_momentum(forces[s][ok], hdot[ok], pos[ok], floor[s][ok])
            polygons = np.stack([sole[s][name][ok][:, :2] for name in SOLE_POINTS], axis=1)
            p_clamped, active = clamp_to_support(p, polygons, np.ones(len(p), bool))
            if hdot_noise is not None:
                # Precision-weighted mean of the foot point (prior SD cop_prior_sd_m) and the
                # angular-momentum COP (SD: the flight noise of dH/dt over F_z).
                sd_am = hdot_noise / forces[s][ok, 2]
                p_clamped = fuse_cop(cop[s][ok], p_clamped, settings.cop_prior_sd_m, sd_am)
            # Free moment with the (possibly moved) COP: the vertical moment balance.
            r = p_clamped - pos[ok]
            t_free = hdot[ok, 2] - (r[:, 0] * forces[s][ok, 1] - r[:, 1] * forces[s][ok, 0])
            cop[s][ok] = p_clamped
            # The rate of vertical angular momentum of pose data is mostly noise; a sole's
            # torsional friction bounds the free moment to free_moment_limit_m x F_z.
            limit = settings.free_moment_limit_m * forces[s][ok, 2]
            free_clipped[np.flatnonzero(ok)[np.abs(t_free) > limit]] = True
            free[s][ok] = np.clip(t_free, -limit, limit)
            bound[np.flatnonzero(ok)[active]] = True
    for s in SIDES:  # no load without contact
        forces[s][~contact[s]] = 0.0
    loads = FootLoads(np.asarray(time_s, float), forces, cop, free, contact)
    # One DataFrame from all columns (column by column costs pandas a copy per column).
    table = loads.columns()
    total_applied = forces["left"] + forces["right"]
    for k, a in enumerate("xyz"):
        table[f"grf_{a}_N"] = total_applied[:, k]
    inj = injured_side
    for k, a in enumerate("xyz"):
        table[f"cop_{a}_m"] = cop[inj][:, k]
    table["free_moment_Nm"] = free[inj]
    anterior, medial, heading_source = heading_frame(vel, info["ic_index"], injured_side)
    table["grf_vertical_N"] = forces[inj][:, 2]
    table["grf_ap_N"] = forces[inj] @ anterior
    table["grf_ml_N"] = forces[inj] @ medial
    bw = mass_kg * G_M_S2
    for name in ("grf_vertical", "grf_ap", "grf_ml", "grf_x", "grf_y", "grf_z"):
        table[f"{name}_BW"] = table[f"{name}_N"] / bw
    table["newton_grf_z_N"] = newton[:, 2]
    table["friction_clipped"] = friction
    table["free_moment_estimated"] = np.full(len(time_s), settings.cop_method == "angular_momentum")
    if info["ic_time_s"] is not None:
        table["time_from_ic_s"] = time_s - info["ic_time_s"]
    table["double_support"] = double
    table["flight"] = flight
    table["cop_bound_active"] = bound
    table["cop_fallback"] = fallback
    table["free_moment_clipped"] = free_clipped
    table = pd.DataFrame(table)
    # The flight check sees only true flight: no foot in contact and no sole point near the
    # ground.
    near_any = np.zeros(len(time_s), bool)
    for s in SIDES:
        low = np.min(np.stack([sole[s][p][:, 2] for p in SOLE_POINTS]), axis=0)
        near_any |= low - info["ground_height_m"] < settings.height_threshold_m
    true_flight = flight & ~near_any
    if not true_flight.any():
        true_flight = flight  # the ground estimate itself is in doubt: every flight sample
    info.update(flight_check(true_flight, acc, mass_kg, float(np.median(np.diff(time_s)))))
    info["flight_check_samples"] = info["flight_samples"]
    info["flight_samples"] = int(flight.sum())
    info.update(
        {
            "heading_anterior": anterior.tolist(),
            "heading_medial": medial.tolist(),
            "heading_source": heading_source,
            "double_support_samples": int(double.sum()),
            "cop_bound_active_samples": int(bound.sum()),
            "cop_fallback_samples": int(fallback.sum()),
            "free_moment_clipped_samples": int(free_clipped.sum()),
            "double_support_rule": settings.double_support,
            "negative_vertical_in_contact_samples": int(np.sum((total[:, 2] < 0) & ~flight)),
            "friction_clipped_samples": int(friction.sum()),
            "friction_mu": settings.friction_mu,
            "grf_estimator": settings.estimator,
            "cop_method": settings.cop_method,
            "free_moment_source": "estimated from the angular momentum"
            if settings.cop_method == "angular_momentum"
            else "none: zero free moment (flagged)",
        }
    )
    return table, info
