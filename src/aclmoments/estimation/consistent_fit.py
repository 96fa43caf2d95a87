"""The dynamically consistent total ground reaction force: a regularised least-squares fit of
the COM trajectory under the laws of motion (:func:`consistent_grf`), and the take-off that
best explains the COM path (:func:`consistent_takeoff`).

See "Total force" in the docstring of :mod:`aclmoments.estimation.grf`. The force is piecewise
linear
on knots inside every loaded interval (:func:`_consistent_design`), the roughness weight
configured or chosen by generalised cross-validation (:func:`gcv_smoothing`), ``F_z >= 0``
by bounded least squares (:func:`_penalised_solve`).
"""

from __future__ import annotations

import numpy as np

from .. import conventions as cv
from ..conventions import G_M_S2
from ..physics.loads import intervals

GRAVITY = cv.GRAVITY_M_S2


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


#: Roughness weights the GCV choice searches (m^2 per BW^2 per fitted sample).
GCV_GRID = np.logspace(-9, 0, 37)
#: Fewest pose frames of COM in flight for a noise estimate of ``smoothing: discrepancy``.
MIN_FLIGHT_FRAMES = 8
#: Flight frames this close to a loaded interval are left out of the noise estimate.
FLIGHT_MARGIN_FRAMES = 2


def flight_noise_m(fit_t: np.ndarray, targets: np.ndarray, loaded_at_fit: np.ndarray):
    """The noise (m) of the COM of the pose frames, measured where it is known exactly: in
    flight the COM less the fall under gravity (``targets`` (K, 3) at ``fit_t`` (K,)) is a
    straight line in time. Each flight run of at least 3 frames, :data:`FLIGHT_MARGIN_FRAMES`
    away from the loaded frames (``loaded_at_fit`` (K,) bool), gets a line per axis; the noise
    is the RMS of the residuals over all axes with the lines' degrees of freedom taken off.
    Returns (noise or None with fewer than :data:`MIN_FLIGHT_FRAMES` frames, frames used)."""
    free = ~np.asarray(loaded_at_fit, bool)
    core = free.copy()
    for a, b in intervals(free):
        core[a : a + (FLIGHT_MARGIN_FRAMES if a > 0 else 0)] = False
        core[max(a, b - (FLIGHT_MARGIN_FRAMES if b < len(free) else 0)) : b] = False
    sq, frames, dof = 0.0, 0, 0
    for a, b in intervals(core):
        if b - a < 3:
            continue
        tt = fit_t[a:b] - fit_t[a]
        basis = np.column_stack([np.ones(b - a), tt])
        coef, *_ = np.linalg.lstsq(basis, targets[a:b], rcond=None)
        sq += float(np.sum((targets[a:b] - basis @ coef) ** 2))
        frames += b - a
        dof += 3 * (b - a - 2)
    if frames < MIN_FLIGHT_FRAMES or dof <= 0:
        return None, frames
    return float(np.sqrt(sq / dof)), frames


def discrepancy_smoothing(design, d2, targets, grid, noise_m: float) -> tuple:
    """The largest roughness weight of ``grid`` whose unconstrained penalised fit leaves
    residuals (RMS over the samples and axes of ``targets`` (n, 3)) no larger than the
    measured noise ``noise_m`` (m, :func:`flight_noise_m`), with the fit's effective degrees
    of freedom taken off (Morozov's discrepancy principle): the force explains the COM
    path down to its noise and no further. Returns the weight and the residual RMS (m) over
    ``grid``."""
    xtx, dtd = design.T @ design, d2.T @ d2
    rhs = np.hstack([xtx, design.T @ targets])
    p = xtx.shape[1]
    rms = []
    for lam in grid:
        system = xtx + lam * dtd
        try:
            solved = np.linalg.solve(system, rhs)
        except np.linalg.LinAlgError:
            solved = np.linalg.pinv(system) @ rhs
        hat_trace = float(np.trace(solved[:, :p]))
        resid = targets - design @ solved[:, p:]
        rms.append(np.sqrt(float(np.sum(resid**2)) / max(targets.size - 3 * hat_trace, 1.0)))
    rms = np.asarray(rms)
    ok = np.flatnonzero(rms <= noise_m)
    k = int(ok[-1]) if ok.size else 0
    return float(grid[k]), rms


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
    """What the force must explain (K, 3), m: the COM positions ``pos`` (K, 3) at the fit
    times ``fit_t`` (K,) (s from the first sample) less the fall under gravity alone,
    ``0.5 g t^2``."""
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
    smoothing_fallback: float | None = None,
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
    cross-validation (:func:`gcv_smoothing`, on the unconstrained fit), ``"discrepancy"``
    the largest weight whose fit leaves residuals at the COM noise measured in flight
    (:func:`flight_noise_m`, :func:`discrepancy_smoothing`; ``smoothing_fallback`` where the
    record has too little flight, else an error). By construction the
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
    extra = {}
    if smoothing == "gcv":
        lam, _ = gcv_smoothing(design, d2, targets, GCV_GRID * k_fit)
        weight, source = lam / k_fit, "generalised cross-validation"
    elif smoothing == "discrepancy":
        fallback = smoothing_fallback
        loaded_fit = _interp_rows(fit_t, t, np.asarray(loaded, float)[:, None])[:, 0] > 0
        noise, frames = flight_noise_m(fit_t, targets, loaded_fit)
        extra = {"consistent_flight_noise_m": noise, "consistent_flight_frames": int(frames)}
        if noise is not None:
            lam, rms = discrepancy_smoothing(design, d2, targets, GCV_GRID * k_fit, noise)
            weight = lam / k_fit
            source = "discrepancy principle: fit residual at the COM noise measured in flight"
            extra["consistent_fit_rms_at_weight_m"] = float(
                rms[np.argmin(np.abs(GCV_GRID - weight))]
            )
        elif fallback is not None:
            weight = fallback
            source = f"configured fallback: {frames} flight frames, too few to measure the noise"
        else:
            raise ValueError(f"no flight to measure the COM noise in ({frames} frames)")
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
        **extra,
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
    allowed: np.ndarray | None = None,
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
    around the best of them (the score falls smoothly toward its minimum). ``allowed`` (N,)
    bool: the ends that may be candidates (``last_end``, no take-off before it, always may).
    Returns the index and diagnostics (the winning score, the candidates and how many were scored).
    """
    t, fit_t, pos = _fit_samples(time_s, com_m, fit_time_s, fit_com_m)
    n = len(t)
    bw = mass_kg * G_M_S2
    targets = _ballistic_targets(fit_t, pos)
    k_fit = len(fit_t)
    step = max(1, int(round(step_s / float(np.median(np.diff(t))))))
    last_end = min(last_end, n)
    candidates = list(range(min(first_end, last_end), last_end, step))
    if allowed is not None:
        candidates = [c for c in candidates if allowed[c]]
    candidates.append(last_end)
    grid = GCV_GRID if isinstance(smoothing, str) else np.array([float(smoothing)])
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
