"""Linear algebra of banded penalised least squares at a cost linear in the number of
unknowns: block-tridiagonal factorisation, solves and the selected inverse over a grid of
penalty weights (:func:`banded_fits`), the banded solve of one weight (:func:`banded_solve`),
and bounded least squares by block principal pivoting (:func:`bounded_least_squares`).

The normal matrix ``M = A'A + lam R'R`` of a design ``A`` and a penalty ``R`` whose rows
touch only a few neighbouring unknowns is banded. Cut into blocks of ``s`` unknowns, with
``s`` at least its half-bandwidth, it is block tridiagonal; its block LDL' factorisation (the
Schur complements ``D_i = M_ii - M_(i,i-1) D_(i-1)^-1 M_(i-1,i)``) costs ``n s^2`` and gives
the solution and, by the backward recursion of the selected inverse (Takahashi),
``Z_ii = D_i^-1 + G_i Z_(i+1,i+1) G_i'``, ``Z_(i,i+1) = -G_i Z_(i+1,i+1)`` with
``G_i = D_i^-1 M_(i,i+1)``, the blocks of ``M^-1`` on the block band: exactly what the trace
of the hat matrix ``tr(A M^-1 A') = sum(M^-1 o A'A)`` needs (``A'A`` lies in the band).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # SciPy is imported where it is used: a job's start-up stays light
    import scipy.sparse as sp

#: Smallest block of the block-tridiagonal factorisation (unknowns): larger blocks cost
#: more flops, smaller ones more Python steps.
MIN_BLOCK = 16
#: Steps of iterative refinement of :func:`banded_fits` where it is given the residuals.
REFINE_STEPS = 2
#: Memory (bytes) of the block bands factorised at once (as many penalty weights as fit).
CHUNK_BYTES = 200e6


def half_bandwidth(*mats: sp.spmatrix) -> int:
    """The largest ``|i - j|`` of a stored entry of the square sparse matrices ``mats``."""
    widths = [0]
    for m in mats:
        coo = m.tocoo()
        if coo.nnz:
            widths.append(int(np.max(np.abs(coo.row - coo.col))))
    return max(widths)


def _blocks(m: sp.spmatrix, s: int, nb: int) -> tuple[np.ndarray, np.ndarray]:
    """The diagonal (nb, s, s) and upper (nb - 1, s, s) blocks of the square sparse ``m``
    (block-tridiagonal with blocks of ``s``), zero padded to ``nb s`` unknowns."""
    coo = m.tocoo()
    bi, bj = coo.row // s, coo.col // s
    diag = np.zeros((nb, s, s))
    upper = np.zeros((max(nb - 1, 0), s, s))
    on = bi == bj
    np.add.at(diag, (bi[on], coo.row[on] % s, coo.col[on] % s), coo.data[on])
    up = bj == bi + 1
    np.add.at(upper, (bi[up], coo.row[up] % s, coo.col[up] % s), coo.data[up])
    if np.any(np.abs(bi - bj) > 1):
        raise ValueError("the matrix is not block tridiagonal with this block size")
    return diag, upper


def _factor(diag: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Block LDL' of block-tridiagonal symmetric matrices (L, nb, s, s) / (L, nb - 1, s, s):
    the inverses of the Schur complements ``D_i`` (by LU with partial pivoting, so that a
    matrix made slightly indefinite by rounding still factorises) and
    ``G_i = D_i^-1 M_(i,i+1)``. Raises ``numpy.linalg.LinAlgError`` for a singular ``D_i``."""
    nb = diag.shape[1]
    d_inv = np.empty_like(diag)
    g = np.empty_like(upper)
    d = diag[:, 0]
    for i in range(nb):
        inv = np.linalg.inv(d)
        d_inv[:, i] = 0.5 * (inv + np.swapaxes(inv, -1, -2))
        if i + 1 < nb:
            g[:, i] = d_inv[:, i] @ upper[:, i]
            d = diag[:, i + 1] - np.swapaxes(upper[:, i], -1, -2) @ g[:, i]
    return d_inv, g


