"""Speed of the two dynamics stages against their engines' bare calls, the start-up of a
job, and the workflow benchmark (``snakemake --cores 2 benchmark``): its runs in temporary
copies of the repository (:func:`run_benchmark`), its arithmetic and its report
(:func:`report`).

Each timing repeats a run and keeps the fastest repeat (the one least disturbed by other
processes), alternating the stage and its bare reference so that both see the same load.
"""

from __future__ import annotations

import copy
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd
import pinocchio as pin

from ..defaults import configured
from ..physics.engines import CoordinateMap, pinocchio_body_joints
from ..physics.inverse_dynamics import mujoco_inverse_dynamics, pinocchio_inverse_dynamics
from ..physics.loads import FootLoads
from ..physics.simulation import TrackingGains, simulate_tracking
from ..workflow_config import TRUE_WORDS

log = logging.getLogger(__name__)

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
    timestep_s: float | None = None,
    repeats: int = 5,
) -> dict:
    """Steps per second of the whole tracking simulation (:func:`simulate_tracking`, input
    preparation included) and of as many bare ``mj_step`` calls on the same model from the
    first simulated state, and their ratio (simulation / mj_step)."""
    if timestep_s is None:
        timestep_s = configured("simulation", "timestep_s")
    gains = gains or TrackingGains.configured()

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


def case_speeds(
    mj: mujoco.MjModel,
    pm: pin.Model,
    cmap: CoordinateMap,
    kinematics: pd.DataFrame,
    grf: pd.DataFrame | None = None,
    grf_meta: dict | None = None,
    *,
    repeats: int = 5,
) -> tuple[dict, dict]:
    """:func:`simulation_speed` and :func:`inverse_dynamics_speed` of one case from its
    kinematics.parquet and grf.parquet tables (table and metadata; without a GRF table the
    feet are unloaded, flight)."""
    from ..physics.com import state_arrays

    q, v, a = state_arrays(kinematics)
    loads, ic = None, None
    if grf is not None:
        loads = FootLoads.from_table(grf)
        ic = (grf_meta or {}).get("diagnostics", {}).get("ic_time_s")
    sim = simulation_speed(
        mj, cmap, kinematics["time_s"].to_numpy(), q, v, a, loads, ic_s=ic, repeats=repeats
    )
    return sim, inverse_dynamics_speed(mj, pm, cmap, q, v, a, loads, repeats=repeats)


def speed_lines(grf_label: str, sim: dict, idyn: dict) -> list[str]:
    """The lines that ``workflow/scripts/benchmark_simulation.py`` prints."""
    return [
        f"grf               {grf_label}",
        f"simulation        {sim['simulation_steps_per_s']:10.0f} steps/s ({sim['steps']} steps)",
        f"bare mj_step      {sim['mj_step_steps_per_s']:10.0f} steps/s",
        f"ratio             {sim['ratio']:10.2f}",
        f"inverse dynamics  {idyn['inverse_dynamics_frames_per_s']:10.0f} frames/s",
        f"bare pin.rnea     {idyn['rnea_frames_per_s']:10.0f} frames/s",
        f"ratio             {idyn['ratio']:10.2f}",
        f"MuJoCo check      {idyn['mujoco_check_frames_per_s']:10.0f} frames/s",
    ]


# --------------------------------------------------------------------------------------------
# The workflow benchmark: runs in temporary copies of the repository, and its report
# --------------------------------------------------------------------------------------------

#: What a copy of the repository leaves out (results and caches of earlier runs).
SKIP = shutil.ignore_patterns(
    ".git", ".snakemake", "results", "logs", "benchmarks", "__pycache__", ".*_cache", ".venv"
)


def copy_repo(repo: Path, dest: Path) -> Path:
    """A copy of the repository at ``dest``, without results, logs and caches."""
    shutil.copytree(repo, dest, ignore=SKIP)
    return dest


def snakemake_wall_s(repo: Path, cores: int, *args: str) -> float:
    """Wall time (s) of ``snakemake all ARGS --cores N`` in ``repo``, which runs its own
    package."""
    env = {**os.environ, "PYTHONPATH": str(repo / "src")}
    cmd = [sys.executable, "-m", "snakemake", "all", *args, "--cores", str(cores)]
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed in {repo}:\n{proc.stdout}\n{proc.stderr}")
    return wall


