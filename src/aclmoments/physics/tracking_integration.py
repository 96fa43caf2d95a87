"""The semi-implicit integration of the tracking simulation
(:func:`aclmoments.physics.simulation.simulate_tracking`; the method is in the docstring of
:mod:`aclmoments.physics.simulation`): the input on the grid of integration steps
(:func:`step_grid`), the foot loads on it (:func:`grid_loads`), the free coordinates' block
of the sparse mass matrix (:func:`free_block_gather`) and the loop over the steps
(:func:`integrate_steps`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.linalg import lapack

from .engines import CoordinateMap
from .loads import SIDES, FootLoads

#: Body that carries each foot's load.
FOOT_BODIES = {side: f"{side}_foot" for side in SIDES}


def _hermite_grid(x: np.ndarray, dx: np.ndarray, step_s: float, sub: int) -> np.ndarray:
    """Cubic Hermite interpolant of samples ``x`` with slopes ``dx`` (N, n) at ``sub`` equal
    sub-steps per interval: ((N - 1) sub + 1, n); exact on the samples."""
    if sub == 1:
        return x.copy()
    s = (np.arange(sub) / sub)[None, :, None]
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    x0, x1 = x[:-1, None, :], x[1:, None, :]
    d0, d1 = dx[:-1, None, :] * step_s, dx[1:, None, :] * step_s
    inner = h00 * x0 + h10 * d0 + h01 * x1 + h11 * d1
    return np.concatenate([inner.reshape(-1, x.shape[1]), x[-1:]], axis=0)


def _linear_grid(x: np.ndarray, sub: int) -> np.ndarray:
    """Linear interpolant of samples ``x`` (N, n) at ``sub`` equal sub-steps per interval:
    ((N - 1) sub + 1, n); exact on the samples."""
    if sub == 1:
        return x.copy()
    s = (np.arange(sub) / sub)[None, :, None]
    inner = (1 - s) * x[:-1, None, :] + s * x[1:, None, :]
    return np.concatenate([inner.reshape(-1, x.shape[1]), x[-1:]], axis=0)


def _sparse_block_index(mj: mujoco.MjModel, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Index into ``MjData.M`` (sparse, nM) of every entry of the dense block M[rows, cols],
    -1 where the block is structurally zero."""
    scratch = mujoco.MjData(mj)
    scratch.M[:] = np.arange(1, mj.nM + 1, dtype=float)
    dense = np.zeros((mj.nv, mj.nv))
    mujoco.mj_fullM(mj, scratch, dense)
    return dense[np.ix_(rows, cols)].astype(np.int64) - 1


@dataclass(frozen=True, eq=False)
class StepGrid:
    """The run's input on the integration step grid, in MuJoCo order.

    ``qm``, ``vm``, ``am`` (K, nv): positions, velocities, accelerations at the K samples of
    the run; ``q_grid``, ``v_grid``, ``a_grid`` ((K - 1) sub + 1, nv) on the steps (cubic
    Hermite for q and v, linear for a, the free accelerations zero); ``qdes``
    (n_steps + 2, nf): the desired free angles on the grid plus one step past the end;
    ``t_grid`` (n_steps + 1,): the step times (s), exactly the samples' every ``sub`` steps;
    ``h``: the step (s)."""

    sub: int
    h: float
    qm: np.ndarray
    vm: np.ndarray
    am: np.ndarray
    q_grid: np.ndarray
    v_grid: np.ndarray
    a_grid: np.ndarray
    qdes: np.ndarray
    t_grid: np.ndarray
    n_steps: int


