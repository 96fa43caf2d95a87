"""Speed of the tracking simulation and of the inverse dynamics of one case against their
engines' bare calls (mj_step and pin.rnea on the same model), outside the workflow.

Usage::

    python workflow/scripts/benchmark_simulation.py MODEL.xml KINEMATICS.parquet [GRF.parquet]
        [--repeats N]

Without a GRF table the feet are unloaded (flight).
The same measurements for the sample case are part of ``snakemake --cores 2 benchmark``.
"""

import argparse
from pathlib import Path

from aclmoments import benchmark, engines, io
from aclmoments.com import state_arrays
from aclmoments.loads import FootLoads


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", type=Path)
    parser.add_argument("kinematics", type=Path)
    parser.add_argument("grf", type=Path, nargs="?")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    mj, pm, cmap = engines.load_model(args.model)
    kin, _ = io.read_table(args.kinematics)
    q, v, a = state_arrays(kin)
    loads, ic = None, None
    if args.grf is not None:
        grf, meta = io.read_table(args.grf)
        loads = FootLoads.from_table(grf)
        ic = meta.get("diagnostics", {}).get("ic_time_s")
    print(f"grf               {args.grf if args.grf else 'none (flight, no load)'}")
    sim = benchmark.simulation_speed(
        mj, cmap, kin["time_s"].to_numpy(), q, v, a, loads, ic_s=ic, repeats=args.repeats
    )
    idyn = benchmark.inverse_dynamics_speed(mj, pm, cmap, q, v, a, loads, repeats=args.repeats)
    print(f"simulation        {sim['simulation_steps_per_s']:10.0f} steps/s ({sim['steps']} steps)")
    print(f"bare mj_step      {sim['mj_step_steps_per_s']:10.0f} steps/s")
    print(f"ratio             {sim['ratio']:10.2f}")
    print(f"inverse dynamics  {idyn['inverse_dynamics_frames_per_s']:10.0f} frames/s")
    print(f"bare pin.rnea     {idyn['rnea_frames_per_s']:10.0f} frames/s")
    print(f"ratio             {idyn['ratio']:10.2f}")
    print(f"MuJoCo check      {idyn['mujoco_check_frames_per_s']:10.0f} frames/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
