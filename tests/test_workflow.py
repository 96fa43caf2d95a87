"""The workflow itself, on a temporary copy of the repository: lint, format, a full run of the
sample case, incremental cases and configuration errors that stop before any job."""

import os
import shutil
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from aclmoments.io import read_table
from aclmoments.kinematics import kinematics_columns

REPO = Path(__file__).resolve().parents[1]
IGNORE = shutil.ignore_patterns(
    ".git",
    ".snakemake",
    "results",
    "logs",
    "benchmarks",
    "__pycache__",
    ".pytest_cache",
    ".ruff_cache",
    ".venv",
)
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
CASE_IDS = [
    line.split("\t")[0]
    for line in (REPO / "config" / "cases.tsv").read_text().splitlines()[1:]
    if line.strip() and not line.startswith("#")
]


def _sheet_rows():
    lines = (REPO / "config" / "cases.tsv").read_text().splitlines()
    header = lines[0].split("\t")
    rows = [line.split("\t") for line in lines[1:] if line.strip() and not line.startswith("#")]
    return [dict(zip(header, row, strict=False)) for row in rows]


#: Default cases with a measured force (grf.method is "measured" in the shipped config).
MEASURED_CASE_IDS = [r["case_id"] for r in _sheet_rows() if r.get("force_file")]

pytestmark = pytest.mark.workflow


def copy_repo(dest: Path) -> Path:
    shutil.copytree(REPO, dest, ignore=IGNORE)
    return dest


def run(args, cwd, check=True):
    """Run a command in ``cwd``; a copy of the repository runs its own copy of the package."""
    env = {**os.environ, "PYTHONPATH": str(Path(cwd) / "src")}
    proc = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, args))} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