def step_grid(
    cmap: CoordinateMap,
    arrays: dict[str, np.ndarray],
    i0: int,
    i1: int,
    fi: np.ndarray,
    step: float,
    timestep_s: float,
    t_win: np.ndarray,
) -> StepGrid:
    """The input rows ``i0`` to ``i1`` (of ``arrays``, in ``cmap.names`` order) on the grid of
    ``sub = ceil(step / timestep_s)`` equal steps per sample interval (:class:`StepGrid`);
    ``fi``: MuJoCo indices of the free coordinates, ``t_win`` (K,): the run's sample times."""
    sub = max(1, math.ceil(step / timestep_s - 1e-9))
    h = step / sub
    qm = cmap.to_mujoco(arrays["q"][i0 : i1 + 1])
    vm = cmap.to_mujoco(arrays["v"][i0 : i1 + 1])
    am = cmap.to_mujoco(arrays["a"][i0 : i1 + 1])
    q_grid = _hermite_grid(qm, vm, step, sub)
    v_grid = _hermite_grid(vm, am, step, sub)
    a_grid = _linear_grid(am, sub)
    a_grid[:, fi] = 0.0  # free accelerations are unknowns: mj_rne gives c + M_:p qdd_p
    n_steps = q_grid.shape[0] - 1
    # Desired free angles on the grid plus one step past the end (Taylor extrapolation): the
    # step that starts at the last sample gives that sample's torque.
    qdes = np.empty((n_steps + 2, len(fi)))
    qdes[:-1] = q_grid[:, fi]
    qdes[-1] = qm[-1, fi] + h * vm[-1, fi] + 0.5 * h * h * am[-1, fi]
    t_grid = t_win[0] + h * np.arange(n_steps + 1)
    t_grid[::sub] = t_win  # exactly on the samples
    return StepGrid(sub, h, qm, vm, am, q_grid, v_grid, a_grid, qdes, t_grid, n_steps)


def grid_loads(
    mj: mujoco.MjModel, loads: FootLoads, lt: np.ndarray, t_grid: np.ndarray, n_steps: int
) -> tuple[list, np.ndarray]:
    """The foot loads (sampled at ``lt`` (L,), s) on the step times ``t_grid``
    (n_steps + 1,), linear in time: per loaded foot (body id, force (n_steps + 1, 3) N,
    moment (n_steps + 1, 3) N m, COP (n_steps + 1, 3) m, loaded flags (n_steps + 1,)), and
    the flags (n_steps + 1,) of the steps on which some foot is loaded."""
    active_sides = []
    for side in SIDES:
        force = np.column_stack(
            [np.interp(t_grid, lt, loads.force_N[side][:, k]) for k in range(3)]
        )
        moment = np.zeros_like(force)
        moment[:, 2] = np.interp(t_grid, lt, loads.free_moment_Nm[side])
        cop = np.column_stack([np.interp(t_grid, lt, loads.cop_m[side][:, k]) for k in range(3)])
        on = np.any(force != 0.0, axis=1) | (moment[:, 2] != 0.0)
        if on.any():
            body = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, FOOT_BODIES[side])
            if body < 0:
                raise ValueError(
                    f"the {side} foot is loaded but the model has no body {FOOT_BODIES[side]!r}"
                )
            active_sides.append((body, force, moment, cop, on))
    any_load = np.zeros(n_steps + 1, bool)
    for *_, on in active_sides:
        any_load |= on
    return active_sides, any_load


