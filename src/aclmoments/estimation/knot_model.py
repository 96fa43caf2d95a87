"""The linear model of the consistent GRF fit (:mod:`aclmoments.estimation.consistent_fit`)
in a local basis, so that its design, penalty and normal equations are banded and its cost
is linear in the length of the trial (:class:`KnotModel`).

The model: the unknowns ``u = (p0, v0, f_1 .. f_F)`` (initial position and velocity, the
force at the free knots in body weights) give the COM at the pose frames
``p(t_k) = p0 + v0 t_k + sum_l f_l phi_l(t_k)``, where ``phi_l`` is the double trapezoid
integral, on the analysis grid, of knot ``l``'s piecewise-linear (hat) function, linearly
interpolated to the frame times: exactly the model of the dense design it replaces. After
the last grid sample where its hat is non-zero, ``phi_l`` is exactly linear in time (the
velocity it adds is constant), ``a_l + b_l t``: its "tail". So is every combination of three
consecutive columns of ``(1, t, phi_1, ...)``, and the one whose tails cancel,
``psi_j = w_j0 g_j + w_j1 g_(j+1) + g_(j+2)``, vanishes outside a few knot intervals: a
discrete B-spline. The ``F`` such combinations and the last two columns span the same model
(``u = T c``, ``T`` banded and invertible), and in the coefficients ``c`` each pose frame
touches only a few unknowns, the roughness penalty (second differences of the knot forces,
``R T``) a few more: the normal matrix is banded.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # SciPy is imported where it is used: a job's start-up stays light
    import scipy.sparse as sp

from ..physics.loads import intervals


@dataclass
class Chain:
    """The model in the local basis over a subset of the free knots (the others held at
    zero force): ``design`` (K, P) and ``penalty`` (R, P) sparse, ``to_u`` (2 + F, P) sparse
    (the unknowns ``u`` of the full model from the coefficients ``c``), ``keep`` (F,) bool."""

    design: sp.csr_matrix
    penalty: sp.csr_matrix
    to_u: sp.csr_matrix
    keep: np.ndarray


class KnotModel:
    """The consistent fit's linear model for one contact mask (see the module docstring).

    Parameters
    ----------
    t : (N,) the analysis grid (s from its first sample); fit_t : (K,) the pose frames'
    times (s, increasing); loaded : (N,) bool; knot_s : knot spacing (s); scale : the
    acceleration (m/s^2) of one unit of knot force (g for forces in body weights);
    impact : (duration s, factor) of the impact window of the penalty.

    Attributes
    ----------
    knot_t : (F,) the free knots' times; n_free : F; grid_force : (N, F) sparse, the force on
    ``t`` per unit knot force; d2 : (R, 2 + F) sparse, the penalty on ``u``.
    """

    def __init__(self, t, fit_t, loaded, knot_s, scale, impact=(0.0, 1.0)):
        t = np.asarray(t, float)
        self.t, self.fit_t = t, np.asarray(fit_t, float)
        knots, fixed_zero = _knots(t, loaded, knot_s)
        self.empty = not knots
        if self.empty:
            return
        free = ~np.concatenate(fixed_zero)
        self.knot_t = np.concatenate(knots)[free]
        self.n_free = int(free.sum())
        self.d2 = _penalty(knots, free, impact)
        self.grid_force = _grid_basis(t, knots, free)
        self._integrals(scale)
        self._frames()

    # -- the knots' double integrals and the frames they reach ----------------------------

    def _integrals(self, scale):
        """Per free knot: the first grid index of its local table (``i0``), the last grid
        sample of its hat (``last``), the table of its double integral from ``i0`` to
        ``last + 1`` (times ``scale``) and its tail ``a + b t`` after ``last``."""
        import scipy.sparse as sp

        t, n = self.t, len(self.t)
        bcsc = sp.csc_matrix(self.grid_force)
        bcsc.eliminate_zeros()
        bcsc.sort_indices()
        counts = np.diff(bcsc.indptr)
        if np.any(counts == 0):
            raise ValueError("a knot of the consistent fit has no sample of the analysis grid")
        first = bcsc.indices[bcsc.indptr[:-1]]
        last = bcsc.indices[bcsc.indptr[1:] - 1]
        i0 = np.maximum(first - 1, 0)
        width = int(np.max(last + 2 - i0))
        dt_last = t[-1] - t[-2]
        grid = i0[:, None] + np.arange(width)[None, :]
        # The grid (extended past its end at its last step: the tail of the last knots).
        t_ext = np.where(grid < n, t[np.minimum(grid, n - 1)], t[-1] + (grid - n + 1) * dt_last)
        force = np.zeros((self.n_free, width))
        cols = np.repeat(np.arange(self.n_free), counts)
        force[cols, bcsc.indices - i0[cols]] = bcsc.data
        step = np.diff(t_ext, axis=1)
        vel = np.zeros_like(force)
        vel[:, 1:] = np.cumsum(0.5 * (force[:, 1:] + force[:, :-1]) * step, axis=1)
        pos = np.zeros_like(force)
        pos[:, 1:] = np.cumsum(0.5 * (vel[:, 1:] + vel[:, :-1]) * step, axis=1)
        end = last + 1 - i0  # the table's column of the first tail sample
        rows = np.arange(self.n_free)
        self.tail_b = vel[rows, end] * scale
        self.tail_a = pos[rows, end] * scale - self.tail_b * t_ext[rows, end]
        self.table = pos * scale
        self.i0, self.last = i0, last

    def _frames(self):
        """The grid interval (``fi``) and weight (``fw``) of each pose frame, as
        ``np.interp`` (clipped to the grid), and the interpolated grid time (``ft``)."""
        t = self.t
        i = np.clip(np.searchsorted(t, self.fit_t, side="right") - 1, 0, len(t) - 2)
        self.fi = i
        self.fw = np.clip((self.fit_t - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0)
        self.ft = t[i] * (1.0 - self.fw) + t[i + 1] * self.fw

    def _phi_grid(self, knot, i):
        """``phi`` of the free knots ``knot`` at grid indices ``i`` (arrays alike)."""
        out = self.tail_a[knot] + self.tail_b[knot] * self.t[np.minimum(i, len(self.t) - 1)]
        local = (i >= self.i0[knot]) & (i <= self.last[knot] + 1)
        out = np.where(i < self.i0[knot], 0.0, out)
        col = np.where(local, i - self.i0[knot], 0)
        return np.where(local, self.table[knot, col], out)

    def column_values(self, q, k):
        """The value of column ``q`` of the design in ``u`` (0: ones, 1: time, 2 + l: knot
        ``l``) at the pose frames ``k`` (arrays alike)."""
        knot = np.maximum(q - 2, 0)
        i, w = self.fi[k], self.fw[k]
        phi = (1.0 - w) * self._phi_grid(knot, i) + w * self._phi_grid(knot, i + 1)
        return np.where(q == 0, 1.0, np.where(q == 1, self.fit_t[k], phi))

    # -- the local basis ------------------------------------------------------------------

    def chain(self, keep: np.ndarray | None = None) -> Chain:
        """The model in the local basis over the free knots ``keep`` (F,) bool (default all;
        the others' force held at zero): see the module docstring."""
        import scipy.sparse as sp

        f_all = self.n_free
        keep = np.ones(f_all, bool) if keep is None else np.asarray(keep, bool)
        q = np.concatenate([[0, 1], 2 + np.flatnonzero(keep)])  # the columns g of u
        n_g = len(q)
        f = n_g - 2
        knot = np.maximum(q - 2, 0)
        tail = np.stack(
            [
                np.where(q == 0, 1.0, np.where(q == 1, 0.0, self.tail_a[knot])),
                np.where(q == 0, 0.0, np.where(q == 1, 1.0, self.tail_b[knot])),
            ],
            axis=1,
        )
        # psi_j = w0 g_j + w1 g_(j+1) + g_(j+2), tails cancelling.
        pair = np.stack([tail[:-2], tail[1:-1]], axis=2)  # (F, 2, 2), columns the tails
        w = np.linalg.solve(pair, -tail[2:][..., None])[..., 0] if f else np.zeros((0, 2))
        weights = np.column_stack([w, np.ones(f)])  # (F, 3)
        # The basis: psi_0 .. psi_(F-1), then g_F and g_(F+1) themselves.
        p = f + 2
        t_rows = np.concatenate([np.arange(f)[:, None] + np.arange(3), [[f], [f + 1]]], axis=None)
        t_cols = np.concatenate([np.repeat(np.arange(f), 3), [f, f + 1]])
        t_vals = np.concatenate([weights.ravel(), [1.0, 1.0]])
        to_g = sp.csr_matrix((t_vals, (t_rows, t_cols)), shape=(n_g, p))
        select = sp.csr_matrix((np.ones(n_g), (q, np.arange(n_g))), shape=(2 + f_all, n_g))
        to_u = (select @ to_g).tocsr()
        design = self._chain_design(q, weights)
        penalty = (self.d2 @ to_u).tocsr()
        return Chain(design, penalty, to_u, keep)

    def _chain_design(self, q, weights):
        """The design (K, F + 2) of the local basis over the columns ``q`` of ``u``."""
        import scipy.sparse as sp

        f = len(q) - 2
        k_fit = len(self.fit_t)
        i = self.fi
        # Columns started at a frame (non-zero at one of its grid samples) and finished
        # (exactly linear at both): x0 and x1 are both from the first.
        first, done = self.i0[q[2:] - 2], self.last[q[2:] - 2] + 1
        started = 2 + np.searchsorted(first, i, side="right")
        finished = 2 + np.searchsorted(done, i, side="right")
        lo = np.maximum(finished - 2, 0)
        hi = np.minimum(started - 1, f - 1)
        count = np.maximum(hi - lo + 1, 0)
        rows = np.repeat(np.arange(k_fit), count)
        j = lo[rows] + (np.arange(len(rows)) - np.repeat(np.cumsum(count) - count, count))
        vals = np.zeros(len(rows))
        for r in range(3):
            vals += weights[j, r] * self.column_values(q[j + r], rows)
        # The last two columns of u, where started.
        tail_rows, tail_cols, tail_vals = [], [], []
        for c in (f, f + 1):
            k = np.flatnonzero(started > c)
            tail_rows.append(k)
            tail_cols.append(np.full(len(k), c))
            tail_vals.append(self.column_values(np.full(len(k), q[c]), k))
        data = np.concatenate([vals, *tail_vals])
        idx = (np.concatenate([rows, *tail_rows]), np.concatenate([j, *tail_cols]))
        return sp.csr_matrix((data, idx), shape=(k_fit, f + 2))

    # -- the full model's gradient (the multipliers of the bounds) ------------------------

    def predict(self, u: np.ndarray) -> np.ndarray:
        """``A_u u`` (K,) or (K, m): the model's COM at the pose frames for the unknowns
        ``u`` (2 + F,) or (2 + F, m), without forming ``A_u``: the knots whose hats are over
        at a frame through prefix sums of their tails, the others from their tables."""
        u = np.asarray(u, float)
        flat = u.ndim == 1
        u = u.reshape(len(u), -1)
        f = u[2:]
        done = np.searchsorted(self.last + 1, self.fi, side="right")
        started = np.searchsorted(self.i0, self.fi, side="right")
        zero = np.zeros((1, u.shape[1]))
        pa = np.concatenate([zero, np.cumsum(f * self.tail_a[:, None], axis=0)])
        pb = np.concatenate([zero, np.cumsum(f * self.tail_b[:, None], axis=0)])
        out = u[0] + np.outer(self.fit_t, u[1]) + pa[done] + pb[done] * self.ft[:, None]
        count = started - done
        k = np.repeat(np.arange(len(self.fi)), count)
        knots = done[k] + (np.arange(len(k)) - np.repeat(np.cumsum(count) - count, count))
        np.add.at(out, k, f[knots] * self.column_values(knots + 2, k)[:, None])
        return out[:, 0] if flat else out

    def design_t_times(self, resid: np.ndarray) -> np.ndarray:
        """``A_u' resid`` (2 + F,) or (2 + F, m) for the design ``A_u`` (K, 2 + F) in ``u``
        and residuals (K,) or (K, m) at the pose frames, without forming ``A_u``: the local
        part of each column, and its tail ``a_l + b_l t`` from suffix sums."""
        resid = np.asarray(resid, float)
        flat = resid.ndim == 1
        resid = resid.reshape(len(resid), -1)
        out = np.empty((2 + self.n_free, resid.shape[1]))
        out[0], out[1] = resid.sum(axis=0), self.fit_t @ resid
        zero = np.zeros((1, resid.shape[1]))
        s0 = np.concatenate([np.cumsum(resid[::-1], axis=0)[::-1], zero])
        s1 = np.concatenate([np.cumsum((self.ft[:, None] * resid)[::-1], axis=0)[::-1], zero])
        start = np.searchsorted(self.fi, self.i0, side="left")
        tail = np.searchsorted(self.fi, self.last + 1, side="left")  # frames wholly in tail
        out[2:] = self.tail_a[:, None] * s0[tail] + self.tail_b[:, None] * s1[tail]
        count = tail - start
        knots = np.repeat(np.arange(self.n_free), count)
        k = start[knots] + (np.arange(len(knots)) - np.repeat(np.cumsum(count) - count, count))
        local = self.column_values(knots + 2, k)[:, None] * resid[k]
        np.add.at(out, 2 + knots, local)
        return out[:, 0] if flat else out


def _knots(t, loaded, knot_s):
    """The knots (one array per loaded interval) and which are fixed at zero force (the ends
    of an interval inside the trial), as the dense model had them."""
    n = len(t)
    knots, fixed_zero = [], []
    for a, b in intervals(loaded):
        ta, tb = t[a], t[min(b, n - 1)] if b < n else t[n - 1]
        if a > 0:
            ta = t[a - 1]  # the last flight sample: force zero there
        m = max(2, int(np.ceil((tb - ta) / knot_s)) + 1)
        fixed_zero.append(np.array([a > 0] + [False] * (m - 2) + [b < n]))
        knots.append(np.linspace(ta, tb, m))
    return knots, fixed_zero


def _penalty(knots, free, impact):
    """The second-difference penalty (R, 2 + F) sparse on ``u``: over every knot of each
    interval (its zero ends included), never across two; the rows centred within
    ``impact[0]`` s of the interval's start weigh ``impact[1]``."""
    import scipy.sparse as sp

    rows, cols, vals = [], [], []
    offset = row = 0
    for k in knots:
        m = len(k) - 2
        if m > 0:
            weight = np.sqrt(np.where(k[1:-1] - k[0] < impact[0], impact[1], 1.0))
            r = np.arange(row, row + m)
            for j, c in enumerate((1.0, -2.0, 1.0)):
                rows.append(r)
                cols.append(offset + np.arange(m) + j)
                vals.append(c * weight)
        offset += len(k)
        row += max(m, 0)
    n_all = offset
    idx = (np.concatenate(rows or [[]]), np.concatenate(cols or [[]]))
    d2 = sp.csr_matrix((np.concatenate(vals or [[]]), idx), shape=(row, n_all))
    return sp.hstack([sp.csr_matrix((row, 2)), d2[:, np.flatnonzero(free)]]).tocsr()


def _grid_basis(t, knots, free):
    """The hat functions of the free knots on the grid ``t`` (N, F) sparse, each interval's
    on the grid samples inside it."""
    import scipy.sparse as sp

    rows, cols, vals = [], [], []
    offset = 0
    for k in knots:
        lo, hi = np.searchsorted(t, k[0], side="left"), np.searchsorted(t, k[-1], side="right")
        tt = t[lo:hi]
        i = np.clip(np.searchsorted(k, tt, side="right") - 1, 0, len(k) - 2)
        w = (tt - k[i]) / (k[i + 1] - k[i])
        idx = np.arange(lo, hi)
        rows += [idx, idx]
        cols += [offset + i, offset + i + 1]
        vals += [1.0 - w, w]
        offset += len(k)
    full = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(len(t), offset),
    )
    return full[:, np.flatnonzero(free)].tocsr()