def job_records(repo: Path) -> pd.DataFrame:
    """One row per job: rule, wall seconds, CPU seconds (user + system; less disturbed by
    other processes on a shared machine) and peak resident memory (MB), from benchmarks/."""
    rows = []
    for path in sorted((repo / "benchmarks").glob("*/*.tsv")):
        record = pd.read_csv(path, sep="\t").iloc[0]
        rows.append({"rule": path.parent.name, "s": record["s"],
                     "cpu_s": record.get("cpu_time", float("nan")),
                     "max_rss_MB": record["max_rss"]})  # fmt: skip
    return pd.DataFrame(rows)


def n_cases(sheet_text: str) -> int:
    """The number of cases of a cases sheet (rows after the header, no comments)."""
    lines = sheet_text.splitlines()[1:]
    return sum(1 for line in lines if line.strip() and not line.startswith("#"))


def sample_row(sheet_text: str, sample: str) -> tuple[str, list[str]]:
    """The header line of a cases sheet and the cells of the row of ``sample``, as text."""
    header, *rows = sheet_text.splitlines()
    return header, next(r.split("\t") for r in rows if r.split("\t")[0] == sample)


def scaled_sheet(sheet_text: str, sample: str, n: int) -> str:
    """The cases sheet of a scale run: ``n`` copies of the row of ``sample`` under the ids
    ``{sample}_copy0000`` ..."""
    header, row = sample_row(sheet_text, sample)
    sheet = [header] + ["\t".join([f"{sample}_copy{k:04d}", *row[1:]]) for k in range(n)]
    return "\n".join(sheet) + "\n"


def looped_bvh(text: str, duration_s: float, first_apart: bool = False) -> str:
    """A BVH file ``duration_s`` long made of the motion of ``text`` (a BVH file's text)
    played forward and back again, over and over (no frame repeated at a turn, so the
    motion stays continuous): a trial as long as wanted with the sample's own movement.
    ``first_apart``: the first frame is not motion (a calibration pose that the sheet's
    ``drop_first_frame`` drops) and stays the file's first frame, outside the loop."""
    head, motion = text.split("MOTION", 1)
    lines = motion.strip().splitlines()
    frame_s = float(lines[1].split(":", 1)[1])
    frames = [line for line in lines[2:] if line.strip()]
    lead, frames = (frames[:1], frames[1:]) if first_apart else ([], frames)
    if len(frames) < 2:
        raise ValueError("a looped BVH needs a motion of at least two frames")
    cycle = frames + frames[-2:0:-1]
    n = int(np.ceil(duration_s / frame_s - 1e-6))
    body = lead + [cycle[k % len(cycle)] for k in range(n)]
    return "".join(
        [head, "MOTION\n", f"Frames: {len(body)}\n", f"Frame Time: {frame_s:.9f}\n",
         *(f"{b}\n" for b in body)]
    )  # fmt: skip


def long_case_run(repo: Path, dest: Path, sample: str, duration_s: float, cores: int) -> dict:
    """The default target run on one case: ``sample`` (a BVH case) looped to ``duration_s``
    (:func:`looped_bvh`) in a fresh copy of the repository. Its wall time and per-rule job
    seconds, CPU seconds and peak memory (:func:`per_rule_table`)."""
    copy = copy_repo(repo, dest)
    header, values = sample_row((repo / "config" / "cases.tsv").read_text(), sample)
    columns = header.split("\t")
    row = dict(zip(columns, values + [""] * (len(columns) - len(values)), strict=True))
    if row.get("format") != "bvh":
        raise ValueError(f"benchmark: the long-trial case {sample!r} must be a BVH case")
    case = f"{sample}_long{duration_s:g}s"
    pose = Path("data") / "raw" / case / f"{case}.bvh"
    (copy / pose).parent.mkdir(parents=True)
    first_apart = row.get("drop_first_frame", "").strip().lower() in TRUE_WORDS
    text = (repo / row["pose_file"]).read_text()
    (copy / pose).write_text(looped_bvh(text, duration_s, first_apart))
    row.update(case_id=case, pose_file=str(pose))
    row["source"] = f"{sample} looped forward and back to {duration_s:g} s (a timing input)"
    sheet = "\n".join([header, "\t".join(row.get(c, "") for c in columns)]) + "\n"
    (copy / "config" / "cases_long.tsv").write_text(sheet)
    wall = snakemake_wall_s(copy, cores, "--config", "cases=config/cases_long.tsv")
    records = job_records(copy)
    shutil.rmtree(copy)
    return {"case": case, "duration_s": duration_s, "wall_s": wall, "jobs": records,
            "rules": per_rule_table(records)}  # fmt: skip