#: Fewer uncertainty draws in the test copy (the default is 20 per case, 8 per source).
TEST_UNCERTAINTY = (
    ("draws: 20 ", "draws: 4 "),
    ("batch_size: 20 ", "batch_size: 4 "),
    ("share_draws: 8 ", "share_draws: 2 "),
    ("body_variants: 5 ", "body_variants: 2 "),
)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A copy of the repository on which the default workflow has run with --cores 2 (with
    fewer uncertainty draws)."""
    repo = copy_repo(tmp_path_factory.mktemp("wf") / "repo")
    config = repo / "config" / "config.yaml"
    text = config.read_text()
    for old, new in TEST_UNCERTAINTY:
        assert old in text, old
        text = text.replace(old, new, 1)
    config.write_text(text)
    run([*SNAKEMAKE, "--cores", "2"], repo)
    return repo


def test_lint_and_formatting():
    run([*SNAKEMAKE, "--lint"], REPO)
    run([sys.executable, "-m", "snakefmt", "--check", "."], REPO)
    run([sys.executable, "-m", "ruff", "check", "."], REPO)
    run([sys.executable, "-m", "ruff", "format", "--check", "."], REPO)


def test_dry_run_plans_import_and_kinematics_for_every_case():
    out = run([*SNAKEMAKE, "-n", "--forceall", "--cores", "2"], REPO).stdout
    for rule in ("kinematics", "dynamics", "simulate", "case_figures"):
        assert f"rule {rule}:" in out or f"localrule {rule}:" in out


def test_error_sources_is_planned_by_the_validation_target_only():
    """The error-source table (several seconds) is not part of the default run."""
    default = run([*SNAKEMAKE, "-n", "--forceall", "--cores", "2"], REPO).stdout
    validation = run([*SNAKEMAKE, "-n", "--forceall", "--cores", "2", "validation"], REPO).stdout
    assert "rule error_sources:" not in default
    assert "rule error_sources:" in validation


def test_sample_case_outputs(built):
    kin, meta = read_table(built / "results" / "cmu_127_13" / "kinematics.parquet")
    assert list(kin.columns) == kinematics_columns()
    assert (kin.dtypes == "float64").all()
    assert not kin.isna().any().any()
    step = np.diff(kin["time_s"])
    np.testing.assert_allclose(step, 1e-3, rtol=1e-9)
    assert meta["case_id"] == "cmu_127_13" and meta["stage"] == "kinematics"
    assert meta["versions"]["numpy"] == np.__version__
    assert meta["units"]["right_knee_flexion_rad_s"] == "rad/s"
    # Running: the knee of the swing leg flexes to between 60 and 130 degrees on both legs.
    for side in ("left", "right"):
        peak = np.rad2deg(kin[f"{side}_knee_flexion_rad"].max())
        assert 60.0 < peak < 130.0, f"{side} peak knee flexion {peak:.1f} deg"
    pose, pose_meta = read_table(built / "results" / "cmu_127_13" / "pose.parquet")
    assert pose_meta["skeleton"]["segment_lengths_m"]["right_thigh"] == pytest.approx(
        0.42, abs=0.03
    )
    assert pose_meta["quality"]["dropped_first_frame"] is True
    for ext in ("png", "svg"):
        assert (
            built / "results" / "figures" / "cmu_127_13" / f"knee_ankle_angles.{ext}"
        ).stat().st_size > 1000


def test_new_row_builds_only_that_case(built):
    bvh = built / "data" / "raw" / "cmu_127_13" / "cmu_127_13_run_sidestep_left.bvh"
    (built / "data" / "raw" / "second").mkdir(exist_ok=True)
    shutil.copy(bvh, built / "data" / "raw" / "second" / "second.bvh")
    sheet = built / "config" / "cases.tsv"
    original = sheet.read_text()
    row = original.splitlines()[1].split("\t")
    row[0], row[1] = "second_case", "data/raw/second/second.bvh"
    sheet.write_text(original + "\t".join(row) + "\n")
    try:
        out = run([*SNAKEMAKE, "-n", "--cores", "2"], built).stdout
        cases = {
            line.split("case=")[1].split(",")[0].strip()
            for line in out.splitlines()
            if "case=" in line
        }
        assert cases == {"second_case"}
    finally:
        sheet.write_text(original)


def planned_jobs(repo, *args) -> dict[str, int]:
    """Rule -> number of jobs that ``snakemake -n`` plans in ``repo`` (none: {})."""
    out = run([*SNAKEMAKE, "-n", *(args or ("--cores", "2"))], repo).stdout
    if "Job stats:" not in out:
        assert "Nothing to be done" in out, out
        return {}
    jobs = {}
    for line in out.split("Job stats:", 1)[1].splitlines()[3:]:
        parts = line.split()
        if len(parts) != 2 or parts[0] == "total":
            break
        jobs[parts[0]] = int(parts[1])
    return jobs


@contextmanager
def edited(path: Path, old: str, new: str):
    """``path`` with ``old`` replaced by ``new`` (which must occur), restored afterwards."""
    original = path.read_text()
    assert old in original, f"{old!r} not in {path}"
    path.write_text(original.replace(old, new, 1))
    try:
        yield
    finally:
        path.write_text(original)


FIGURE_RULES = {
    "case_figures",
    "fig3",
    "input_quality",
    "grf_vs_measured_figure",
    "uncertainty_fig3",
    "all",
}


def test_built_workflow_is_up_to_date(built):
    assert planned_jobs(built) == {}


def test_comment_in_figure_module_plans_only_figure_jobs(built):
    module = built / "src" / "aclmoments" / "figures.py"
    with edited(module, '"""Figures', '# A comment.\n"""Figures'):
        jobs = planned_jobs(built)
    assert set(jobs) <= FIGURE_RULES, jobs
    assert jobs["case_figures"] == len(CASE_IDS) and jobs["fig3"] == 1


def test_source_note_plans_no_numeric_job(built):
    sheet = built / "config" / "cases.tsv"
    with edited(sheet, "(real lab capture, 120 Hz)", "(real lab capture at 120 Hz)"):
        jobs = planned_jobs(built)
    assert jobs == {"case_figures": 1, "fig3": 1, "all": 1}, jobs


def test_simulation_gain_plans_only_that_stage_and_what_depends_on_it(built):
    config = built / "config" / "config.yaml"
    with edited(config, "kp_per_s: 2000.0", "kp_per_s: 2500.0"):
        jobs = planned_jobs(built)
    assert jobs["simulate"] == len(CASE_IDS), jobs
    assert not set(jobs) & {"kinematics", "dynamics"}, jobs
    downstream = {"case_figures", "tables", "fig3", "qc_case", "qc_table"}
    numeric = {"simulate", "accuracy_table", "accuracy_shipped", "input_quality", "all"}
    assert set(jobs) <= numeric | downstream