def _solve(d_inv: np.ndarray, g: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve with the factorisation of :func:`_factor`; ``rhs`` (nb, s, r) (shared by the
    weights) or (L, nb, s, r). Returns (L, nb, s, r)."""
    n_l, nb = d_inv.shape[:2]
    y = np.empty((n_l, *rhs.shape[-3:]))
    y[:] = rhs
    for i in range(nb - 1):
        y[:, i + 1] -= np.swapaxes(g[:, i], -1, -2) @ y[:, i]
    x = np.empty_like(y)
    x[:, nb - 1] = d_inv[:, nb - 1] @ y[:, nb - 1]
    for i in range(nb - 2, -1, -1):
        x[:, i] = d_inv[:, i] @ y[:, i] - g[:, i] @ x[:, i + 1]
    return x


def _trace_with(d_inv: np.ndarray, g: np.ndarray, diag_w: np.ndarray, upper_w: np.ndarray):
    """``sum(M^-1 o W)`` (L,) for the symmetric ``W`` on the block band (diagonal blocks
    ``diag_w`` (nb, s, s), upper ``upper_w``), from the selected inverse of ``M``."""
    nb = d_inv.shape[1]
    z = d_inv[:, nb - 1]
    total = np.einsum("lij,ij->l", z, diag_w[nb - 1])
    for i in range(nb - 2, -1, -1):
        zg = g[:, i] @ z  # G_i Z_(i+1,i+1) = -Z_(i,i+1)
        total -= 2.0 * np.einsum("lij,ij->l", zg, upper_w[i])
        z = d_inv[:, i] + zg @ np.swapaxes(g[:, i], -1, -2)
        total += np.einsum("lij,ij->l", z, diag_w[i])
    return total


def banded_fits(
    design: sp.spmatrix, penalty: sp.spmatrix, targets: np.ndarray, weights, refine=None
) -> tuple[np.ndarray, np.ndarray]:
    """The unconstrained penalised fits ``argmin |design x - t|^2 + lam |penalty x|^2`` of
    every column of ``targets`` (K, r) for every ``lam`` of ``weights`` (L,), and the traces
    of their hat matrices ``tr(design M^-1 design')``. ``design`` (K, P) and ``penalty``
    (R, P) sparse, their normal matrices banded. Returns the fitted values (L, K, r) and the
    traces (L,). ``refine``: a function of the solutions (L, P, r) and the weights (L,) that
    returns the residuals of their normal equations (L, P, r), computed more accurately than
    the banded ones (:data:`REFINE_STEPS` steps of iterative refinement with them). Raises
    ``numpy.linalg.LinAlgError`` where a normal matrix is singular and too large to solve
    densely."""
    import scipy.sparse as sp

    design, penalty = sp.csr_matrix(design), sp.csr_matrix(penalty)
    targets = np.asarray(targets, float).reshape(design.shape[0], -1)
    p = design.shape[1]
    # Equilibrated: unit diagonal of the data's normal matrix (the local basis's columns
    # differ in size by orders of magnitude); the fit and the trace do not change.
    xtx, dtd = (design.T @ design).tocsr(), (penalty.T @ penalty).tocsr()
    size = np.sqrt(np.maximum(xtx.diagonal(), 0.0) + dtd.diagonal())
    scale = 1.0 / np.where(size > 0, size, 1.0)
    size = sp.diags(scale)
    design_e, penalty_e = (design @ size).tocsr(), (penalty @ size).tocsr()
    xtx, dtd = (size @ xtx @ size).tocsr(), (size @ dtd @ size).tocsr()
    s = max(MIN_BLOCK, half_bandwidth(xtx, dtd))
    nb = -(-p // s)
    pad = nb * s - p
    if pad:
        xtx = sp.block_diag([xtx, sp.csr_matrix((pad, pad))])
        dtd = sp.block_diag([dtd, sp.csr_matrix((pad, pad))])
    a_diag, a_up = _blocks(xtx, s, nb)
    d_diag, d_up = _blocks(dtd, s, nb)
    e_diag = np.zeros_like(a_diag)  # unit diagonal on the padding
    e_diag[-1, np.arange(s - pad, s), np.arange(s - pad, s)] = 1.0
    rhs = np.zeros((nb * s, targets.shape[1]))
    rhs[:p] = design_e.T @ targets
    rhs = rhs.reshape(nb, s, -1)
    weights = np.atleast_1d(np.asarray(weights, float))
    fitted = np.empty((len(weights), *targets.shape))
    traces = np.empty(len(weights))
    chunk_size = max(1, int(CHUNK_BYTES // (4 * 8 * nb * s * s)))
    for start in range(0, len(weights), chunk_size):
        chunk = range(start, min(start + chunk_size, len(weights)))
        lam = weights[chunk.start : chunk.stop][:, None, None, None]
        try:
            d_inv, g = _factor(a_diag + lam * d_diag + e_diag, a_up + lam * d_up)
        except np.linalg.LinAlgError:  # a singular weight: each on its own
            for k in chunk:
                fitted[k], traces[k] = _singular_fit(design_e, penalty_e, targets, weights[k])
            continue
        x = _solve(d_inv, g, rhs)
        for _ in range(REFINE_STEPS if refine is not None else 0):
            x_p = x.reshape(len(lam), nb * s, -1)[:, :p]
            resid = np.zeros((len(lam), nb * s, x.shape[-1]))
            resid[:, :p] = scale[:, None] * refine(scale[:, None] * x_p, lam[:, 0, 0, 0])
            x = x + _solve(d_inv, g, resid.reshape(x.shape))
        x = x.reshape(len(lam), nb * s, -1)[:, :p]
        fitted[chunk.start : chunk.stop] = np.stack([design_e @ xi for xi in x])
        traces[chunk.start : chunk.stop] = _trace_with(d_inv, g, a_diag, a_up)
    return fitted, traces


#: Most unknowns of a singular normal matrix solved densely (its pseudo-inverse).
MAX_DENSE_UNKNOWNS = 4000


def _singular_fit(design, penalty, targets, lam):
    """The fitted values and hat trace of one weight whose normal matrix may be singular:
    the banded factorisation where it exists, else the pseudo-inverse of the normal matrix
    (dense, up to :data:`MAX_DENSE_UNKNOWNS` unknowns)."""
    xtx = (design.T @ design).toarray()
    if design.shape[1] > MAX_DENSE_UNKNOWNS:
        raise np.linalg.LinAlgError("singular normal matrix of the penalised fit")
    system = xtx + lam * (penalty.T @ penalty).toarray()
    try:
        solved = np.linalg.solve(system, np.hstack([xtx, design.T @ targets]))
    except np.linalg.LinAlgError:
        solved = np.linalg.pinv(system) @ np.hstack([xtx, design.T @ targets])
    p = xtx.shape[1]
    return design @ solved[:, p:], float(np.trace(solved[:, :p]))


def normal_matrix(design, penalty, lam, prior=None):
    """``design' design + lam penalty' penalty (+ prior' prior)`` (sparse)."""
    import scipy.sparse as sp

    m = design.T @ design + lam * (penalty.T @ penalty)
    if prior is not None:
        m = m + prior.T @ prior
    return sp.csr_matrix(m)


def banded_factor(m: sp.spmatrix):
    """A solver (``rhs -> m^-1 rhs``) for the sparse symmetric positive definite banded
    ``m``: its banded Cholesky factorisation (LAPACK pbtrf), or SciPy's sparse LU where
    ``m`` is singular or indefinite."""
    import scipy.linalg
    import scipy.sparse as sp

    m = sp.csr_matrix(m)
    b = half_bandwidth(m)
    ab = np.zeros((b + 1, m.shape[0]))
    for k in range(b + 1):
        ab[b - k, k:] = m.diagonal(k)
    try:
        cb = scipy.linalg.cholesky_banded(ab, check_finite=False)
    except np.linalg.LinAlgError:
        import scipy.sparse.linalg as spla

        lu = spla.splu(sp.csc_matrix(m))
        return lu.solve
    return lambda rhs: scipy.linalg.cho_solve_banded((cb, False), rhs, check_finite=False)


def banded_solve(m: sp.spmatrix, rhs: np.ndarray) -> np.ndarray:
    """Solve the sparse symmetric positive definite banded ``m`` for ``rhs`` (P,) or (P, r)
    (:func:`banded_factor`)."""
    return banded_factor(m)(np.asarray(rhs, float))


#: Relative tolerance of the KKT checks of :func:`bounded_least_squares` (a bounded unknown
#: counts as violating its bound or its multiplier as negative beyond this, relative to the
#: largest unknown or multiplier).
KKT_RTOL = 1e-11
#: Block swaps of the principal pivoting before it swaps one unknown at a time.
BPP_FULL_SWAPS = 3


def bounded_least_squares(
    solve_fixed, gradient, bounded: np.ndarray, scales=(0.0, 0.0), max_iter: int = 10_000
):
    """The exact minimiser of a strictly convex quadratic ``q(x)`` subject to ``x_i >= 0`` for
    the unknowns ``bounded`` (indices), by block principal pivoting (Judice and Pires; Kim
    and Park for non-negative least squares): each step fixes a set of bounded unknowns at
    zero, solves for the others (``solve_fixed(fixed)`` with ``fixed`` a bool mask over
    ``bounded``; returns the full ``x`` with those at zero) and takes the gradient of ``q``
    (``gradient(x)``, the multipliers of the fixed bounds) until the KKT conditions hold:
    the free unknowns non-negative, the multipliers of the fixed ones non-negative. A block
    swap of all infeasible unknowns runs while the number of infeasible ones falls, else (at
    most :data:`BPP_FULL_SWAPS` times in a row) one swap of the last infeasible unknown
    (Murty's rule, which ends in finitely many steps). ``scales``: the sizes of the unknowns
    and of the gradient below which a sign is round-off (:data:`KKT_RTOL` of the larger of
    them and the largest value at the step). Returns ``x`` and the steps taken."""
    bounded = np.asarray(bounded)
    fixed = np.zeros(len(bounded), bool)
    best, chances = len(bounded) + 1, BPP_FULL_SWAPS
    for step in range(1, max_iter + 1):
        x = solve_fixed(fixed)
        xb = x[bounded]
        grad = np.asarray(gradient(x))[bounded]
        tol_x = KKT_RTOL * max(float(np.max(np.abs(xb), initial=0.0)), scales[0], 1e-300)
        tol_g = KKT_RTOL * max(float(np.max(np.abs(grad), initial=0.0)), scales[1], 1e-300)
        bad = (~fixed & (xb < -tol_x)) | (fixed & (grad < -tol_g))
        n_bad = int(bad.sum())
        if n_bad == 0:
            return x, step
        if n_bad < best:
            best, chances = n_bad, BPP_FULL_SWAPS
            fixed ^= bad
        elif chances > 0:
            chances -= 1
            fixed ^= bad
        else:
            fixed[np.flatnonzero(bad)[-1]] ^= True
    raise RuntimeError("bounded least squares did not converge")


def sparse_problem(design, penalty, target, lam, lower):
    """The callbacks of :func:`bounded_least_squares` for the explicit (dense or sparse)
    problem ``argmin |design x - target|^2 + lam |penalty x|^2, x >= lower`` with finite
    ``lower`` of the bounded unknowns shifted to zero: returns (solve_fixed, gradient,
    bounded indices, shift, scales), the answer being ``x + shift``."""
    import scipy.sparse as sp

    a = sp.csr_matrix(design)
    r = sp.csr_matrix(penalty)
    lower = np.asarray(lower, float)
    bounded = np.flatnonzero(np.isfinite(lower))
    shift = np.where(np.isfinite(lower), lower, 0.0)
    y = np.asarray(target, float) - a @ shift
    ry = -(r @ shift)
    m = normal_matrix(a, r, lam).tocsc()
    rhs = a.T @ y + lam * (r.T @ ry)

    def solve_fixed(fixed):
        import scipy.sparse as sp

        keep = np.ones(a.shape[1], bool)
        keep[bounded[fixed]] = False
        x = np.zeros(a.shape[1])
        sub = m[keep][:, keep]
        import scipy.sparse.linalg as spla

        x[keep] = spla.spsolve(sp.csc_matrix(sub), rhs[keep])
        return x

    def gradient(x):
        return m @ x - rhs

    scales = (float(np.max(np.abs(shift), initial=0.0)), float(np.max(np.abs(rhs), initial=0.0)))
    return solve_fixed, gradient, bounded, shift, scales
