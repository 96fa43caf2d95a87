"""Wall and CPU time of a no-op Snakemake run (everything built), best of N.

    python tools/noop_time.py [--repeats N] [--dry-run] [SNAKEMAKE ARGS ...]

Runs ``snakemake --cores 2`` (with ``--dry-run``: ``snakemake --cores 2 -n``) in the current
directory N times (default 3) and prints each run's wall and CPU (user + system) seconds and
the best of each. The workflow must be built: a dry run first checks that nothing is to be
done, and stops otherwise (the runs would time the jobs, not the planning). The wall time is
what a user waits; the CPU time is less disturbed by other processes on a shared machine.
``python -X importtime -m snakemake --cores 2 2> imports.txt`` shows where the imports go,
``python -m cProfile -s cumulative -m snakemake --cores 2`` the rest.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time


def timed_run(args: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of one Snakemake run; raises if it did anything."""
    before = os.times()
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", *args], capture_output=True, text=True
    )
    wall = time.perf_counter() - start
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )
    out = proc.stdout + proc.stderr
    if proc.returncode or "Nothing to be done" not in out:
        raise SystemExit(f"snakemake {' '.join(args)} is not a no-op here:\n{out[-2000:]}")
    return wall, cpu


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--dry-run", action="store_true", help="time snakemake -n")
    args, extra = parser.parse_known_args(argv)
    sm_args = ["--cores", "2", *(["-n"] if args.dry_run else []), *extra]
    timed_run(["--cores", "2", "-n", *extra])  # nothing to do, or stop before running jobs
    walls, cpus = [], []
    for k in range(args.repeats):
        wall, cpu = timed_run(sm_args)
        walls.append(wall)
        cpus.append(cpu)
        print(f"run {k + 1}: wall {wall:.2f} s, cpu {cpu:.2f} s")
    print(f"no-op snakemake {' '.join(sm_args)}: best wall {min(walls):.2f} s, "
          f"best cpu {min(cpus):.2f} s (of {args.repeats})")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