#: What Snakemake runs before every script job (its preamble unpickles the job's ``snakemake``
#: object): the imports an empty job pays before its script's own.
PREAMBLE = (
    "import pickle; from snakemake.logging import logger; "
    "from snakemake.iocontainers import Snakemake; import snakemake.io"
)
#: The row of :func:`startup_times` that runs the preamble alone.
PREAMBLE_JOB = "Snakemake's preamble alone"
#: The per-case stage jobs (``workflow/scripts``) whose empty start-up is timed against the
#: target, and the figure job, timed beside them (it imports matplotlib besides).
STAGE_SCRIPTS = (
    "kinematics.py", "dynamics.py", "simulate.py", "qc_case.py", "uncertainty_draws.py",
    "uncertainty.py",
)  # fmt: skip
FIGURE_SCRIPT = "case_figures.py"


def startup_times(repo: Path, scripts: tuple[str, ...], repeats: int) -> pd.DataFrame:
    """Start-up of an empty job of each script (best of ``repeats``): a Python process that
    runs Snakemake's script preamble and imports the package modules the script imports, then
    exits, against ``python -c pass``. One row per script (and one for ``python -c pass`` and
    one for :data:`PREAMBLE_JOB`, the preamble alone: what Snakemake's own imports cost every
    job, which no script can save) with its wall seconds, its overhead over ``python -c pass``
    and its CPU (user + system) seconds, which other processes on a shared machine disturb
    less."""
    from ..fingerprint import script_modules

    env = {**os.environ, "PYTHONPATH": str(repo / "src")}
    codes = {"python -c pass": "pass", PREAMBLE_JOB: PREAMBLE}
    for script in scripts:
        modules = script_modules(repo / "workflow" / "scripts" / script)
        codes[script] = "; ".join([PREAMBLE, *(f"import {m}" for m in modules)])
    wall, cpu = dict.fromkeys(codes, float("inf")), dict.fromkeys(codes, float("inf"))
    for _ in range(repeats):
        for name, code in codes.items():
            before, start = os.times(), time.perf_counter()
            subprocess.run([sys.executable, "-c", code], cwd=repo, env=env, check=True)
            after = os.times()
            wall[name] = min(wall[name], time.perf_counter() - start)
            used = after.children_user - before.children_user
            cpu[name] = min(cpu[name], used + after.children_system - before.children_system)
    bare = wall["python -c pass"]
    rows = [
        {"job": name, "s": s, "overhead_s": s - bare, "cpu_s": cpu[name]}
        for name, s in wall.items()
    ]
    return pd.DataFrame(rows)


@dataclass
class Timings:
    """What the workflow benchmark measured."""

    rebuild_s: float
    noop_s: float  # best of NOOP_RUNS
    jobs: pd.DataFrame  # job_records of the full rebuild
    cases: int
    simulation: dict  # simulation_speed on the sample case
    inverse_dynamics: dict  # inverse_dynamics_speed on the sample case
    scale: pd.DataFrame  # one row per scale run
    startup: pd.DataFrame  # startup_times of the stage scripts and the figure script
    long_trials: pd.DataFrame | None = None  # long_trials.length_rows: the GRF estimate
    long_case: dict | None = None  # long_case_run: the sample case looped to a long trial

    @property
    def per_case_s(self) -> float:
        return float(self.jobs["s"].sum()) / self.cases

    @property
    def per_case_cpu_s(self) -> float:
        return float(self.jobs["cpu_s"].sum()) / self.cases

    @property
    def stage_overhead_s(self) -> float:
        """The largest start-up overhead of an empty per-case stage job."""
        stages = self.startup[self.startup["job"].isin(STAGE_SCRIPTS)]
        return float(stages["overhead_s"].max())

    @property
    def figure_job_s(self) -> tuple[float, float]:
        """Mean and largest seconds of the per-case figure jobs of the rebuild."""
        figures = self.jobs.loc[self.jobs["rule"] == "case_figures", "s"]
        return float(figures.mean()), float(figures.max())


#: No-op reruns after the rebuild; the fastest counts.
NOOP_RUNS = 3


