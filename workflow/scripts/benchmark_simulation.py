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

from aclmoments.formats import io
from aclmoments.physics import engines
from aclmoments.studies import benchmark


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", type=Path)
    parser.add_argument("kinematics", type=Path)
    parser.add_argument("grf", type=Path, nargs="?")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    mj, pm, cmap = engines.load_model(args.model)
    kin, _ = io.read_table(args.kinematics)
    grf, meta = io.read_table(args.grf) if args.grf is not None else (None, None)
    sim, idyn = benchmark.case_speeds(mj, pm, cmap, kin, grf, meta, repeats=args.repeats)
    label = args.grf if args.grf else "none (flight, no load)"
    print("\n".join(benchmark.speed_lines(str(label), sim, idyn)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
