"""The consistent fit at linear cost: the banded model is the dense model it replaced (same
design, penalty and grid force to rounding), the selected inverse gives the exact hat trace,
GCV and discrepancy scores equal the dense formulas, the bounded solve is the exact bounded
least-squares answer (BVLS at a tight tolerance, the KKT conditions), and the model's size
and bandwidth grow linearly with the trial."""

import numpy as np
import pytest
import scipy.sparse as sp
from numpy.testing import assert_allclose
from scipy.optimize import lsq_linear

from aclmoments.conventions import G_M_S2
from aclmoments.estimation import consistent_fit as cf
from aclmoments.estimation.banded_solve import banded_fits, bounded_least_squares, sparse_problem
from aclmoments.estimation.knot_model import KnotModel, _knots

MASS = 70.0
BW = MASS * G_M_S2


def dense_model(t, fit_t, loaded, knot_s, impact):
    """The dense model the banded one replaced: hat basis on the grid (N, F), its double
    cumulative trapezoid, interpolated to the frames; the design (K, 2 + F) in body weights."""
    knots, fixed_zero = _knots(t, loaded, knot_s)
    free = ~np.concatenate(fixed_zero)
    basis = np.zeros((len(t), sum(len(k) for k in knots)))
    offset = 0
    for k in knots:
        inside = np.flatnonzero((t >= k[0]) & (t <= k[-1]))
        i = np.clip(np.searchsorted(k, t[inside], side="right") - 1, 0, len(k) - 2)
        w = (t[inside] - k[i]) / (k[i + 1] - k[i])
        basis[inside, offset + i] = 1.0 - w
        basis[inside, offset + i + 1] = w
        offset += len(k)
    basis = basis[:, free]
    dt = np.diff(t)[:, None]
    first = np.vstack(
        [np.zeros((1, basis.shape[1])), np.cumsum(0.5 * (basis[1:] + basis[:-1]) * dt, 0)]
    )
    second = np.vstack(
        [np.zeros((1, basis.shape[1])), np.cumsum(0.5 * (first[1:] + first[:-1]) * dt, 0)]
    )
    at_fit = np.column_stack([np.interp(fit_t, t, c) for c in (second * G_M_S2).T])
    return basis, np.column_stack([np.ones(len(fit_t)), fit_t, at_fit])