def test_uncertainty_bands_tables_and_more_draws(built):
    """Every case has bands with ordered percentiles, Table 1 and the peaks have intervals,
    the truth cases' coverage is reported; more draws plan only the new batch."""
    from aclmoments.uncertainty import PERCENTILES, percentile_column

    for case in CASE_IDS:
        band, meta = read_table(built / "results" / case / "uncertainty.parquet")
        assert meta["draws"] == 4
        col = "right_knee_valgus_ext_Nm"  # both legs are in every band file
        values = band[[percentile_column(col, p) for p in PERCENTILES]].to_numpy()
        assert np.all(np.diff(values, axis=1) >= -1e-9)
        assert (built / "results" / "figures" / case / "overview_bands.png").stat().st_size > 1e4
    peaks, _ = read_table(built / "results" / "tables" / "peaks_with_intervals.parquet")
    assert set(peaks["case_id"]) == set(CASE_IDS)
    coverage, _ = read_table(built / "results" / "tables" / "uncertainty_coverage.parquet")
    truth_cases = {r["case_id"] for r in _sheet_rows() if r.get("truth_file")}
    assert set(coverage["case_id"]) == truth_cases
    assert len(coverage) == 6 * len(truth_cases)
    md = (built / "results" / "tables" / "uncertainty_coverage.md").read_text()
    if not coverage["meets_target"].all():
        assert "Under-coverage" in md
    with edited(built / "config" / "config.yaml", "draws: 4 ", "draws: 8 "):
        jobs = planned_jobs(built)
    assert jobs["uncertainty_draws"] == len(CASE_IDS), jobs  # batch 001 only
    assert not set(jobs) & {"kinematics", "dynamics", "simulate"}, jobs


def test_a_grf_override_of_one_quality_plans_only_that_qualitys_cases(built):
    video = {r["case_id"] for r in _sheet_rows() if r.get("quality") == "video"}
    assert video and len(video) < len(CASE_IDS)
    config = built / "config" / "config.yaml"
    with edited(config, "video: {lean_weight: 1.0e-2}", "video: {lean_weight: 2.0e-2}"):
        jobs = planned_jobs(built)
    assert jobs["dynamics"] == len(video), jobs
    assert "kinematics" not in jobs, jobs


@pytest.mark.parametrize(
    "old, new",
    [
        # The gain study's grid is not part of a case's simulation.
        ("sweep_kp_per_s: [250.0,", "sweep_kp_per_s: [300.0,"),
        # The moving-average window while the Butterworth filter is selected.
        ("window_s: 0.05", "window_s: 0.08"),
    ],
)
def test_unused_setting_plans_nothing(built, old, new):
    with edited(built / "config" / "config.yaml", old, new):
        assert planned_jobs(built) == {}


def test_slurm_profile_plans_the_whole_workflow(tmp_path):
    import snakemake_executor_plugin_slurm  # noqa: F401  (the profile's executor)

    repo = copy_repo(tmp_path / "repo")
    proc = run([*SNAKEMAKE, "--profile", "profiles/slurm", "-n"], repo)
    out = proc.stdout
    assert "Using profiles profiles/slurm" in proc.stdout + proc.stderr
    jobs = planned_jobs(repo, "--profile", "profiles/slurm")
    per_case = {"kinematics", "simulate", "case_figures"}
    assert {rule: jobs.get(rule) for rule in per_case} == dict.fromkeys(per_case, len(CASE_IDS))
    # A case with a measured force has its own dynamics rule.
    measured = len(MEASURED_CASE_IDS)
    assert jobs.get("dynamics", 0) + jobs.get("dynamics_measured", 0) == len(CASE_IDS)
    assert jobs.get("dynamics_measured", 0) == jobs.get("grf_vs_measured_figure", 0) == measured
    assert {"tables", "fig3", "accuracy_table", "input_quality", "all"} <= set(jobs)
    # One cluster job per case runs its chain.
    assert out.count("Group job case") == len(CASE_IDS)


