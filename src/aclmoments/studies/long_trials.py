"""Cost of the GRF estimate on long trials: a synthetic running trial of any length
(:func:`running_trial`), the time and peak memory of :func:`compute_grf` on it, each length in
a fresh process (:func:`measure`, :func:`length_rows`), for the workflow benchmark
(``snakemake --cores 2 benchmark``) and on its own::

    python -m aclmoments.studies.long_trials 5 20 60 [--search]

prints one JSON line per trial length (s): the job seconds (wall) of the estimate, its CPU
seconds, the peak resident memory of the process (MB) and that before the estimate (the
imports and the trial's arrays).
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time

import numpy as np
import pandas as pd

from ..conventions import G_M_S2

#: The synthetic run: stance and flight of each step (s), forward speed (m/s), COM height
#: (m), the pose noise of the raw COM (m) and the swing height of a foot (m).
STANCE_S, FLIGHT_S, SPEED_M_S, COM_HEIGHT_M, POSE_NOISE_M, SWING_M = (
    0.25,
    0.1,
    3.5,
    0.95,
    3e-3,
    0.15,
)
#: Targets of a 60 s trial at 120 Hz (the dynamics job's SLURM resources follow them).
TARGET_S, TARGET_MB = 60.0, 1500.0
#: This module, run by :func:`measure` in a fresh process.
MODULE = "aclmoments.studies.long_trials"


def running_trial(duration_s: float, frame_rate_hz: float = 120.0, grid_hz: float = 1000.0,
                  mass_kg: float = 70.0, seed: int = 0) -> dict:  # fmt: skip
    """A running trial of ``duration_s``: steps of :data:`STANCE_S` on alternate feet with
    :data:`FLIGHT_S` flights, a half-sine vertical force (mean body weight over a step) with
    braking then propulsion, the COM by integration on a ``grid_hz`` grid, the sole points of
    both feet (flat on the ground in stance, :data:`SWING_M` up in swing) and the raw COM of
    ``frame_rate_hz`` pose frames with :data:`POSE_NOISE_M` of white noise. Returns the
    arguments of :func:`compute_grf`: time_s, com (com.parquet's columns), sole, mass_kg,
    injured_side, ic_time_s (the right foot's stance nearest the middle), raw_com."""
    dt = 1.0 / grid_hz
    t = np.arange(0.0, duration_s, dt)
    step = STANCE_S + FLIGHT_S
    k = np.floor(t / step).astype(int)
    s = t - k * step
    stance = s < STANCE_S
    bw = mass_kg * G_M_S2
    peak = bw * step * np.pi / (2.0 * STANCE_S)
    phase = np.clip(s / STANCE_S, 0.0, 1.0)
    fz = np.where(stance, peak * np.sin(np.pi * phase), 0.0)
    fx = np.where(stance, -0.25 * peak * np.sin(2.0 * np.pi * phase), 0.0)
    fy = np.where(stance, 0.05 * peak * np.sin(np.pi * phase) * np.where(k % 2, 1.0, -1.0), 0.0)
    acc = np.column_stack([fx, fy, fz]) / mass_kg - np.array([0.0, 0.0, G_M_S2])
    v_z0 = -0.5 * G_M_S2 * FLIGHT_S  # landing speed of the flight before
    vel = np.array([SPEED_M_S, 0.0, v_z0]) + np.cumsum(acc, axis=0) * dt
    pos = np.array([0.0, 0.0, COM_HEIGHT_M]) + np.cumsum(vel, axis=0) * dt
    n = len(t)
    sole = {}
    for side, parity, y in (("right", 0, -0.1), ("left", 1, 0.1)):
        own = stance & (k % 2 == parity)
        # The foot is planted under the COM at its stance's start and swings to the next.
        plant = pos[np.minimum(np.searchsorted(t, (k + (k % 2 != parity)) * step), n - 1), 0]
        z = np.where(own, 0.0, SWING_M)
        sole[side] = {
            name: np.column_stack([plant + dx, np.full(n, y + dy), z])
            for name, (dx, dy) in {
                "heel": (-0.06, 0.0),
                "toe": (0.18, 0.0),
                "forefoot_medial": (0.12, 0.04 * (1 if side == "right" else -1)),
                "forefoot_lateral": (0.12, -0.04 * (1 if side == "right" else -1)),
            }.items()
        }
    data = {"time_s": t}
    for j, a in enumerate("xyz"):
        data[f"com_{a}_m"], data[f"com_{a}_m_s"] = pos[:, j], vel[:, j]
        data[f"com_{a}_m_s2"] = acc[:, j]
        data[f"angular_momentum_rate_{a}_Nm"] = np.zeros(n)
    rng = np.random.default_rng(seed)
    frame_t = np.arange(0.0, t[-1], 1.0 / frame_rate_hz)
    frame_pos = np.column_stack([np.interp(frame_t, t, pos[:, j]) for j in range(3)])
    raw = (frame_t, frame_pos + rng.normal(0.0, POSE_NOISE_M, frame_pos.shape))
    right_steps = np.arange(0, int(duration_s / step), 2)
    ic = float(right_steps[np.argmin(np.abs(right_steps * step - duration_s / 2))] * step)
    return {
        "time_s": t,
        "com": pd.DataFrame(data),
        "sole": sole,
        "mass_kg": mass_kg,
        "injured_side": "right",
        "ic_time_s": ic + 1e-9,
        "raw_com": raw,
    }


def _peak_rss_mb() -> float:
    """Peak resident memory of this process so far (MB; Linux reports kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


#: The settings of the searched variant (``--search``): the roughness weight by GCV and the
#: stance's end by the take-off search, both fitting the whole trial many times.
SEARCH = {"consistent_smoothing": "gcv", "takeoff": "fit"}


def run_once(duration_s: float, frame_rate_hz: float = 120.0, search: bool = False) -> dict:
    """:func:`compute_grf` with the configured ``grf`` settings (with :data:`SEARCH` where
    ``search``) on a :func:`running_trial` in this process: its wall and CPU seconds and the
    peak resident memory (MB) before and after it (the peak is the process's, so run each
    length in a fresh process: :func:`measure`)."""
    from ..defaults import configured
    from ..estimation.grf import GrfSettings, compute_grf

    settings = GrfSettings.from_config({**configured("grf"), **(SEARCH if search else {})})
    trial = running_trial(duration_s, frame_rate_hz)
    before = _peak_rss_mb()
    wall, cpu = time.perf_counter(), time.process_time()
    table, info = compute_grf(**trial, settings=settings)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return {
        "duration_s": float(duration_s),
        "frame_rate_hz": float(frame_rate_hz),
        "settings": "GCV weight, take-off search" if search else "configured",
        "grid_samples": len(trial["time_s"]),
        "pose_frames": len(trial["raw_com"][0]),
        "knots": int(info.get("consistent_knots", 0)),
        "wall_s": wall,
        "cpu_s": cpu,
        "peak_rss_MB": _peak_rss_mb(),
        "rss_before_MB": before,
    }


def measure(duration_s: float, frame_rate_hz: float = 120.0, search: bool = False) -> dict:
    """:func:`run_once` in a fresh Python process (so that its peak memory is the
    estimate's own), the package of this process's ``sys.path``."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    cmd = [sys.executable, "-m", MODULE, str(duration_s), "--rate", str(frame_rate_hz)]
    cmd += ["--search"] if search else []
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def length_rows(durations_s, frame_rate_hz: float = 120.0, search_s=()) -> pd.DataFrame:
    """One row of :func:`measure` per trial length of ``durations_s`` with the configured
    settings, and one per length of ``search_s`` with :data:`SEARCH`."""
    rows = [measure(d, frame_rate_hz) for d in durations_s]
    rows += [measure(d, frame_rate_hz, search=True) for d in search_s]
    return pd.DataFrame(rows)


def main(argv: list[str]) -> None:
    """``python -m aclmoments.studies.long_trials D1 [D2 ...] [--rate HZ] [--search]``: one
    JSON line of :func:`run_once` per trial length (each length in this process when it is
    the only one, else each in a fresh process)."""
    rate, search = 120.0, "--search" in argv
    argv = [a for a in argv if a != "--search"]
    if "--rate" in argv:
        i = argv.index("--rate")
        rate = float(argv[i + 1])
        argv = argv[:i] + argv[i + 2 :]
    durations = [float(a) for a in argv]
    for d in durations:
        row = run_once(d, rate, search) if len(durations) == 1 else measure(d, rate, search)
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
