"""The dynamically consistent total ground reaction force: a regularised least-squares fit of
the COM trajectory under the laws of motion (:func:`consistent_grf`), and the take-off that
best explains the COM path (:func:`consistent_takeoff`).

See "Total force" in the docstring of :mod:`aclmoments.estimation.grf`. The force is piecewise
linear
on knots inside every loaded interval (:func:`_knot_model`, a banded model of cost linear
in the trial's length), the roughness weight
configured or chosen by generalised cross-validation (:func:`gcv_smoothing`), ``F_z >= 0``
by bounded least squares (:func:`_penalised_solve`).
"""

from __future__ import annotations

import numpy as np

from .. import conventions as cv
from ..conventions import G_M_S2
from ..physics.loads import intervals
from .banded_solve import (
    banded_factor,
    banded_fits,
    banded_solve,
    bounded_least_squares,
    normal_matrix,
    sparse_problem,
)
from .knot_model import KnotModel

GRAVITY = cv.GRAVITY_M_S2


#: Below this penalty weight per fitted sample the unconstrained step of
#: :func:`_penalised_solve` is solved as least squares, not through its normal equations
#: (which square the design's condition number).
NORMAL_EQUATIONS_MIN_WEIGHT = 1e-6


def _penalised_solve(design, d2, target, lam, lower):
    """argmin |design x - target|^2 + lam |d2 x|^2 subject to x >= lower (elementwise), for
    an explicit (dense or sparse) design and penalty.

    Without bounds ``target`` may hold several right-hand sides (columns); with a penalty of
    at least :data:`NORMAL_EQUATIONS_MIN_WEIGHT` per fitted sample the normal equations are
    solved, else the least-squares problem. With bounds, the unconstrained minimum is the
    answer where it satisfies them (the problem is convex); otherwise the exact bounded
    least-squares answer by block principal pivoting (:func:`bounded_least_squares`), each
    step a sparse solve."""
    import scipy.sparse as sp

    design, d2 = sp.csr_matrix(design), sp.csr_matrix(d2)
    target = np.asarray(target, float)
    lower = np.asarray(lower, float)
    if lam >= NORMAL_EQUATIONS_MIN_WEIGHT * design.shape[0]:
        x = banded_solve(normal_matrix(design, d2, lam), design.T @ target)
    else:
        a_mat = sp.vstack([design, np.sqrt(lam) * d2]).toarray()
        rhs = np.concatenate([target, np.zeros((d2.shape[0],) + target.shape[1:])])
        x = np.linalg.lstsq(a_mat, rhs, rcond=None)[0]
    if np.all(np.isneginf(lower)) or np.all(x >= lower):
        return x
    solve_fixed, gradient, bounded, shift, scales = sparse_problem(design, d2, target, lam, lower)
    scales = (max(scales[0], float(np.max(np.abs(x)))), scales[1])
    x, _ = bounded_least_squares(solve_fixed, gradient, bounded, scales)
    return x + shift


def _weight_fits(model, chain, targets, grid):
    """The unconstrained fits of ``targets`` (n, 3) for every weight of ``grid``, their
    residuals' sum of squares (over samples and axes) and hat traces (:func:`banded_fits`,
    refined with the normal equations' residuals in ``u``)."""
    to_u, penalty_u = chain.to_u, model.d2.T @ model.d2
    r = targets.shape[1]

    def refine(c, lam):
        n_l, p = c.shape[:2]
        u = to_u @ np.moveaxis(c, 0, 1).reshape(p, n_l * r)
        resid = np.tile(targets, (1, n_l)) - model.predict(u)
        grad = model.design_t_times(resid) - (penalty_u @ u) * np.repeat(lam, r)
        return np.moveaxis((to_u.T @ grad).reshape(p, n_l, r), 1, 0)

    fitted, traces = banded_fits(chain.design, chain.penalty, targets, grid, refine)
    sq = np.sum((targets[None] - fitted) ** 2, axis=(1, 2))
    return sq, traces