def scale_run(repo: Path, dest: Path, sample: str, n: int, cores: int) -> dict:
    """One scale run: ``n`` copies of the sample case in a fresh copy of the repository;
    its wall time, jobs, job seconds and peak job memory."""
    copy = copy_repo(repo, dest)
    sheet = scaled_sheet((repo / "config" / "cases.tsv").read_text(), sample, n)
    (copy / "config" / "cases_scale.tsv").write_text(sheet)
    wall = snakemake_wall_s(copy, cores, "--config", "cases=config/cases_scale.tsv")
    records = job_records(copy)
    shutil.rmtree(copy)
    return {
        "cases": n,
        "jobs": len(records),
        "wall_s": wall,
        "job_s": float(records["s"].sum()),
        "job_s_per_case": float(records["s"].sum()) / n,
        "peak_job_rss_MB": float(records["max_rss_MB"].max()),
    }


def run_benchmark(
    repo: Path,
    *,
    cores: int,
    sample: str,
    scale: list[int],
    repeats: int,
    trials: dict | None = None,
) -> Timings:
    """The workflow benchmark in temporary copies of ``repo``: the full rebuild from clean and
    the no-op rerun, the job seconds of the rebuild's jobs, the stage speeds
    (:func:`case_speeds`) on the rebuild's ``sample`` case, a scale run per size in
    ``scale``, and the GRF estimate on long synthetic trials
    (:func:`aclmoments.studies.long_trials.length_rows`; ``trials``: lengths_s, rate_hz,
    search_s)."""
    from ..formats import io
    from ..physics import engines

    with tempfile.TemporaryDirectory(prefix="aclmoments-benchmark-") as tmp:
        default = copy_repo(Path(repo), Path(tmp) / "default")
        rebuild_s = snakemake_wall_s(default, cores)
        noop_s = min(snakemake_wall_s(default, cores) for _ in range(NOOP_RUNS))
        log.info("full rebuild %.1f s, no-op rerun %.2f s", rebuild_s, noop_s)
        startup = startup_times(default, (*STAGE_SCRIPTS, FIGURE_SCRIPT), repeats)
        log.info("start-up of empty jobs:\n%s", startup)
        jobs = job_records(default)
        cases = n_cases((default / "config" / "cases.tsv").read_text())
        results = default / "results" / sample
        mj, pm, cmap = engines.load_model(results / "model.xml")
        kin, _ = io.read_table(results / "kinematics.parquet")
        grf, grf_meta = io.read_table(results / "grf.parquet")
        sim, idyn = case_speeds(mj, pm, cmap, kin, grf, grf_meta, repeats=repeats)
        log.info("simulation %s; inverse dynamics %s", sim, idyn)
        rows = []
        for n in scale:
            rows.append(scale_run(Path(repo), Path(tmp) / f"scale_{n}", sample, n, cores))
            log.info("scale run with %d cases: %s", n, rows[-1])
        long_case = None
        if trials and trials.get("case_s"):
            long_case = long_case_run(
                Path(repo), Path(tmp) / "long_case", sample, float(trials["case_s"]), cores
            )
            log.info("long case %s:\n%s", long_case["case"], long_case["rules"].to_string())
    long = None
    if trials:
        from .long_trials import length_rows

        long = length_rows(trials["lengths_s"], trials["rate_hz"], trials.get("search_s", ()))
        log.info("GRF estimate on long trials:\n%s", long.to_string())
    return Timings(
        rebuild_s, noop_s, jobs, cases, sim, idyn, pd.DataFrame(rows), startup, long, long_case
    )


def per_rule_table(jobs: pd.DataFrame) -> pd.DataFrame:
    """Jobs, summed and mean seconds and peak memory per rule, the costliest rule first."""
    return (
        jobs.groupby("rule", sort=False)
        .agg(
            jobs=("s", "size"),
            job_s=("s", "sum"),
            mean_s=("s", "mean"),
            cpu_s=("cpu_s", "sum"),
            max_rss_MB=("max_rss_MB", "max"),
        )
        .sort_values("job_s", ascending=False)
        .reset_index()
    )


def _verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


