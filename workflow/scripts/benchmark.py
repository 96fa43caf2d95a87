"""Snakemake script of rule benchmark: how long the workflow takes, in temporary copies of the
repository, and how fast its two dynamics stages run against their engines' bare calls.

1. Full rebuild from clean with the configured cores, then the no-op rerun.
2. Job seconds per rule (from the rebuild's benchmarks/ files) and per case.
3. Simulation steps/s against bare mj_step, inverse dynamics frames/s against bare pin.rnea,
   on the rebuild's sample case.
4. Scale runs: N copies of the sample case under new ids (N from params.scale), wall time,
   job seconds and peak memory per job against N, with a least-squares line.
Prints the report and writes it to results/tables/benchmark.md.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from aclmoments import benchmark, engines, io, runlog
from aclmoments.com import state_arrays
from aclmoments.loads import FootLoads

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
REPO = Path(sm.params.repo)
SKIP = shutil.ignore_patterns(
    ".git", ".snakemake", "results", "logs", "benchmarks", "__pycache__", ".*_cache", ".venv"
)
cores, sample, limits = sm.params.cores, sm.params.sample_case, sm.params.targets


def copy_repo(dest: Path) -> Path:
    shutil.copytree(REPO, dest, ignore=SKIP)
    return dest


def snakemake_wall_s(repo: Path, *args: str) -> float:
    """Wall time (s) of ``snakemake --cores N ARGS`` in ``repo``, which runs its own package."""
    env = {**os.environ, "PYTHONPATH": str(repo / "src")}
    cmd = [sys.executable, "-m", "snakemake", "all", *args, "--cores", str(cores)]
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed in {repo}:\n{proc.stdout}\n{proc.stderr}")
    return wall


def job_records(repo: Path) -> pd.DataFrame:
    """One row per job: rule, seconds, peak resident memory (MB), from benchmarks/."""
    rows = []
    for path in sorted((repo / "benchmarks").glob("*/*.tsv")):
        record = pd.read_csv(path, sep="\t").iloc[0]
        rows.append({"rule": path.parent.name, "s": record["s"], "max_rss_MB": record["max_rss"]})
    return pd.DataFrame(rows)


def n_cases(repo: Path, sheet: str = "config/cases.tsv") -> int:
    lines = (repo / sheet).read_text().splitlines()[1:]
    return sum(1 for line in lines if line.strip() and not line.startswith("#"))


def markdown(df: pd.DataFrame) -> str:
    return df.to_markdown(index=False, floatfmt=".3g")


out, lines = [], []
with tempfile.TemporaryDirectory(prefix="aclmoments-benchmark-") as tmp:
    # 1-2. Full rebuild and no-op rerun of the default configuration.
    repo = copy_repo(Path(tmp) / "default")
    rebuild_s = snakemake_wall_s(repo)
    noop_s = snakemake_wall_s(repo)
    log.info("full rebuild %.1f s, no-op rerun %.2f s", rebuild_s, noop_s)
    jobs = job_records(repo)
    cases = n_cases(repo)
    per_rule = (
        jobs.groupby("rule", sort=False)
        .agg(
            jobs=("s", "size"),
            job_s=("s", "sum"),
            mean_s=("s", "mean"),
            max_rss_MB=("max_rss_MB", "max"),
        )
        .sort_values("job_s", ascending=False)
        .reset_index()
    )
    per_case_s = float(jobs["s"].sum()) / cases
    log.info("job seconds per rule:\n%s\nper case %.2f s", per_rule, per_case_s)

    # 3. The dynamics stages against their engines on the sample case of the rebuild.
    results = repo / "results" / sample
    mj, pm, cmap = engines.load_model(results / "model.xml")
    kin, _ = io.read_table(results / "kinematics.parquet")
    grf, grf_meta = io.read_table(results / "grf.parquet")
    q, v, a = state_arrays(kin)
    loads = FootLoads.from_table(grf)
    ic = grf_meta["diagnostics"].get("ic_time_s")
    sim = benchmark.simulation_speed(
        mj, cmap, kin["time_s"].to_numpy(), q, v, a, loads, ic_s=ic, repeats=sm.params.repeats
    )
    idyn = benchmark.inverse_dynamics_speed(mj, pm, cmap, q, v, a, loads, repeats=sm.params.repeats)
    log.info("simulation %s; inverse dynamics %s", sim, idyn)

    # 4. Scale runs: N copies of the sample case.
    header, *rows = (repo / "config" / "cases.tsv").read_text().splitlines()
    row = next(r.split("\t") for r in rows if r.split("\t")[0] == sample)
    scale = []
    for n in sm.params.scale:
        copy = copy_repo(Path(tmp) / f"scale_{n}")
        sheet = [header] + ["\t".join([f"{sample}_copy{k:04d}", *row[1:]]) for k in range(n)]
        (copy / "config" / "cases_scale.tsv").write_text("\n".join(sheet) + "\n")
        wall = snakemake_wall_s(copy, "--config", "cases=config/cases_scale.tsv")
        records = job_records(copy)
        scale.append(
            {
                "cases": n,
                "jobs": len(records),
                "wall_s": wall,
                "job_s": float(records["s"].sum()),
                "job_s_per_case": float(records["s"].sum()) / n,
                "peak_job_rss_MB": float(records["max_rss_MB"].max()),
            }
        )
        log.info("scale run with %d cases: %s", n, scale[-1])
        shutil.rmtree(copy)
scale = pd.DataFrame(scale)
fit_job = benchmark.linear_fit(scale["cases"], scale["job_s"])
fit_wall = benchmark.linear_fit(scale["cases"], scale["wall_s"])


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


summary = pd.DataFrame(
    [
        (
            "full rebuild from clean, wall",
            f"{rebuild_s:.1f} s",
            f"<= {limits['rebuild_s']} s",
            verdict(rebuild_s <= limits["rebuild_s"]),
        ),
        (
            "job time per case (summed job seconds / cases)",
            f"{per_case_s:.2f} s",
            f"<= {limits['per_case_s']} s",
            verdict(per_case_s <= limits["per_case_s"]),
        ),
        (
            "no-op rerun, wall",
            f"{noop_s:.2f} s",
            f"<= {limits['noop_s']} s",
            verdict(noop_s <= limits["noop_s"]),
        ),
        (
            "simulation / bare mj_step",
            f"{sim['ratio']:.2f}",
            f">= {limits['ratio']}",
            verdict(sim["ratio"] >= limits["ratio"]),
        ),
        (
            "inverse dynamics / bare pin.rnea",
            f"{idyn['ratio']:.2f}",
            f">= {limits['ratio']}",
            verdict(idyn["ratio"] >= limits["ratio"]),
        ),
        (
            "job seconds linear in cases (R^2 of the line)",
            f"{fit_job['r2']:.4f}",
            ">= 0.99, three sizes or more",
            verdict(fit_job["r2"] >= 0.99 and len(scale) >= 3),
        ),
    ],
    columns=["measure", "value", "target", "verdict"],
)
speeds = pd.DataFrame(
    [
        ("simulation (whole stage call)", sim["steps"], "steps", sim["simulation_steps_per_s"]),
        ("bare mj_step, same model", sim["steps"], "steps", sim["mj_step_steps_per_s"]),
        (
            "inverse dynamics with foot loads (Pinocchio)",
            idyn["frames"],
            "frames",
            idyn["inverse_dynamics_frames_per_s"],
        ),
        ("bare pin.rnea, same frames", idyn["frames"], "frames", idyn["rnea_frames_per_s"]),
        (
            "MuJoCo cross-check (mj_inverse with loads)",
            idyn["frames"],
            "frames",
            idyn["mujoco_check_frames_per_s"],
        ),
    ],
    columns=["run", "count", "of", "per_s"],
)
report = "\n".join(
    [
        "Benchmark of the workflow (`snakemake --cores 2 benchmark`): each run in a fresh "
        f"temporary copy of the repository with --cores {cores}; job seconds from the jobs' "
        f"benchmarks/ files. Default run: {cases} cases, {len(jobs)} jobs.",
        "",
        "## Targets",
        "",
        markdown(summary),
        "",
        f"## Job seconds per rule (full rebuild, {cases} cases)",
        "",
        markdown(per_rule),
        "",
        f"Total {jobs['s'].sum():.1f} job seconds, {per_case_s:.2f} s per case.",
        "",
        f"## Stage speed on `{sample}` (best of {sm.params.repeats})",
        "",
        markdown(speeds),
        "",
        f"## Scale: N copies of `{sample}`",
        "",
        markdown(scale),
        "",
        f"Job seconds = {fit_job['intercept']:.1f} + {fit_job['slope']:.2f} N "
        f"(R^2 {fit_job['r2']:.4f}; job seconds per case within {100 * fit_job['spread']:.0f} % "
        f"of their mean); wall = {fit_wall['intercept']:.1f} + {fit_wall['slope']:.2f} N s "
        f"(R^2 {fit_wall['r2']:.4f}).",
        "",
    ]
)
print(report)
io.write_text_atomic(report, sm.output.md)