def gcv_smoothing(model, chain, targets: np.ndarray, grid) -> tuple:
    """The roughness weight that minimises the generalised cross-validation score
    ``n |r|^2 / (n - tr H)^2`` of the unconstrained penalised fit of the model ``chain``
    (:meth:`KnotModel.chain`), summed over the columns of ``targets`` (n, 3) (one weight for
    the three axes: they share the noise of the pose). The trace of the hat matrix is exact:
    the selected inverse of the banded normal matrix (:func:`banded_fits`). Returns the
    weight and the scores over ``grid``."""
    n = chain.design.shape[0]
    sq, traces = _weight_fits(model, chain, targets, grid)
    scores = n * sq / np.maximum(n - traces, 1e-9) ** 2
    return float(grid[int(np.argmin(scores))]), np.asarray(scores)


#: Roughness weights the GCV choice searches (m^2 per BW^2 per fitted sample).
GCV_GRID = np.logspace(-9, 0, 37)
#: Fewest pose frames of COM in flight for a noise estimate of ``smoothing: discrepancy``.
MIN_FLIGHT_FRAMES = 8
#: A take-off shows where the COM falls from the supported path by this many times its
#: noise ...
TAKEOFF_EVIDENCE_SDS = 3.0
#: ... and with at least this many pose frames after it (a ballistic path, position and
#: velocity per axis, fitted to fewer leaves nothing to score).
MIN_FRAMES_AFTER_TAKEOFF = 3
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


def discrepancy_smoothing(model, chain, targets, grid, noise_m: float) -> tuple:
    """The largest roughness weight of ``grid`` whose unconstrained penalised fit of the
    model ``chain`` leaves residuals (RMS over the samples and axes of ``targets`` (n, 3)) no
    larger than the measured noise ``noise_m`` (m, :func:`flight_noise_m`), with the fit's
    effective degrees of freedom taken off (Morozov's discrepancy principle): the force
    explains the COM path down to its noise and no further. Returns the weight and the
    residual RMS (m) over ``grid``."""
    sq, traces = _weight_fits(model, chain, targets, grid)
    rms = np.sqrt(sq / np.maximum(targets.size - 3 * traces, 1.0))
    ok = np.flatnonzero(rms <= noise_m)
    k = int(ok[-1]) if ok.size else 0
    return float(grid[k]), rms


