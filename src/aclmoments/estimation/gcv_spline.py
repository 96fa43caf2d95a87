"""Cubic smoothing splines with the smoothing parameter chosen by generalised
cross-validation (:func:`gcv_smoothing_spline`, :class:`GCVSpline`).

Part of :mod:`aclmoments.estimation.smoothing` (see its docstring), which re-exports these names.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .signal_checks import _ZERO_RESIDUAL_RTOL, _as_signal, _as_time, _check_within

if TYPE_CHECKING:  # SciPy is imported where it is used: the moving average needs none of it
    from scipy.interpolate import BSpline

# GCV search: accept a smoothing parameter (in rescaled time units) within
# [_GCV_LAM_RANGE[0], _GCV_LAM_RANGE[1] * N], and rescale time at most _GCV_MAX_RESCALES times.
_GCV_LAM_RANGE = (1e-2, 0.1)
_GCV_MAX_RESCALES = 8


@dataclass(frozen=True, eq=False)
class GCVSpline:
    """Cubic smoothing splines, one per signal column, from :func:`gcv_smoothing_spline`.

    Attributes
    ----------
    splines : tuple of scipy.interpolate.BSpline, length M (1 for (N,) input)
        The fitted splines, one per column.
    lam : float or numpy.ndarray, shape (M,)
        Smoothing parameter of each spline, in the convention of
        :func:`scipy.interpolate.make_smoothing_spline`, in s^3.
        ``inf`` when the data lie exactly on a straight line (every value gives the same fit).
    t_min_s, t_max_s : float
        Interval of the data, in s; evaluation is restricted to it.
    one_dimensional : bool
        True if the input was (N,); evaluation then returns (K,) arrays.
    """

    splines: tuple[BSpline, ...]
    lam: float | NDArray[np.float64]
    t_min_s: float
    t_max_s: float
    one_dimensional: bool

    def __call__(self, t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """Evaluate the splines or their derivative of order ``nu``.

        Parameters
        ----------
        t : array_like, shape (K,)
            Times in s, within ``[t_min_s, t_max_s]``.
        nu : int, default 0
            Order of the derivative (0 = value). Derivatives above 3 are zero.

        Returns
        -------
        numpy.ndarray, shape (K,) or (K, M)
            Values in the unit of ``x`` per s**nu.
        """
        tt = np.asarray(t, dtype=float)
        if tt.ndim != 1:
            raise ValueError(f"t must have shape (K,); got shape {tt.shape}")
        if isinstance(nu, bool):
            raise ValueError(f"nu must be a non-negative integer; got {nu!r}")
        try:
            nu = operator.index(nu)
        except TypeError as exc:
            raise ValueError(f"nu must be a non-negative integer; got {nu!r}") from exc
        if nu < 0:
            raise ValueError(f"nu must be a non-negative integer; got {nu!r}")
        _check_within(tt, self.t_min_s, self.t_max_s, "t")
        out = np.stack([spl(tt, nu=nu) for spl in self.splines], axis=-1)
        return out[:, 0] if self.one_dimensional else out


def _recover_lam(spl: BSpline, t: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """Smoothing parameter of a fitted smoothing spline, from its optimality condition.

    The minimiser of ``sum (y_i - f(t_i))**2 + lam * int f''(u)**2 du`` is a natural cubic
    spline whose third derivative jumps at each data point by ``J_i = (y_i - f(t_i)) / lam``.
    ``lam`` is therefore the least-squares ratio ``sum r_i J_i / sum J_i**2``.
    """
    resid = y - spl(t)
    third = spl(0.5 * (t[:-1] + t[1:]), nu=3)
    jumps = np.diff(np.concatenate([[0.0], third, [0.0]]))
    denom = float(jumps @ jumps)
    if denom == 0.0:
        return math.inf
    return float(resid @ jumps) / denom


def _fit_gcv_column(t: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[BSpline, float]:
    """GCV smoothing spline of one column; returns the spline (in s) and lam (in s^3).

    :func:`scipy.interpolate.make_smoothing_spline` searches the GCV minimum with a bounded
    scalar minimiser on ``0 < lam < N`` in the units of ``t`` and an absolute tolerance of
    about 1e-5, so an optimum far below 1e-5 or above ``N`` is not found (with ``t`` in s and
    sampling at 100 Hz, typical optima are of order 1e-7 to 1e-3 s^3). The GCV criterion
    is invariant to a rescaling of time ``tau = (t - t0) / c`` (then ``lam_tau = lam / c**3``),
    so the fit is done on such a scale, starting with ``c`` = the mean sample step, and ``c``
    is adjusted until the optimum lies well inside the searched interval.
    """
    from scipy.interpolate import BSpline, make_smoothing_spline

    n = t.shape[0]
    # Data exactly on a straight line: every lam gives the same fit, lam is not identifiable.
    line = np.polyval(np.polyfit(t, y, 1), t)
    scale = max(float(np.max(np.abs(y))), float(np.finfo(float).tiny))
    straight = bool(np.max(np.abs(y - line)) <= _ZERO_RESIDUAL_RTOL * scale)

    lam_lo, lam_hi = _GCV_LAM_RANGE[0], _GCV_LAM_RANGE[1] * n
    lam_target = math.sqrt(lam_lo * lam_hi)
    step_s = (t[-1] - t[0]) / (n - 1)
    for _ in range(_GCV_MAX_RESCALES):
        tau = (t - t[0]) / step_s
        try:
            spl_tau = make_smoothing_spline(tau, y, lam=None)
        except ValueError as exc:
            raise ValueError(
                f"the GCV smoothing-spline fit failed ({exc}); the GCV criterion has no usable "
                "minimum for this signal, which is typical of data that are close to pure noise"
            ) from exc
        if straight:
            lam_tau = math.inf
            break
        lam_tau = _recover_lam(spl_tau, tau, y)
        if lam_lo <= lam_tau <= lam_hi:
            break
        if not math.isfinite(lam_tau):
            break
        ratio = lam_tau / lam_target if lam_tau > 0.0 else 1e-6
        step_s *= ratio ** (1.0 / 3.0)
    if not straight and not lam_lo <= lam_tau <= lam_hi:
        raise ValueError(
            "the GCV criterion has no minimum at a finite, positive smoothing parameter for "
            f"this signal (search ended at lam_tau = {lam_tau:.3g} in rescaled units); the "
            "data are close to noise-free or to pure noise"
        )
    spline = BSpline.construct_fast(t[0] + step_s * spl_tau.t, spl_tau.c, spl_tau.k)
    return spline, lam_tau * step_s**3


def gcv_smoothing_spline(time_s: ArrayLike, x: ArrayLike) -> GCVSpline:
    """Cubic smoothing spline per column, smoothing parameter chosen by GCV.

    Each column is fitted independently with
    :func:`scipy.interpolate.make_smoothing_spline` (``lam=None``), which minimises
    ``sum_i (x_i - f(t_i))**2 + lam * int f''(u)**2 du`` with ``lam`` chosen by generalised
    cross-validation (Woltring 1986; Wahba 1990). Because SciPy's search for the GCV minimum
    depends on the time unit, the fit is made on a rescaled time axis chosen so that the
    optimum lies inside SciPy's search interval, and mapped back to seconds; this changes
    neither the criterion nor the family of fits. SciPy does not return the chosen ``lam``;
    it is recovered from the fitted spline through the optimality condition (the jump of the
    third derivative at ``t_i`` equals the residual at ``t_i`` divided by ``lam``).

    The fit is a natural cubic spline: its second derivative is zero at the first and last
    sample, so accelerations near the ends are biased toward zero. GCV chooses ``lam`` for the
    values, not for their derivatives; second derivatives of the fit scatter about the truth
    from sample to sample.

    Parameters
    ----------
    time_s : array_like, shape (N,)
        Sample times in s, strictly increasing (need not be uniform). ``N >= 5``.
    x : array_like, shape (N,) or (N, M)
        Signal(s), time along axis 0, any unit. Must be finite.

    Returns
    -------
    GCVSpline
        Callable ``spline(t, nu=0)`` returning (K,) or (K, M) arrays; also holds the
        per-column :class:`scipy.interpolate.BSpline` objects (time in s) and ``lam`` values
        (s^3; ``inf`` for a column lying exactly on a straight line).

    Raises
    ------
    ValueError
        If ``x`` or ``time_s`` contain NaN/inf, shapes disagree, ``time_s`` is not strictly
        increasing, ``N < 5``, or the GCV criterion has no interior minimum.
    """
    arr = _as_signal(x)
    t = _as_time(time_s, arr.shape[0])
    if t.shape[0] < 5:
        raise ValueError(f"a smoothing spline needs at least 5 samples; got {t.shape[0]}")
    cols = arr.reshape(arr.shape[0], -1)
    splines = []
    lams = []
    for j in range(cols.shape[1]):
        spl, lam_j = _fit_gcv_column(t, np.ascontiguousarray(cols[:, j]))
        splines.append(spl)
        lams.append(lam_j)
    lam: float | NDArray[np.float64] = lams[0] if arr.ndim == 1 else np.asarray(lams)
    return GCVSpline(
        splines=tuple(splines),
        lam=lam,
        t_min_s=float(t[0]),
        t_max_s=float(t[-1]),
        one_dimensional=arr.ndim == 1,
    )