def trial(seed=0, duration=1.2, step=8, noise=0.003):
    """Two landings and a loaded end on a 1 kHz grid, frames every ``step`` samples."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, 0.001)
    on = ((t > 0.1) & (t < 0.35)) | ((t > 0.6) & (t < 0.9))
    fz = np.where(on, 2.0 * BW * np.abs(np.sin(np.pi * (t - 0.1) / 0.25)), 0.0)
    acc = np.stack([-0.2 * fz / MASS, 0.05 * fz / MASS, fz / MASS - G_M_S2], axis=1)
    vel = np.array([4.0, 0.0, -1.0]) + np.cumsum(acc, axis=0) * 0.001
    pos = np.array([0.0, 0.0, 1.0]) + np.cumsum(vel, axis=0) * 0.001
    frames = slice(3, None, step)
    raw = pos[frames] + rng.normal(0.0, noise, pos[frames].shape)
    return t, pos, t[frames], raw


@pytest.mark.parametrize("step", [1, 5, 8, 20])
def test_the_banded_model_is_the_dense_model(step):
    t, _, fit_t, _ = trial(step=step)
    loaded = ((t > 0.05) & (t < 0.42)) | ((t > 0.55) & (t < 0.97)) | (t > 1.1)
    basis, design = dense_model(t, fit_t, loaded, 0.005, (0.04, 0.1))
    model = KnotModel(t, fit_t, loaded, 0.005, G_M_S2, (0.04, 0.1))
    assert_allclose(model.grid_force.toarray(), basis, rtol=0, atol=1e-15)
    chain = model.chain()
    to_u = chain.to_u.toarray()
    scale = np.abs(design).max()
    # The local basis spans the model: design in c = dense design times the basis change.
    assert_allclose(chain.design.toarray(), design @ to_u, rtol=0, atol=1e-12 * scale)
    assert np.linalg.matrix_rank(to_u) == to_u.shape[0]
    assert_allclose(chain.penalty.toarray(), model.d2.toarray() @ to_u, atol=1e-12)
    u = np.random.default_rng(1).normal(size=design.shape[1])
    assert_allclose(model.predict(u), design @ u, rtol=0, atol=1e-12 * scale)
    r = np.random.default_rng(2).normal(size=len(fit_t))
    assert_allclose(model.design_t_times(r), design.T @ r, rtol=0, atol=1e-12 * scale * len(r))
    # A subset of the knots: the model with the others held at zero.
    keep = np.ones(model.n_free, bool)
    keep[[3, 40, 41, 100]] = False
    sub = model.chain(keep)
    assert_allclose(sub.design.toarray(), design @ sub.to_u.toarray(), atol=1e-12 * scale)
    assert np.all(sub.to_u.toarray()[2:][~keep] == 0.0)


def test_the_selected_inverse_gives_the_exact_hat_trace_and_fits():
    rng = np.random.default_rng(4)
    n, p = 300, 120
    rows = np.repeat(np.arange(n), 4)
    cols = np.clip((rows * p) // n + np.tile(np.arange(4), n), 0, p - 1)
    design = sp.csr_matrix((rng.normal(size=len(rows)), (rows, cols)), shape=(n, p))
    penalty = sp.csr_matrix(np.diff(np.eye(p), 2, axis=0))
    y = rng.normal(size=(n, 3))
    weights = np.array([1e-6, 1e-2, 1.0, 100.0])
    fitted, traces = banded_fits(design, penalty, y, weights)
    a, d = design.toarray(), penalty.toarray()
    for k, lam in enumerate(weights):
        m = a.T @ a + lam * d.T @ d
        assert traces[k] == pytest.approx(np.trace(np.linalg.solve(m, a.T @ a)), rel=1e-10)
        assert_allclose(fitted[k], a @ np.linalg.solve(m, a.T @ y), atol=1e-10)


def test_gcv_and_discrepancy_choose_the_dense_formulas_weights():
    t, _, fit_t, raw = trial(seed=2, step=8)
    loaded = ((t > 0.1) & (t < 0.35)) | ((t > 0.6) & (t < 0.9))
    _, design = dense_model(t, fit_t, loaded, 0.005, (0.0, 1.0))
    model = KnotModel(t, fit_t, loaded, 0.005, G_M_S2)
    targets = cf._ballistic_targets(fit_t, raw)
    grid = cf.GCV_GRID * len(fit_t)
    weight, scores = cf.gcv_smoothing(model, model.chain(), targets, grid)
    d2 = model.d2.toarray()
    dense_scores, dense_rms = [], []
    for lam in grid:
        system = design.T @ design + lam * d2.T @ d2
        solved = np.linalg.solve(system, np.hstack([design.T @ design, design.T @ targets]))
        trace = np.trace(solved[:, : design.shape[1]])
        sq = np.sum((targets - design @ solved[:, design.shape[1] :]) ** 2)
        dense_scores.append(len(fit_t) * sq / (len(fit_t) - trace) ** 2)
        dense_rms.append(np.sqrt(sq / (targets.size - 3 * trace)))
    # Over the weights where the dense normal equations are accurate (1e-6 and up per frame);
    # the banded hat trace is exact to about 2e-5 of itself at the heaviest weights (the
    # rounding of the selected inverse), the fits to 1e-12 (refined).
    usable = cf.GCV_GRID >= 1e-6
    assert_allclose(scores[usable], np.array(dense_scores)[usable], rtol=3e-6)
    assert weight == grid[np.argmin(dense_scores)]
    noise = float(np.mean(np.sort(dense_rms)[18:20]))  # a level between two weights' RMS
    w_disc, rms = cf.discrepancy_smoothing(model, model.chain(), targets, grid, noise)
    assert_allclose(rms[usable], np.array(dense_rms)[usable], rtol=3e-6)
    assert w_disc == grid[np.flatnonzero(np.array(dense_rms) <= noise)[-1]]


@pytest.mark.parametrize("seed", range(3))
def test_the_bounded_vertical_fit_is_the_bounded_least_squares_answer(seed):
    # Loaded intervals longer than the contacts: the unconstrained fit wants a negative
    # vertical force at many knots.
    t, _, fit_t, raw = trial(seed=seed, step=8, noise=0.01 + 0.005 * seed)
    loaded = ((t > 0.05) & (t < 0.42)) | ((t > 0.55) & (t < 0.97)) | (t > 1.1)
    model = KnotModel(t, fit_t, loaded, 0.005, G_M_S2, (0.04, 0.1))
    _, design = dense_model(t, fit_t, loaded, 0.005, (0.04, 0.1))
    target = cf._ballistic_targets(fit_t, raw)[:, 2]
    lam = 5e-3 * len(fit_t)
    u, fitted = cf._bounded_vertical(model, model.chain(), target, lam)
    d2 = model.d2.toarray()
    a_mat = np.vstack([design, np.sqrt(lam) * d2])
    rhs = np.concatenate([target, np.zeros(len(d2))])
    lower = np.r_[-np.inf, -np.inf, np.zeros(model.n_free)]
    free = lsq_linear(a_mat, rhs, method="bvls", tol=1e-14)
    assert free.x[2:].min() < -0.05  # the bounds matter
    expected = lsq_linear(a_mat, rhs, bounds=(lower, np.inf), method="bvls", tol=1e-14).x
    assert np.isclose(expected[2:], 0.0).sum() >= 3
    assert np.all(u[2:] >= 0.0)
    # The unique minimum of a strictly convex problem (to the rounding of either route).
    assert_allclose(u, expected, rtol=0, atol=1e-8 * np.abs(expected).max())
    assert_allclose(fitted, design @ u, atol=1e-12)
    grad = design.T @ (design @ u - target) + lam * d2.T @ (d2 @ u)
    held = u[2:] == 0.0
    assert np.all(grad[2:][held] >= -1e-9 * np.abs(grad).max())  # KKT: multipliers >= 0
    assert np.abs(grad[2:][~held]).max() < 1e-8 * np.abs(design.T @ target).max()


@pytest.mark.parametrize("seed", range(8))
def test_block_principal_pivoting_is_bvls_on_small_problems(seed):
    rng = np.random.default_rng(seed)
    n_rows, n = 30, 20 + seed
    design = rng.normal(size=(n_rows, n))
    d2 = np.diff(np.eye(n), 2, axis=0)
    lower = np.where(rng.random(n) < 0.7, rng.normal(0.0, 0.5, n), -np.inf)
    target = design @ rng.normal(size=n) * (1 + seed)
    lam = [0.0, 1e-3, 0.3][seed % 3]
    solve_fixed, gradient, bounded, shift, scales = sparse_problem(design, d2, target, lam, lower)
    x, steps = bounded_least_squares(solve_fixed, gradient, bounded, scales)
    a_mat = np.vstack([design, np.sqrt(lam) * d2])
    rhs = np.concatenate([target, np.zeros(len(d2))])
    expected = lsq_linear(a_mat, rhs, bounds=(lower, np.inf), method="bvls", tol=1e-14).x
    assert_allclose(x + shift, expected, atol=1e-9 * np.abs(expected).max())
    assert steps < 4 * n
    # The same through the fit's entry point.
    assert_allclose(
        cf._penalised_solve(design, d2, target, lam, lower),
        expected,
        atol=1e-9 * np.abs(expected).max(),
    )


def test_a_ballistic_record_needs_no_bound_and_gives_zero_force():
    # Exact data: every knot's force is zero up to rounding, the bounds at their edge.
    t = np.arange(0.0, 0.6, 0.001)
    pos = np.stack([3.0 * t, 0.0 * t, 1.0 + 1.5 * t - 0.5 * G_M_S2 * t**2], axis=1)
    loaded = (t > 0.1) & (t < 0.5)
    force, _ = cf.consistent_grf(t, pos, MASS, loaded, smoothing=1e-6)
    assert np.abs(force).max() < 1e-6 * BW


def test_the_model_grows_linearly_with_the_trial():
    sizes = {}
    for duration in (2.0, 8.0):
        t = np.arange(0.0, duration, 0.001)
        loaded = (t % 0.35) < 0.25  # a run: 0.25 s stances, 0.1 s flights
        fit_t = t[::8]
        model = KnotModel(t, fit_t, loaded, 0.005, G_M_S2)
        chain = model.chain()
        m = chain.design.T @ chain.design + chain.penalty.T @ chain.penalty
        coo = m.tocoo()
        sizes[duration] = (model.n_free, chain.design.nnz, m.nnz, np.abs(coo.row - coo.col).max())
    (f2, a2, m2, b2), (f8, a8, m8, b8) = sizes[2.0], sizes[8.0]
    assert f8 / f2 == pytest.approx(4.0, rel=0.05)
    assert a8 / a2 == pytest.approx(4.0, rel=0.05)  # stored entries per frame: constant
    assert m8 / m2 == pytest.approx(4.0, rel=0.05)
    assert b8 == b2 <= 8  # the half-bandwidth does not grow