def _knot_model(t, fit_t, loaded, knot_s, bw, mass_kg, impact=(0.0, 1.0)):
    """The linear model of :func:`consistent_grf` for one contact mask
    (:class:`KnotModel`, knot forces in body weights), None if nothing is loaded.

    The penalty runs over every knot of each loaded interval, the zero knots at its ends
    included (so a force that jumps from zero at contact is as rough as one that jumps
    inside the stance), and never across two intervals. ``impact`` (duration s, factor):
    the rows centred within that long after the start of an interval weigh ``factor``
    (the impact transient of a landing rises and falls within tens of milliseconds)."""
    model = KnotModel(t, fit_t, loaded, knot_s, bw / mass_kg, impact)
    return None if model.empty else model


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
    momentum change over a contact equals its impulse. Returns the force and diagnostics:
    the weight and its source, and its score against the data whatever chose it, the fit's
    residual RMS ``consistent_fit_rms_m`` over the COM noise measured in flight
    (``consistent_flight_noise_m``; ``consistent_fit_rms_to_flight_noise``, None without
    enough flight).
    """
    t, fit_t, pos = _fit_samples(time_s, com_m, fit_time_s, fit_com_m)
    n = len(t)
    bw = mass_kg * G_M_S2
    model = _knot_model(t, fit_t, loaded, knot_s, bw, mass_kg, impact)
    if model is None:
        return np.zeros((n, 3)), {"consistent_knots": 0}
    chain = model.chain()
    targets = _ballistic_targets(fit_t, pos)
    k_fit = len(fit_t)
    loaded_fit = np.interp(fit_t, t, np.asarray(loaded, float)) > 0
    weight, source, extra = _choose_weight(
        model, chain, targets, smoothing, smoothing_fallback, fit_t, loaded_fit
    )
    lam = weight * k_fit
    force = np.zeros((n, 3))
    rms = [0.0, 0.0, 0.0]
    # The vertical axis first (F_z >= 0; the lean prior needs it), then both horizontal axes
    # in one solve: they share the design, the penalty and the prior's rows.
    u, fitted = _bounded_vertical(model, chain, targets[:, 2], lam)
    force[:, 2] = model.grid_force @ u[2:] * bw
    start_m, start_m_s = [0.0, 0.0, float(u[0])], [0.0, 0.0, float(u[1])]
    rms[2] = float(np.sqrt(np.mean((fitted - targets[:, 2]) ** 2)))
    prior = None
    if support_point_m is not None and lean_weight > 0:
        # The lean prior: the force points from the support point to the COM (no rate of
        # angular momentum about the COM), F_h = F_z (G - p)_h / (G - p)_z, at each knot
        # with the fitted vertical force (so the vertical axis is solved first).
        knot_t = model.knot_t
        lever_k = np.stack(
            [
                np.interp(knot_t, t, com_m[:, k] - np.asarray(support_point_m)[:, k])
                for k in range(3)
            ],
            axis=1,
        )
        scale = np.sqrt(lean_weight * k_fit / model.n_free)
        fz_k = np.interp(knot_t, t, force[:, 2]) / bw
        prior = (scale, fz_k[:, None] * lever_k[:, :2] / np.maximum(lever_k[:, 2:], 0.3))
    u, fitted = _chain_solve(model, chain, targets[:, :2], lam, prior)
    for axis in (0, 1):
        force[:, axis] = model.grid_force @ u[2:, axis] * bw
        start_m[axis], start_m_s[axis] = float(u[0, axis]), float(u[1, axis])
        rms[axis] = float(np.sqrt(np.mean((fitted[:, axis] - targets[:, axis]) ** 2)))
    fit_rms = float(np.sqrt(np.mean(np.square(rms))))
    noise = extra.get("consistent_flight_noise_m")
    return force, {
        "consistent_knots": int(model.n_free),
        "consistent_fit_samples": int(k_fit),
        "consistent_smoothing": weight,
        "consistent_smoothing_source": source,
        "consistent_fit_rms_m": fit_rms,
        # The weight's score against the data: the fit's residual over the COM noise that
        # flight measures (about 1 where the residual is that noise; above it, a roughness the
        # force did not follow: too heavy a weight, or a COM error locked to the stance).
        "consistent_fit_rms_to_flight_noise": fit_rms / noise if noise else None,
        "consistent_start_com_m": start_m,
        "consistent_start_com_m_s": start_m_s,
        **extra,
    }


def _choose_weight(model, chain, targets, smoothing, fallback, fit_t, loaded_fit):
    """The roughness weight per fitted sample of :func:`consistent_grf`, its source and the
    diagnostics of its choice: configured, by GCV (:func:`gcv_smoothing`) or by the
    discrepancy principle (:func:`discrepancy_smoothing`, ``fallback`` where the record has
    too little flight to measure the noise; ``loaded_fit`` (K,) bool at the frames)."""
    k_fit = len(fit_t)
    noise, frames = flight_noise_m(fit_t, targets, loaded_fit)
    extra = {"consistent_flight_noise_m": noise, "consistent_flight_frames": int(frames)}
    if smoothing == "gcv":
        lam, _ = gcv_smoothing(model, chain, targets, GCV_GRID * k_fit)
        return lam / k_fit, "generalised cross-validation", extra
    if smoothing != "discrepancy":
        return float(smoothing), "configured", extra
    if noise is not None:
        lam, rms = discrepancy_smoothing(model, chain, targets, GCV_GRID * k_fit, noise)
        weight = lam / k_fit
        extra["consistent_fit_rms_at_weight_m"] = float(rms[np.argmin(np.abs(GCV_GRID - weight))])
        source = "discrepancy principle: fit residual at the COM noise measured in flight"
        return weight, source, extra
    if fallback is not None:
        source = f"configured fallback: {frames} flight frames, too few to measure the noise"
        return fallback, source, extra
    raise ValueError(f"no flight to measure the COM noise in ({frames} frames)")


#: Steps of iterative refinement of a solve in the local basis (each recovers the digits of
#: the knot forces that the basis change loses: about five).
REFINE_STEPS = 3


def _chain_solve(model, chain, target, lam, prior=None):
    """The unconstrained penalised fit of the model ``chain`` (:meth:`KnotModel.chain`) to
    ``target`` (K,) or (K, r), with the lean prior's rows ``prior`` (scale, prior knot forces
    (F,) or (F, r)) on the knot forces where given: the unknowns ``u`` (2 + F, ...) and the
    fitted COM.

    Solved in the local basis (banded), then refined in ``u`` (iterative refinement: the
    gradient of the objective in ``u`` from :meth:`KnotModel.predict` and
    :meth:`KnotModel.design_t_times`, the correction from the same factorisation), which
    makes the knot forces as accurate as a solve in ``u`` itself."""
    target = np.asarray(target, float)
    rows = None
    rhs = chain.design.T @ target
    if prior is not None:
        scale, values = prior
        rows = scale * chain.to_u[2:]
        rhs = rhs + rows.T @ (scale * values)
    solve = banded_factor(normal_matrix(chain.design, chain.penalty, lam, rows))
    u = chain.to_u @ solve(rhs)
    penalty_u = model.d2.T @ model.d2
    for _ in range(REFINE_STEPS):
        grad = model.design_t_times(target - model.predict(u)) - lam * (penalty_u @ u)
        if prior is not None:
            grad[2:] -= scale**2 * (u[2:] - values)
        step = chain.to_u @ solve(chain.to_u.T @ grad)
        u = u + step
        if np.max(np.abs(step[2:]), initial=0.0) <= 1e-14 * np.max(np.abs(u[2:]), initial=0.0):
            break
    return u, model.predict(u)


def _bounded_vertical(model, chain, target, lam):
    """The vertical fit with ``F_z >= 0`` at every knot: the unconstrained minimum where it
    satisfies the bounds (the problem is convex), else the exact bounded least-squares
    answer (:func:`bounded_least_squares`: each step the model without the knots held at
    zero, :meth:`KnotModel.chain`; the multipliers the gradient of the full model,
    :meth:`KnotModel.design_t_times`). Returns ``u`` (2 + F,) and the fitted COM (K,)."""
    u, fitted = _chain_solve(model, chain, target, lam)
    if np.all(u[2:] >= 0.0):
        return u, fitted
    penalty_u = model.d2.T @ model.d2

    def solve_fixed(fixed):
        return _chain_solve(model, model.chain(~fixed), target, lam)[0]

    def gradient(x):
        return model.design_t_times(model.predict(x) - target) + lam * (penalty_u @ x)

    # Round-off scales: one body weight, and the gradient at zero force.
    scales = (1.0, float(np.max(np.abs(model.design_t_times(target)[2:]))))
    u, _ = bounded_least_squares(solve_fixed, gradient, np.arange(2, 2 + model.n_free), scales)
    return u, model.predict(u)


def takeoff_evidence_s(t, fit_t, targets, other_loaded, i0, last_end) -> float:
    """How long (s) the record must run on after a take-off for the COM path to show it: in
    that time a ballistic COM falls ``g tau^2 / 2`` below one held by the ground, which must
    exceed TAKEOFF_EVIDENCE_SDS times the COM noise of the pose frames measured in flight
    (:func:`flight_noise_m`), and the time must hold MIN_FRAMES_AFTER_TAKEOFF frames. A
    candidate end closer to the record's end cannot be told from a stance that lasts to it
    (the fit barely sees the last force of either). ``t`` (N,), ``fit_t`` (K,): times from
    the first sample; ``targets`` (K, 3): the COM less the fall under gravity; the stance
    ``[i0, last_end)`` and ``other_loaded`` (N,) bool the loaded samples."""
    loaded = np.asarray(other_loaded, bool).copy()
    loaded[i0:last_end] = True
    loaded_fit = np.interp(fit_t, t, loaded.astype(float)) > 0
    noise, _ = flight_noise_m(fit_t, targets, loaded_fit)
    frame_s = float(np.median(np.diff(fit_t))) if len(fit_t) > 1 else 0.0
    fall_s = np.sqrt(2.0 * TAKEOFF_EVIDENCE_SDS * noise / G_M_S2) if noise is not None else 0.0
    return max(float(fall_s), MIN_FRAMES_AFTER_TAKEOFF * frame_s)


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
    evidence_s = takeoff_evidence_s(t, fit_t, targets, other_loaded, i0, last_end)
    candidates = [c for c in candidates if t[-1] - t[min(c, n - 1)] >= evidence_s]
    candidates.append(last_end)
    grid = GCV_GRID if isinstance(smoothing, str) else np.array([float(smoothing)])
    scores = {}

    def score(k):
        if k not in scores:
            loaded = np.asarray(other_loaded, bool).copy()
            loaded[i0 : candidates[k]] = True
            model = _knot_model(t, fit_t, loaded, knot_s, bw, mass_kg, impact)
            _, grid_scores = gcv_smoothing(model, model.chain(), targets, grid * k_fit)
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