def free_block_gather(
    mj: mujoco.MjModel, fi: np.ndarray, diag_add: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """How the implicit matrix (nf, nf) of the free coordinates (MuJoCo indices ``fi``) is
    filled from the sparse mass matrix ``MjData.M``: the flat indices ``dest`` of its
    structurally nonzero entries, their indices ``src`` in ``MjData.M`` and the values
    ``base`` that the step adds to them (``diag_add`` (nf,) on the diagonal)."""
    block = _sparse_block_index(mj, fi, fi)
    if np.any(np.diag(block) < 0):
        raise RuntimeError("internal: the free block of M lacks its diagonal")
    block = block.ravel()
    dest = np.flatnonzero(block >= 0)
    src = block[dest]
    base = np.diag(diag_add).ravel()[dest]
    return dest, src, base


def integrate_steps(
    mj: mujoco.MjModel,
    grid: StepGrid,
    fi: np.ndarray,
    n_samples: int,
    drive: np.ndarray,
    coef_q: np.ndarray,
    coef_v: np.ndarray,
    loaded: tuple[list, np.ndarray],
    gather: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The semi-implicit run over the step grid (the method is in the docstring of
    :mod:`aclmoments.physics.simulation`): per step the free accelerations (nf,) solve
    ``(M_ff + diag_add) qdd = drive[k + 1] - coef_q q - coef_v v + Q_ext,f - rne_f``, with
    ``drive`` (n_steps + 2, nf) and ``coef_q``, ``coef_v`` (nf,); ``loaded``:
    :func:`grid_loads`; ``gather``: :func:`free_block_gather` (``M_ff + diag_add``).

    Returns the free state (n_steps + 2, 2 nf) at each grid point (angles rad, then
    velocities rad/s), the free accelerations (n_steps + 1, nf) of each step, rad/s^2, and
    the full qpos and qvel (``n_samples``, nv) at the samples."""
    sub, h, n_steps = grid.sub, grid.h, grid.n_steps
    q_grid, v_grid, a_grid = grid.q_grid, grid.v_grid, grid.a_grid
    active_sides, any_load = loaded
    dest, src, base = gather
    nf = len(fi)
    mat = np.zeros((nf, nf))
    mat_flat = mat.reshape(-1)  # a view: writing mat_flat fills mat

    # ---- the loop ---------------------------------------------------------------------------
    d = mujoco.MjData(mj)
    qpos, qvel, qacc, sparse_m = d.qpos, d.qvel, d.qacc, d.M
    bias = np.zeros(mj.nv)
    qext = np.zeros(mj.nv)
    state = np.empty(2 * nf)
    state[:nf] = grid.qm[0, fi]
    state[nf:] = grid.vm[0, fi]
    qf, vf = state[:nf], state[nf:]  # views
    # rec_state[k] is the state at grid point k, rec_acc[k] the acceleration of step k (from k
    # to k + 1); the extra last entries belong to the step after the last sample.
    rec_state = np.empty((n_steps + 2, 2 * nf))
    rec_acc = np.empty((n_steps + 1, nf))
    rec_qpos = np.empty((n_samples, mj.nv))
    rec_qvel = np.empty((n_samples, mj.nv))
    rec_state[0] = state
    kinematics, com_pos, make_m, com_vel, rne = (
        mujoco.mj_kinematics,
        mujoco.mj_comPos,
        mujoco.mj_makeM,
        mujoco.mj_comVel,
        mujoco.mj_rne,
    )
    apply_ft = mujoco.mj_applyFT
    dposv = lapack.dposv
    for k in range(n_steps + 1):
        qpos[:] = q_grid[k]
        qpos[fi] = qf
        qvel[:] = v_grid[k]
        qvel[fi] = vf
        qacc[:] = a_grid[k]
        if k % sub == 0:
            rec_qpos[k // sub] = qpos
            rec_qvel[k // sub] = qvel
        kinematics(mj, d)
        com_pos(mj, d)
        make_m(mj, d)
        com_vel(mj, d)
        rne(mj, d, 1, bias)
        rhs = drive[k + 1] - coef_q * qf - coef_v * vf - bias[fi]
        if any_load[k]:
            qext[:] = 0.0
            for body, force, moment, cop, on in active_sides:
                if on[k]:
                    apply_ft(mj, d, force[k], moment[k], cop[k], body, qext)
            rhs += qext[fi]
        mat_flat[dest] = sparse_m[src] + base
        _, acc, info = dposv(mat, rhs)
        if info != 0:
            raise RuntimeError(f"step {k}: the implicit matrix is not positive definite")
        vf += h * acc
        qf += h * vf
        rec_state[k + 1] = state
        rec_acc[k] = acc
    return rec_state, rec_acc, rec_qpos, rec_qvel