def targets_table(t: Timings, limits: dict) -> pd.DataFrame:
    """Each measure against its target (``limits``: rebuild_s, per_case_s, noop_s,
    startup_s, figure_job_s, ratio)."""
    sim, idyn, fit = (
        t.simulation,
        t.inverse_dynamics,
        linear_fit(t.scale["cases"], t.scale["job_s"]),
    )
    figure_mean, figure_max = t.figure_job_s
    rows = [
        ("full rebuild from clean, wall", f"{t.rebuild_s:.1f} s", f"<= {limits['rebuild_s']} s",
         t.rebuild_s <= limits["rebuild_s"]),
        ("job time per case (summed job seconds / cases)", f"{t.per_case_s:.2f} s",
         f"<= {limits['per_case_s']} s", t.per_case_s <= limits["per_case_s"]),
        ("... in CPU seconds (summed job CPU seconds / cases)", f"{t.per_case_cpu_s:.2f} s",
         f"<= {limits['per_case_s']} s", t.per_case_cpu_s <= limits["per_case_s"]),
        (f"no-op rerun, wall (best of {NOOP_RUNS})", f"{t.noop_s:.2f} s",
         f"<= {limits['noop_s']} s", t.noop_s <= limits["noop_s"]),
        ("empty stage job start-up over python -c pass (worst stage)",
         f"{t.stage_overhead_s:.2f} s", f"<= {limits['startup_s']} s",
         t.stage_overhead_s <= limits["startup_s"]),
        ("figure job of a case, wall (mean; largest)",
         f"{figure_mean:.2f} s; {figure_max:.2f} s", f"<= {limits['figure_job_s']} s",
         figure_mean <= limits["figure_job_s"]),
        ("simulation / bare mj_step", f"{sim['ratio']:.2f}", f">= {limits['ratio']}",
         sim["ratio"] >= limits["ratio"]),
        ("inverse dynamics / bare pin.rnea", f"{idyn['ratio']:.2f}", f">= {limits['ratio']}",
         idyn["ratio"] >= limits["ratio"]),
        ("job seconds linear in cases (R^2 of the line)", f"{fit['r2']:.4f}",
         ">= 0.99, three sizes or more", fit["r2"] >= 0.99 and len(t.scale) >= 3),
    ]  # fmt: skip
    rows += _long_trial_targets(t.long_trials, limits)
    rows += _long_case_targets(t.long_case, limits)
    rows = [(m, value, target, _verdict(ok)) for m, value, target, ok in rows]
    return pd.DataFrame(rows, columns=["measure", "value", "target", "met"])


def _long_trial_targets(long: pd.DataFrame | None, limits: dict) -> list[tuple]:
    """The time and peak memory of the GRF estimate on the longest configured trial against
    ``limits["long_trial_s"]`` and ``limits["long_trial_MB"]`` (none without both)."""
    if long is None or long.empty or "long_trial_s" not in limits:
        return []
    row = long[long["settings"] == "configured"].sort_values("duration_s").iloc[-1]
    what = f"GRF estimate, {row['duration_s']:.0f} s trial at {row['frame_rate_hz']:.0f} Hz"
    return [
        (f"{what}: job seconds", f"{row['wall_s']:.1f} s", f"<= {limits['long_trial_s']} s",
         row["wall_s"] <= limits["long_trial_s"]),
        (f"{what}: peak memory", f"{row['peak_rss_MB']:.0f} MB",
         f"<= {limits['long_trial_MB']} MB", row["peak_rss_MB"] <= limits["long_trial_MB"]),
    ]  # fmt: skip


def _long_case_targets(long_case: dict | None, limits: dict) -> list[tuple]:
    """The costliest job of the looped long case in CPU seconds, and its largest in peak
    memory, against ``limits["long_trial_s"]`` and ``limits["long_trial_MB"]`` (none without
    a run): every job of a long trial's build is held to them."""
    if not long_case or "long_trial_s" not in limits:
        return []
    jobs = long_case["jobs"]
    cpu = jobs.loc[jobs["cpu_s"].idxmax()]
    rss = jobs.loc[jobs["max_rss_MB"].idxmax()]
    what = f"whole build of `{long_case['case']}`"
    return [
        (f"{what}: costliest job ({cpu['rule']}), CPU seconds", f"{cpu['cpu_s']:.1f} s",
         f"<= {limits['long_trial_s']} s", cpu["cpu_s"] <= limits["long_trial_s"]),
        (f"{what}: largest job ({rss['rule']}), peak memory", f"{rss['max_rss_MB']:.0f} MB",
         f"<= {limits['long_trial_MB']} MB", rss["max_rss_MB"] <= limits["long_trial_MB"]),
    ]  # fmt: skip


