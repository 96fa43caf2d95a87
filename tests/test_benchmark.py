"""The arithmetic of the workflow benchmark."""

import numpy as np
import pytest

from aclmoments.studies.benchmark import fastest, linear_fit


def test_linear_fit_of_an_exact_line():
    n = np.array([10, 50, 200])
    fit = linear_fit(n, 3.0 + 5.0 * n)
    assert fit["slope"] == pytest.approx(5.0) and fit["intercept"] == pytest.approx(3.0)
    assert fit["r2"] == pytest.approx(1.0)
    # Per-case cost falls as the fixed cost spreads: 5.3 at N = 10, 5.015 at N = 200.
    mean = np.mean([5.3, 5.06, 5.015])
    assert fit["spread"] == pytest.approx(5.3 / mean - 1.0)


def test_fastest_keeps_the_best_round_of_each():
    calls = []
    best = fastest({"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, repeats=3)
    assert calls == ["a", "b"] * 3
    assert set(best) == {"a", "b"} and all(0.0 <= t < 1.0 for t in best.values())


def test_cases_sheets_of_the_scale_runs():
    from aclmoments.studies.benchmark import n_cases, scaled_sheet

    sheet = "case_id\tpose_file\n# a comment\na\tx.bvh\nb\ty.bvh\n\n"
    assert n_cases(sheet) == 2
    scaled = scaled_sheet(sheet, "b", 3)
    assert scaled.splitlines() == [
        "case_id\tpose_file",
        "b_copy0000\ty.bvh",
        "b_copy0001\ty.bvh",
        "b_copy0002\ty.bvh",
    ]
    assert n_cases(scaled) == 3


def test_job_records_and_the_report(tmp_path):
    import pandas as pd

    from aclmoments.studies.benchmark import (
        Timings,
        job_records,
        per_rule_table,
        report,
        targets_table,
    )

    for rule, k, s in (("dynamics", "a", 2.0), ("dynamics", "b", 4.0), ("qc", "a", 1.0)):
        (tmp_path / "benchmarks" / rule).mkdir(parents=True, exist_ok=True)
        (tmp_path / "benchmarks" / rule / f"{k}.tsv").write_text(
            f"s\tmax_rss\tcpu_time\n{s}\t100.0\t{s / 2}\n"
        )
    jobs = job_records(tmp_path)
    assert sorted(jobs["rule"]) == ["dynamics", "dynamics", "qc"]
    per_rule = per_rule_table(jobs)
    assert per_rule["rule"].tolist() == ["dynamics", "qc"]
    assert per_rule["job_s"].tolist() == [6.0, 1.0] and per_rule["mean_s"].tolist() == [3.0, 1.0]
    scale = pd.DataFrame({"cases": [1, 2, 4], "jobs": [8, 16, 32], "wall_s": [3.0, 5.0, 9.0],
                          "job_s": [2.0, 4.0, 8.0]})  # fmt: skip
    sim = {"steps": 10, "simulation_steps_per_s": 900.0, "mj_step_steps_per_s": 1000.0,
           "ratio": 0.9}  # fmt: skip
    idyn = {"frames": 5, "inverse_dynamics_frames_per_s": 400.0, "rnea_frames_per_s": 1000.0,
            "ratio": 0.4, "mujoco_check_frames_per_s": 300.0}  # fmt: skip
    startup = pd.DataFrame({"job": ["python -c pass", "dynamics.py", "case_figures.py"],
                            "s": [0.02, 0.5, 1.4], "overhead_s": [0.0, 0.48, 1.38]})  # fmt: skip
    timings = Timings(30.0, 1.0, jobs, 2, sim, idyn, scale, startup)
    assert timings.stage_overhead_s == 0.48  # the figure job is not a stage job
    limits = {"rebuild_s": 40, "per_case_s": 6, "noop_s": 2, "ratio": 0.5, "startup_s": 0.4,
              "figure_job_s": 3}  # fmt: skip
    md = report(timings, limits, cores=2, sample="c", repeats=3)
    assert "Default run: 2 cases, 3 jobs." in md
    assert "Total 7.0 job seconds, 3.50 s per case (3.5 CPU seconds, 1.75 s per case)." in md
    assert "| inverse dynamics / bare pin.rnea" in md and "NOT met" in md
    assert "+ 2.00 N (R^2 1.0000" in md and "wall = 1.0 + 2.00 N s" in md
    targets = targets_table(timings, limits).set_index("measure")["met"]
    assert targets["empty stage job start-up over python -c pass (worst stage)"] == "NOT met"
    assert targets["no-op rerun, wall (best of 3)"] == "met"
    assert "| case_figures.py |" in md.replace("  ", " ").replace("  ", " ")


def test_startup_times_of_an_empty_job_exceed_a_bare_interpreter():
    from pathlib import Path

    from aclmoments.studies.benchmark import startup_times

    repo = Path(__file__).resolve().parents[1]
    times = startup_times(repo, ("qc_table.py",), repeats=1).set_index("job")
    # The preamble and the script's imports (pandas, pyarrow) cost more than a bare interpreter.
    assert times.loc["qc_table.py", "s"] > times.loc["python -c pass", "s"] > 0.0
    assert times.loc["python -c pass", "overhead_s"] == 0.0
    # The preamble alone imports part of Snakemake: more than a bare interpreter, and its
    # CPU less than the script's, which imports it too.
    preamble = times.loc["Snakemake's preamble alone"]
    assert preamble["s"] > times.loc["python -c pass", "s"]
    assert preamble["cpu_s"] < times.loc["qc_table.py", "cpu_s"]


def test_the_long_trial_rows_and_their_targets_in_the_report():
    import pandas as pd

    from aclmoments.studies.benchmark import Timings, report, targets_table

    long = pd.DataFrame(
        {"duration_s": [5.0, 60.0, 60.0], "frame_rate_hz": 120.0,
         "settings": ["configured", "configured", "GCV weight, take-off search"],
         "wall_s": [0.5, 70.0, 30.0], "peak_rss_MB": [150.0, 900.0, 2000.0]}
    )  # fmt: skip
    scale = pd.DataFrame({"cases": [1, 2, 4], "jobs": [8, 16, 32], "wall_s": [3.0, 5.0, 9.0],
                          "job_s": [2.0, 4.0, 8.0]})  # fmt: skip
    sim = {"steps": 10, "simulation_steps_per_s": 900.0, "mj_step_steps_per_s": 1000.0,
           "ratio": 0.9}  # fmt: skip
    idyn = {"frames": 5, "inverse_dynamics_frames_per_s": 400.0, "rnea_frames_per_s": 1000.0,
            "ratio": 0.4, "mujoco_check_frames_per_s": 300.0}  # fmt: skip
    jobs = pd.DataFrame({"rule": ["a"], "s": [1.0], "cpu_s": [0.8], "max_rss_MB": [100.0]})
    startup = pd.DataFrame({"job": ["python -c pass", "dynamics.py"], "s": [0.02, 0.5],
                            "overhead_s": [0.0, 0.48]})  # fmt: skip
    timings = Timings(30.0, 1.0, jobs, 2, sim, idyn, scale, startup, long)
    limits = {"rebuild_s": 40, "per_case_s": 6, "noop_s": 2, "ratio": 0.5, "startup_s": 0.6,
              "figure_job_s": 3, "long_trial_s": 60, "long_trial_MB": 1500}  # fmt: skip
    table = targets_table(timings, limits).set_index("measure")
    # The longest trial with the configured settings is held to the targets.
    assert table.loc["GRF estimate, 60 s trial at 120 Hz: job seconds", "met"] == "NOT met"
    assert table.loc["GRF estimate, 60 s trial at 120 Hz: peak memory", "met"] == "met"
    assert "## GRF estimate on long trials" in report(timings, limits, cores=2, sample="c",
                                                      repeats=3)  # fmt: skip


def test_a_looped_bvh_plays_the_motion_forward_and_back_to_the_length_asked():
    from pathlib import Path

    from aclmoments.studies.benchmark import looped_bvh

    text = "HIERARCHY\nROOT Hips\n{\n}\nMOTION\nFrames: 4\nFrame Time: 0.25\n0\n1\n2\n3\n"
    out = looped_bvh(text, 3.0)
    head, motion = out.split("MOTION\n")
    assert head == "HIERARCHY\nROOT Hips\n{\n}\n"
    lines = motion.splitlines()
    assert lines[:2] == ["Frames: 12", "Frame Time: 0.250000000"]
    # forward, back without repeating a turning frame, forward again
    assert lines[2:] == ["0", "1", "2", "3", "2", "1", "0", "1", "2", "3", "2", "1"]
    # A calibration first frame stays first, outside the loop.
    apart = looped_bvh(text, 1.0, first_apart=True).split("MOTION\n")[1].splitlines()
    assert apart == ["Frames: 5", "Frame Time: 0.250000000", "0", "1", "2", "3", "2"]
    with pytest.raises(ValueError, match="two frames"):
        looped_bvh("MOTION\nFrames: 1\nFrame Time: 0.1\n0\n", 1.0)
    # The shipped sample reads back as a BVH of the asked length.
    from aclmoments.formats.bvh import parse_bvh

    sample = Path("data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh").read_text()
    original, looped = parse_bvh(sample), parse_bvh(looped_bvh(sample, 10.0, True))
    frames = int(np.ceil(10.0 / original.frame_time_s - 1e-6))  # 10 s at 0.008333 s
    assert looped.frames.shape == (1 + frames, original.frames.shape[1]) and frames >= 1200
    assert looped.frame_time_s == pytest.approx(original.frame_time_s)
    n = len(original.frames)
    np.testing.assert_array_equal(looped.frames[:n], original.frames)
    np.testing.assert_array_equal(looped.frames[n], original.frames[n - 2])
    # the turn back at the start of the motion skips the calibration frame
    np.testing.assert_array_equal(looped.frames[2 * n - 2], original.frames[2])


def test_the_long_case_build_is_held_to_the_long_trial_targets():
    import pandas as pd

    from aclmoments.studies.benchmark import _long_case_targets

    jobs = pd.DataFrame({"rule": ["dynamics", "uncertainty_draws", "uncertainty_draws"],
                         "s": [20.0, 50.0, 48.0], "cpu_s": [15.0, 44.0, 70.0],
                         "max_rss_MB": [900.0, 1200.0, 1600.0]})  # fmt: skip
    rows = _long_case_targets({"case": "c_long60s", "jobs": jobs},
                              {"long_trial_s": 60, "long_trial_MB": 1500})  # fmt: skip
    (cpu_name, cpu, _, cpu_ok), (rss_name, rss, _, rss_ok) = rows
    # Each job is held to the targets, not a rule's jobs summed.
    assert "uncertainty_draws" in cpu_name and cpu == "70.0 s" and not cpu_ok
    assert "uncertainty_draws" in rss_name and rss == "1600 MB" and not rss_ok
    jobs.loc[2, ["cpu_s", "max_rss_MB"]] = [30.0, 1000.0]
    rows = _long_case_targets({"case": "c", "jobs": jobs}, {"long_trial_s": 60,
                                                            "long_trial_MB": 1500})  # fmt: skip
    assert [r[1] for r in rows] == ["44.0 s", "1200 MB"] and all(r[3] for r in rows)
    assert _long_case_targets(None, {"long_trial_s": 60}) == []


def test_a_synthetic_running_trial_is_estimated_at_body_weight_on_average():
    from aclmoments.conventions import G_M_S2
    from aclmoments.studies.long_trials import run_once, running_trial

    trial = running_trial(2.1)  # six whole steps
    assert len(trial["raw_com"][0]) == 252  # 120 Hz
    acc_z = trial["com"]["com_z_m_s2"].to_numpy()
    assert (acc_z.mean() + G_M_S2) / G_M_S2 == pytest.approx(1.0, abs=1e-4)  # by design
    row = run_once(2.1)
    assert row["grid_samples"] == 2100 and row["knots"] > 0
    assert row["peak_rss_MB"] >= row["rss_before_MB"] > 0
    from aclmoments.defaults import configured
    from aclmoments.estimation.grf import GrfSettings, compute_grf

    table, _ = compute_grf(**trial, settings=GrfSettings.from_config(configured("grf")))
    # A run over whole steps: the estimate's mean vertical force is body weight (measured
    # 1.04: the 3 mm pose noise of the first and last frames and the record's edges).
    assert table["grf_z_N"].mean() / (70.0 * G_M_S2) == pytest.approx(1.0, abs=0.06)