def test_bad_config_stops_before_any_job(tmp_path):
    repo = copy_repo(tmp_path / "repo")
    sheet = repo / "config" / "cases.tsv"
    lines = sheet.read_text().splitlines()
    row = lines[1].split("\t")
    row[lines[0].split("\t").index("body_mass_kg")] = "-70"
    sheet.write_text("\n".join([lines[0], "\t".join(row)]) + "\n")
    proc = run([*SNAKEMAKE, "--cores", "2"], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "case 'cmu_127_13', column 'body_mass_kg'" in message
    assert ">= 20" in message
    assert not (repo / "results").exists()


def test_sample_case_body_model_grf_and_inverse_dynamics(built):
    from aclmoments import engines
    from aclmoments.com import com_columns

    case = built / "results" / "cmu_127_13"
    anthro, _ = read_table(case / "anthropometry.parquet")
    assert len(anthro) == 16
    assert anthro["mass_kg"].sum() == pytest.approx(70.0, rel=1e-12)
    mj = engines.load_mujoco(case / "model.xml")
    pm = engines.load_pinocchio(case / "model.xml")
    assert mj.nv == pm.nv == 51
    worst = engines.compare_engines(mj, pm, engines.coordinate_map(mj, pm))
    assert max(worst.values()) < 1e-9
    com, _ = read_table(case / "com.parquet")
    assert list(com.columns) == com_columns()
    grf, meta = read_table(case / "grf.parquet")
    assert not grf.select_dtypes("number").isna().any().any()
    # Running: the injured (right) foot's peak vertical force is 1.5-4 body weights.
    assert 1.5 < grf["grf_vertical_BW"].max() < 4.0
    # The default (consistent) estimate: no pull, inside the friction cone (mu = 1), and the
    # applied force's impulse is the COM momentum change between the flights around it.
    for side in ("left", "right"):
        f = grf[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy()
        assert (f[:, 2] >= 0).all()
        assert (np.hypot(f[:, 0], f[:, 1]) <= f[:, 2] * (1 + 1e-9) + 1e-9).all()
    assert meta["diagnostics"]["grf_estimator"] == "consistent"
    ne, ne_meta = read_table(case / "newton_euler.parquet")
    assert {"right_knee_valgus_Nm", "left_ankle_inversion_Nm", "residual_mz_Nm"} <= set(ne)
    # Published moments: external (ACL convention), JCS, N m/kg and % BW x height, COP band.
    assert ne_meta["moment_convention"] == "external" and ne_meta["moment_frame"] == "jcs"
    np.testing.assert_allclose(ne["right_knee_valgus_ext_Nm"], -ne["right_knee_valgus_Nm"])
    np.testing.assert_allclose(ne["right_knee_valgus_ext_Nm_kg"], -ne["right_knee_valgus_Nm"] / 70)
    assert {"right_knee_valgus_ext_pct_BWh", "right_knee_valgus_ext_cop_lo_Nm"} <= set(ne)
    assert ne_meta["units"]["right_knee_valgus_ext_pct_BWh"] == "% BW x height"
    assert (ne["right_knee_valgus_ext_cop_lo_Nm"] <= ne["right_knee_valgus_ext_Nm"] + 1e-9).all()
    assert ne_meta["engine_agreement"]["max_rel"] < 1e-6
    for table in ("kinematics_summary", "grf_quality", "residuals"):
        for ext in ("parquet", "csv", "md"):
            assert (built / "results" / "tables" / f"{table}.{ext}").stat().st_size > 100


def test_report_builds(built):
    run([*SNAKEMAKE, "--report", "results/report.html"], built)
    html = (built / "results" / "report.html").read_text(errors="replace")
    assert "knee_ankle_angles.png" in html and "kinematics_summary.csv" in html


#: Bounds on the accuracy of the shipped ground-truth cases (results/tables/accuracy_shipped,
#: one draw each), set from what the estimator reaches with a margin: a change that makes the
#: moments or the GRF worse fails here. Units: % (peak GRF), BW (vertical GRF RMS), % BW x
#: height (knee and ankle moment RMS over 0-150 ms after IC, pooled over the three axes).
ACCURACY_BOUNDS = {
    "lab": {
        "abs_peak_vertical_grf_error_percent": 50.0,
        "vertical_grf_rms_error_BW": 1.0,
        "knee_rms_error_pct_BW_h": 11.5,
        "ankle_rms_error_pct_BW_h": 11.0,
    },
    "video": {
        "abs_peak_vertical_grf_error_percent": 65.0,
        "vertical_grf_rms_error_BW": 1.15,
        "knee_rms_error_pct_BW_h": 21.0,
        "ankle_rms_error_pct_BW_h": 8.0,
    },
}


def test_accuracy_of_shipped_truth_cases_is_bounded(built):
    """At least one lab and one video case are scored, and none is worse than its bound."""
    draws, _ = read_table(built / "results" / "tables" / "accuracy_shipped_draws.parquet")
    draws = draws[draws["source"] == "id"]
    assert {"lab", "video"} <= set(draws["quality"])
    draws = draws.assign(
        abs_peak_vertical_grf_error_percent=draws["peak_vertical_grf_error_percent"].abs()
    )
    for _, row in draws.iterrows():
        for metric, bound in ACCURACY_BOUNDS[row["quality"]].items():
            assert np.isfinite(row[metric]), (row["case_id"], metric)
            assert row[metric] <= bound, (row["case_id"], metric, row[metric], bound)


def test_wrong_frame_time_is_carried_through_with_a_failed_gate_and_strict_stops(tmp_path):
    """The sample file's Frame Time doubled (60 Hz read for 120 Hz data): the run finishes,
    qc.md fails the case on its flight COM acceleration and the figures carry the mark; with
    qc.strict the run stops at that gate."""
    repo = copy_repo(tmp_path / "repo")
    sheet = repo / "config" / "cases.tsv"
    header, sample = sheet.read_text().splitlines()[:2]
    row = sample.split("\t")
    row[header.split("\t").index("frame_rate_hz")] = ""
    sheet.write_text("\n".join([header, "\t".join(row)]) + "\n")
    bvh = repo / "data" / "raw" / "cmu_127_13" / "cmu_127_13_run_sidestep_left.bvh"
    lines = bvh.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("Frame Time:"))
    assert float(lines[k].split(":")[1]) == pytest.approx(1 / 120, rel=1e-4)
    lines[k] = "Frame Time: 0.0166667"
    bvh.write_text("\n".join(lines) + "\n")
    targets = ["results/tables/qc.md", "results/figures/cmu_127_13/overview.png"]
    run([*SNAKEMAKE, "--cores", "2", *targets], repo)
    qc_md = (repo / "results" / "tables" / "qc.md").read_text()
    assert "| cmu_127_13 | FAIL | flight_com_acceleration" in qc_md
    table, _ = read_table(repo / "results" / "tables" / "qc.parquet")
    row = table[table["gate"] == "flight_com_acceleration"].iloc[0]
    assert row["status"] == "fail" and -3.5 < row["value"] < -1.0  # about -9.81 / 4
    config = repo / "config" / "config.yaml"
    config.write_text(config.read_text().replace("strict: false", "strict: true", 1))
    proc = run([*SNAKEMAKE, "--cores", "2", *targets], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "gate flight_com_acceleration failed" in message
    assert "Traceback" not in message


def test_bad_input_is_one_line_without_traceback(tmp_path):
    repo = copy_repo(tmp_path / "repo")
    sheet = repo / "config" / "cases.tsv"
    header, sample = sheet.read_text().splitlines()[:2]
    row = sample.split("\t")
    row[header.split("\t").index("frame_rate_hz")] = "60"
    sheet.write_text("\n".join([header, "\t".join(row)]) + "\n")
    proc = run([*SNAKEMAKE, "--cores", "2", "results/cmu_127_13/pose.parquet"], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert (
        "case cmu_127_13: data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh: gate "
        "frame_rate" in message
    )
    assert "Traceback" not in message
    assert not (repo / "results" / "cmu_127_13" / "pose.parquet").exists()


@pytest.mark.parametrize("content", ["", "# a comment only\n\n", None])
def test_empty_sheet_is_one_clean_line(tmp_path, content):
    repo = copy_repo(tmp_path / "repo")
    sheet = repo / "config" / "cases.tsv"
    sheet.write_text(sheet.read_text().splitlines()[0] + "\n" if content is None else content)
    proc = run([*SNAKEMAKE, "-n", "--cores", "2"], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "Invalid configuration: config/cases.tsv: the cases sheet has no" in message
    assert "Traceback" not in message and 'File "' not in message


def test_real_running_trial_is_scored_against_its_force_plate(built):
    """The shipped running trial (OpenSim model, IK motion, force plates, OpenSim inverse
    dynamics) goes through every stage; its estimate is scored against the plate."""
    tables = built / "results" / "tables"
    scores, _ = read_table(tables / "grf_vs_measured.parquet")
    row = scores.set_index("case_id").loc["bmc_running"]
    assert row["side"] == "left"
    # The left stance on the second plate: 0.40-0.66 s, peak about 1620 N (10 Hz filtered).
    assert row["stance_start_s"] == pytest.approx(0.40, abs=0.01)
    assert row["stance_end_s"] == pytest.approx(0.66, abs=0.01)
    assert row["peak_vertical_measured_N"] == pytest.approx(1600.0, abs=60.0)
    assert abs(row["peak_vertical_error_percent"]) < 30.0
    assert row["opensim_id_knee_flexion_rms_percent_bw_height"] < 1.5
    assert row["opensim_id_ankle_dorsiflexion_rms_percent_bw_height"] < 1.5
    assert "bmc_running" in (tables / "grf_vs_measured.md").read_text()
    for table in ("kinematics_summary", "grf_quality", "residuals", "tracking_rms", "sim_vs_id"):
        cases, _ = read_table(tables / f"{table}.parquet")
        assert "bmc_running" in set(cases["case_id"]), table
    summary, _ = read_table(tables / "kinematics_summary.parquet")
    bmc = summary.set_index("case_id").loc["bmc_running"]
    assert bmc["body_mass_kg"] == pytest.approx(70.0, abs=0.1)  # the model's mass
    assert bmc["ic_source"] == "measured force"
    grf, meta = read_table(built / "results" / "bmc_running" / "grf.parquet")
    assert meta["diagnostics"]["grf_source"] == "measured"
    assert meta["diagnostics"]["measured_force"]["source"] == "opensim_external_loads"
    for name in ("grf_estimated", "newton_euler_estimated"):
        assert (built / "results" / "bmc_running" / f"{name}.parquet").is_file()
    for ext in ("png", "svg"):
        path = built / "results" / "figures" / "bmc_running" / f"grf_vs_measured.{ext}"
        assert path.stat().st_size > 10_000


def test_cases_without_force_are_untouched_by_the_measured_force(built):
    """A BVH case without a force file: no measured-force files or metadata, the Newton's-law
    GRF in grf.parquet, and no setting of the measured force reruns any of its jobs."""
    case = built / "results" / "cmu_127_13"
    assert not (case / "grf_estimated.parquet").exists()
    assert not (case / "newton_euler_estimated.parquet").exists()
    grf, meta = read_table(case / "grf.parquet")
    assert "grf_source" not in meta["diagnostics"]
    assert "unmeasured_contact" not in grf
    assert set(meta["params"]["settings"]) >= {"height_threshold_m", "cop_method"}
    config = built / "config" / "config.yaml"
    for old, new in (
        ("grf:\n", "grf:\n  contact_threshold_N: 30.0\n"),
        ("grf:\n", "grf:\n  measured_cutoff_hz: 12.0\n"),
    ):
        with edited(config, old, new):
            jobs = planned_jobs(built)
        cases = set(MEASURED_CASE_IDS)
        assert jobs.get("dynamics", 0) == 0, jobs
        assert jobs.get("dynamics_measured", 0) == len(cases), jobs
        assert jobs.get("kinematics", 0) == 0, jobs


def test_csv_case_without_force_builds_as_before(built):
    """A CSV case of model coordinates (written from the sample case's pose) builds through
    import and dynamics with the Newton's-law GRF, whatever the measured-force settings."""
    pose, _ = read_table(built / "results" / "cmu_127_13" / "pose.parquet")
    csv = built / "data" / "raw" / "csv_case" / "pose.csv"
    csv.parent.mkdir(exist_ok=True)
    pose.to_csv(csv, index=False)
    sheet = built / "config" / "cases.tsv"
    original = sheet.read_text()
    header = original.splitlines()[0].split("\t")
    row = dict.fromkeys(header, "")
    row.update(
        case_id="csv_case",
        pose_file="data/raw/csv_case/pose.csv",
        format="csv",
        body_mass_kg="70",
        height_m="1.75",
        sex="male",
        injured_side="right",
    )
    sheet.write_text(original + "\t".join(row[h] for h in header) + "\n")
    try:
        target = "results/csv_case/newton_euler.parquet"
        run([*SNAKEMAKE, "--cores", "2", target], built)
        grf, meta = read_table(built / "results" / "csv_case" / "grf.parquet")
        assert "grf_source" not in meta["diagnostics"]
        assert not (built / "results" / "csv_case" / "grf_estimated.parquet").exists()
        ne, _ = read_table(built / target)
        assert np.isfinite(ne["right_knee_flexion_Nm"]).all()
        with edited(built / "config" / "config.yaml", "grf:\n", "grf:\n  method: estimate\n"):
            jobs = planned_jobs(built, "--cores", "2", target)
        assert jobs == {}, jobs
    finally:
        sheet.write_text(original)