def speeds_table(sim: dict, idyn: dict) -> pd.DataFrame:
    """The stage speeds against their engines' bare calls (per second)."""
    frames = idyn["frames"]
    rows = [
        ("simulation (whole stage call)", sim["steps"], "steps", sim["simulation_steps_per_s"]),
        ("bare mj_step, same model", sim["steps"], "steps", sim["mj_step_steps_per_s"]),
        ("inverse dynamics with foot loads (Pinocchio)", frames, "frames",
         idyn["inverse_dynamics_frames_per_s"]),
        ("bare pin.rnea, same frames", frames, "frames", idyn["rnea_frames_per_s"]),
        ("MuJoCo cross-check (mj_inverse with loads)", frames, "frames",
         idyn["mujoco_check_frames_per_s"]),
    ]  # fmt: skip
    return pd.DataFrame(rows, columns=["run", "count", "of", "per_s"])


def _markdown(df: pd.DataFrame) -> str:
    return df.to_markdown(index=False, floatfmt=".3g")


def report(t: Timings, limits: dict, *, cores: int, sample: str, repeats: int) -> str:
    """benchmark.md: the targets, the job seconds per rule, the stage speeds and the scale
    runs with their least-squares lines."""
    fit_job = linear_fit(t.scale["cases"], t.scale["job_s"])
    fit_wall = linear_fit(t.scale["cases"], t.scale["wall_s"])
    lines = [
        "Benchmark of the workflow (`snakemake --cores 2 benchmark`): each run in a fresh "
        f"temporary copy of the repository with --cores {cores}; job seconds from the jobs' "
        f"benchmarks/ files. Default run: {t.cases} cases, {len(t.jobs)} jobs.",
        "",
        "## Targets",
        "",
        _markdown(targets_table(t, limits)),
        "",
        f"## Job seconds per rule (full rebuild, {t.cases} cases)",
        "",
        _markdown(per_rule_table(t.jobs)),
        "",
        f"Total {t.jobs['s'].sum():.1f} job seconds, {t.per_case_s:.2f} s per case "
        f"({t.jobs['cpu_s'].sum():.1f} CPU seconds, {t.per_case_cpu_s:.2f} s per case).",
        "",
        f"## Start-up of an empty job (best of {repeats})",
        "",
        "A Python process that runs Snakemake's script preamble and imports the package "
        "modules of the job's script, then exits: wall seconds, overhead over "
        "`python -c pass`, CPU seconds. The preamble alone (its imports of Snakemake) is what "
        "every script job pays before the project's own imports.",
        "",
        _markdown(t.startup),
        "",
        f"## Stage speed on `{sample}` (best of {repeats})",
        "",
        _markdown(speeds_table(t.simulation, t.inverse_dynamics)),
        "",
        f"## Scale: N copies of `{sample}`",
        "",
        _markdown(t.scale),
        "",
        f"Job seconds = {fit_job['intercept']:.1f} + {fit_job['slope']:.2f} N "
        f"(R^2 {fit_job['r2']:.4f}; job seconds per case within {100 * fit_job['spread']:.0f} % "
        f"of their mean); wall = {fit_wall['intercept']:.1f} + {fit_wall['slope']:.2f} N s "
        f"(R^2 {fit_wall['r2']:.4f}).",
        "",
    ]
    if t.long_trials is not None and not t.long_trials.empty:
        lines += [
            "## GRF estimate on long trials",
            "",
            "compute_grf on synthetic running trials (aclmoments.studies.long_trials), each in "
            "a fresh process: wall and CPU seconds of the estimate, the process's peak resident "
            "memory and that before the estimate (imports and the trial's arrays).",
            "",
            _markdown(t.long_trials),
            "",
        ]
    if t.long_case:
        rules = t.long_case["rules"]
        lines += [
            f"## Whole build of a long trial: `{t.long_case['case']}`",
            "",
            f"The sample case's motion looped forward and back to {t.long_case['duration_s']:g} s "
            "(one row in a fresh copy, the default target): job seconds, CPU seconds and peak "
            f"memory per rule; {t.long_case['wall_s']:.1f} s wall, {rules['job_s'].sum():.1f} "
            f"job seconds, {rules['cpu_s'].sum():.1f} CPU seconds in all.",
            "",
            _markdown(rules),
            "",
        ]
    return "\n".join(lines)
