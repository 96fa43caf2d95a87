"""Speed of the tracking simulation against bare MuJoCo stepping on the same model.

Usage::

    python workflow/scripts/benchmark_simulation.py MODEL.xml KINEMATICS.parquet [GRF.parquet]
        [--repeats N] [--timestep-s H] [--start-s T] [--end-s T]

Without a GRF table the feet are unloaded (flight). The whole call of
:func:`aclmoments.simulation.simulate_tracking` (input preparation included) is timed, then as
many ``mujoco.mj_step`` calls on the same model, started from the first input state; each is
repeated and the fastest repeat counts. Prints the steps per second of both and their ratio
(simulation / mj_step), and the tracking RMS of the run.
"""

import argparse
import time
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd

from aclmoments.com import state_arrays
from aclmoments.engines import coordinate_map, load_mujoco, load_pinocchio
from aclmoments.loads import FootLoads
from aclmoments.simulation import (
    TrackingGains,
    simulate_tracking,
    steady_mask,
    tracking_rms_deg,
)

BARE_DAMPING_NM_S_PER_RAD = 0.5


def time_mj_step(mj: mujoco.MjModel, qpos: np.ndarray, qvel: np.ndarray, n_steps: int) -> float:
    """Seconds for ``n_steps`` calls of mj_step from the given state (at the simulation's
    step size); raises if MuJoCo flagged the run unstable."""
    d = mujoco.MjData(mj)
    d.qpos[:] = qpos
    d.qvel[:] = qvel
    step = mujoco.mj_step
    start = time.perf_counter()
    for _ in range(n_steps):
        step(mj, d)
    elapsed = time.perf_counter() - start
    if d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
        raise RuntimeError("the bare mj_step run went unstable; its timing is not valid")
    return elapsed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", type=Path)
    parser.add_argument("kinematics", type=Path)
    parser.add_argument("grf", type=Path, nargs="?")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--timestep-s", type=float, default=0.001)
    parser.add_argument("--start-s", type=float, default=None)
    parser.add_argument("--end-s", type=float, default=None)
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")

    mj = load_mujoco(args.model)
    cmap = coordinate_map(mj, load_pinocchio(args.model))
    kinematics = pd.read_parquet(args.kinematics)
    time_s = kinematics["time_s"].to_numpy(float)
    q, v, a = state_arrays(kinematics)
    loads, ic_s = None, None
    if args.grf is not None:
        grf = pd.read_parquet(args.grf)
        loads = FootLoads.from_table(grf)
        if "time_from_ic_s" in grf:  # initial contact, for the start condition
            ic_s = float((grf["time_s"] - grf["time_from_ic_s"]).median())
    gains = TrackingGains()

    def run():
        return simulate_tracking(
            mj,
            cmap,
            time_s,
            q,
            v,
            a,
            loads,
            gains,
            timestep_s=args.timestep_s,
            start_s=args.start_s,
            end_s=args.end_s,
            ic_s=ic_s,
        )

    result = run()  # warm-up (and the result to report)
    n_steps = result.n_steps
    sim_s = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        run()
        sim_s.append(time.perf_counter() - start)

    mj_bare = mujoco.MjModel.from_xml_path(str(args.model))
    mj_bare.opt.timestep = result.timestep_s
    # The unactuated model tumbles freely; light joint damping (integrated implicitly by the
    # model's integrator, at no extra cost) keeps it from going unstable, which would make
    # MuJoCo reset the data and the timing meaningless.
    mj_bare.dof_damping[:] = BARE_DAMPING_NM_S_PER_RAD
    i0 = int(np.searchsorted(time_s, result.time_s[0] - 1e-9))
    qpos, qvel = cmap.to_mujoco(q[i0]), cmap.to_mujoco(v[i0])
    time_mj_step(mj_bare, qpos, qvel, min(n_steps, 200))  # warm-up
    step_s = [time_mj_step(mj_bare, qpos, qvel, n_steps) for _ in range(args.repeats)]

    sim_rate = n_steps / min(sim_s)
    step_rate = n_steps / min(step_s)
    rms = tracking_rms_deg(result, steady_mask(result))
    print(f"model            {args.model}")
    print(f"kinematics       {args.kinematics}")
    print(f"grf              {args.grf if args.grf is not None else 'none (flight, no load)'}")
    if ic_s is not None:
        print(f"initial contact  {ic_s:.3f} s")
    print(
        f"run              {result.time_s[0]:.3f} to {result.time_s[-1]:.3f} s, {n_steps} steps "
        f"of {result.timestep_s * 1e3:.3f} ms, best of {args.repeats}"
    )
    print(f"simulation       {sim_rate:12.0f} steps/s  ({min(sim_s) * 1e3:.1f} ms per run)")
    print(f"bare mj_step     {step_rate:12.0f} steps/s  ({min(step_s) * 1e3:.1f} ms)")
    print(f"ratio            {sim_rate / step_rate:12.3f}  (simulation / mj_step)")
    print(f"tracking RMS     max {rms.max():.3f} deg ({rms.idxmax()}), after the first 20 ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
