"""Speed of the two dynamics stages against their engines' bare calls, and the arithmetic of
the workflow benchmark (``snakemake --cores 2 benchmark``).

Each timing repeats a run and keeps the fastest repeat (the one least disturbed by other
processes), alternating the stage and its bare reference so that both see the same load.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable

import mujoco
import numpy as np
import pinocchio as pin

from .engines import CoordinateMap, pinocchio_body_joints
from .inverse_dynamics import mujoco_inverse_dynamics, pinocchio_inverse_dynamics
from .loads import FootLoads
from .simulation import TrackingGains, simulate_tracking

#: Joint damping (N m s/rad) of the unactuated model in the bare mj_step run: it tumbles
#: freely, and light damping (integrated implicitly, at no extra cost) keeps it from going
#: unstable, which would make MuJoCo reset the data and the timing meaningless.
BARE_DAMPING_NM_S_PER_RAD = 0.5


def fastest(runs: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Best wall time (s) of each callable over ``repeats`` rounds, run in turn each round."""
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start = time.perf_counter()
            run()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def simulation_speed(
    mj: mujoco.MjModel,
    cmap: CoordinateMap,
    time_s: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    *,
    ic_s: float | None = None,
    gains: TrackingGains | None = None,
    timestep_s: float = 0.001,
    repeats: int = 5,
) -> dict:
    """Steps per second of the whole tracking simulation (:func:`simulate_tracking`, input
    preparation included) and of as many bare ``mj_step`` calls on the same model from the
    first simulated state, and their ratio (simulation / mj_step)."""
    gains = gains or TrackingGains()

    def simulate():
        return simulate_tracking(
            mj, cmap, time_s, q, v, a, loads, gains, timestep_s=timestep_s, ic_s=ic_s
        )

    result = simulate()  # warm-up, and the number of steps
    bare = copy.deepcopy(mj)
    bare.opt.timestep = result.timestep_s
    bare.dof_damping[:] = BARE_DAMPING_NM_S_PER_RAD
    data = mujoco.MjData(bare)
    i0 = int(np.searchsorted(time_s, result.time_s[0] - 1e-9))
    qpos, qvel = cmap.to_mujoco(q[i0]), cmap.to_mujoco(v[i0])
    n_steps, step = result.n_steps, mujoco.mj_step

    def steps():
        mujoco.mj_resetData(bare, data)
        data.qpos[:], data.qvel[:] = qpos, qvel
        for _ in range(n_steps):
            step(bare, data)

    best = fastest({"simulation": simulate, "mj_step": steps}, repeats)
    if data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
        raise RuntimeError("the bare mj_step run went unstable; its timing is not valid")
    sim, bare_rate = n_steps / best["simulation"], n_steps / best["mj_step"]
    return {
        "steps": n_steps,
        "simulation_steps_per_s": sim,
        "mj_step_steps_per_s": bare_rate,
        "ratio": sim / bare_rate,
    }


def inverse_dynamics_speed(
    mj: mujoco.MjModel,
    pm: pin.Model,
    cmap: CoordinateMap,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    *,
    repeats: int = 5,
) -> dict:
    """Frames per second of the inverse dynamics with the foot loads
    (:func:`pinocchio_inverse_dynamics`) and of bare ``pin.rnea`` on the same frames (no
    loads), their ratio, and the frames per second of MuJoCo's cross-check
    (:func:`mujoco_inverse_dynamics`). Both Pinocchio runs use the same ``pin.Data``, and the
    stage's time includes its conversion of the coordinates to Pinocchio's order."""
    body_joint = pinocchio_body_joints(mj, pm)
    qp, vp, ap = cmap.to_pinocchio(q), cmap.to_pinocchio(v), cmap.to_pinocchio(a)
    data = pm.createData()

    def bare():
        for qk, vk, ak in zip(qp, vp, ap, strict=True):
            pin.rnea(pm, data, qk, vk, ak)

    best = fastest(
        {
            "rnea": bare,
            "pinocchio": lambda: pinocchio_inverse_dynamics(
                pm, cmap, body_joint, q, v, a, loads, data=data
            ),
            "mujoco": lambda: mujoco_inverse_dynamics(mj, cmap, q, v, a, loads),
        },
        repeats,
    )
    n = len(q)
    rates = {name: n / seconds for name, seconds in best.items()}
    return {
        "frames": n,
        "inverse_dynamics_frames_per_s": rates["pinocchio"],
        "rnea_frames_per_s": rates["rnea"],
        "ratio": rates["pinocchio"] / rates["rnea"],
        "mujoco_check_frames_per_s": rates["mujoco"],
    }


def linear_fit(n: np.ndarray, y: np.ndarray) -> dict:
    """Least-squares line ``y = intercept + slope n`` and its coefficient of determination;
    ``per_case_spread``: largest relative deviation of ``y / n`` from its mean."""
    n, y = np.asarray(n, float), np.asarray(y, float)
    slope, intercept = np.polyfit(n, y, 1)
    residual = y - (intercept + slope * n)
    total = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residual**2)) / total if total > 0 else 1.0
    per_case = y / n
    spread = float(np.max(np.abs(per_case / per_case.mean() - 1.0)))
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2, "spread": spread}
