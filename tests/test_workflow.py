"""The workflow itself, on temporary copies of the repository: lint, format, the smoke run
(config/test/) shared by the tests of a built workflow (``built``, and with ``-m full`` the
default run of every shipped case), incremental cases and configuration errors that stop
before any job."""

import shutil
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from repo_copy import (
    FRAME_TIME_TARGETS,
    REPO,
    SAMPLE,
    SNAKEMAKE,
    case_ids,
    copy_repo,
    edited_config,
    edited_sheet,
    job_stats,
    load_config,
    measured_case_ids,
    planned_jobs,
    read_sheet,
    run,
    run_all,
    sample_sheet,
    sheet_rows,
    smoke_config,
    truth_case_ids,
)

from aclmoments.estimation.kinematics import kinematics_columns
from aclmoments.formats.io import read_table

pytestmark = pytest.mark.workflow

SHEET = REPO / "config" / "cases.tsv"
SMOKE_SHEET = REPO / "config" / "test" / "cases.tsv"


@contextmanager
def edited_text(path: Path, old: str, new: str):
    """A source file with ``old`` replaced by ``new`` (which must occur), restored afterwards
    (the configuration is changed through YAML: ``edited_config``)."""
    original = path.read_text()
    assert old in original, f"{old!r} not in {path}"
    path.write_text(original.replace(old, new, 1))
    try:
        yield
    finally:
        path.write_text(original)


def test_smoke_sheet_is_the_shipped_rows_of_a_sample_truth_and_measured_case():
    """config/test/cases.tsv: rows of config/cases.tsv as shipped, the sample case, at least
    one ground-truth case and a case with a measured force; the smoke configuration changes
    the sheet and the uncertainty draws only."""
    header, shipped = read_sheet(SHEET)
    smoke_header, smoke = read_sheet(SMOKE_SHEET)
    assert smoke_header == header
    by_id = {r["case_id"]: r for r in shipped}
    for row in smoke:
        assert row == by_id[row["case_id"]], row["case_id"]
    assert smoke[0]["case_id"] == SAMPLE
    assert any(r["truth_file"] for r in smoke) and any(r["force_file"] for r in smoke)
    assert len(smoke) < len(shipped)
    config = smoke_config()
    assert config["cases"] == "config/test/cases.tsv"
    assert set(config) == {"cases", "uncertainty"}


def test_shipped_truth_cases_have_lab_and_video_quality():
    """The full run's accuracy test scores a lab and a video case (``-m full``)."""
    assert {r["quality"] for r in read_sheet(SHEET)[1] if r["truth_file"]} >= {"lab", "video"}


def test_lint_and_formatting():
    commands = [
        [*SNAKEMAKE, "--lint"],
        [sys.executable, "-m", "snakefmt", "--check", "."],
        [sys.executable, "-m", "ruff", "check", "."],
        [sys.executable, "-m", "ruff", "format", "--check", "."],
    ]
    run_all([(command, REPO) for command in commands])


@pytest.fixture(scope="module")
def default_plans(tmp_path_factory) -> dict[str, str]:
    """What ``snakemake -n --forceall`` plans for the shipped configuration (every case), for
    the default target and for ``validation`` (with one draw per design and quality: the
    same rules as the default 200, planned in a fraction of the time)."""
    dry_run = [*SNAKEMAKE, "-n", "--forceall", "--cores", "2"]
    one_draw = tmp_path_factory.mktemp("plans") / "one_draw.yaml"
    one_draw.write_text("validation: {draws: 1}\n")
    validation = [*dry_run, "validation", "--configfile", "config/config.yaml", str(one_draw)]
    default, validation = run_all([(dry_run, REPO), (validation, REPO)])
    return {"default": default.stdout, "validation": validation.stdout}


def test_dry_run_plans_import_and_kinematics_for_every_case(default_plans):
    out = default_plans["default"]
    for rule in ("kinematics", "dynamics", "simulate", "case_figures"):
        assert f"rule {rule}:" in out or f"localrule {rule}:" in out


def test_error_sources_is_planned_by_the_validation_target_only(default_plans):
    """The error-source table (several seconds) is not part of the default run."""
    assert "rule error_sources:" not in default_plans["default"]
    assert "rule error_sources:" in default_plans["validation"]


def test_sample_case_outputs(each_build):
    built = each_build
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
    figure = built / "results" / "figures" / "cmu_127_13" / "knee_ankle_angles"
    assert figure.with_suffix(".png").stat().st_size > 1000
    assert not figure.with_suffix(".svg").exists()  # figures.svg is off by default


def test_new_row_builds_only_that_case(each_build):
    built = each_build
    bvh = built / "data" / "raw" / "cmu_127_13" / "cmu_127_13_run_sidestep_left.bvh"
    (built / "data" / "raw" / "second").mkdir(exist_ok=True)
    shutil.copy(bvh, built / "data" / "raw" / "second" / "second.bvh")
    sample = next(r for r in sheet_rows(built) if r["case_id"] == SAMPLE)
    row = {**sample, "case_id": "second_case", "pose_file": "data/raw/second/second.bvh"}
    with edited_sheet(built, add=[row]):
        out = run([*SNAKEMAKE, "-n", "--cores", "2"], built).stdout
    cases = {
        line.split("case=")[1].split(",")[0].strip() for line in out.splitlines() if "case=" in line
    }
    assert cases == {"second_case"}


FIGURE_RULES = {
    "case_figures",
    "fig3",
    "input_quality",
    "grf_vs_measured_figure",
    "uncertainty_fig3",
    "all",
}


def test_built_workflow_is_up_to_date(each_build):
    assert planned_jobs(each_build) == {}


def test_comment_in_figure_module_plans_only_figure_jobs(each_build):
    module = each_build / "src" / "aclmoments" / "outputs" / "figures.py"
    with edited_text(module, '"""Figures', '# A comment.\n"""Figures'):
        jobs = planned_jobs(each_build)
    assert set(jobs) <= FIGURE_RULES, jobs
    assert jobs["case_figures"] == len(case_ids(each_build)) and jobs["fig3"] == 1


def test_parse_cache_follows_an_edit_of_the_imports(each_build):
    """The code fingerprints' parses are kept in .snakemake/aclmoments/ by content: a script
    that starts to import another module is parsed again (its new parse is in the cache), so
    that a change of that module reruns its rule (and nothing else: the module is outside the
    default run). ``--touch`` records the edited script's parameters as a run of the job would
    (the job's output does not depend on the import), and the shipped script's afterwards."""
    import hashlib
    import json

    cache = each_build / ".snakemake" / "aclmoments" / "parse_cache.json"
    assert cache.is_file()
    script = each_build / "workflow" / "scripts" / "qc_table.py"
    study = each_build / "src" / "aclmoments" / "studies" / "gain_study.py"
    old = "from aclmoments.outputs import qc\n"
    record = [*SNAKEMAKE, "--cores", "2", "--touch", "results/tables/qc.md"]
    try:
        with edited_text(script, old, old + "from aclmoments.studies import gain_study  # noqa\n"):
            assert planned_jobs(each_build) == {"qc_table": 1, "all": 1}
            digest = hashlib.sha256(script.read_bytes()).hexdigest()
            parses = json.loads(cache.read_text())["imports"]
            edited = [names for key, names in parses.items() if key.startswith(f"{digest}:")]
            assert edited and "aclmoments.studies.gain_study" in edited[0], edited
            run(record, each_build)
            with edited_text(study, '"""', '# A comment.\n"""'):
                assert planned_jobs(each_build) == {"qc_table": 1, "all": 1}
            assert planned_jobs(each_build) == {}
    finally:
        run(record, each_build)  # back to the shipped script's parameters
    assert planned_jobs(each_build) == {}


def test_source_note_plans_no_numeric_job(each_build):
    source = next(r["source"] for r in sheet_rows(each_build) if r["case_id"] == SAMPLE)
    old, new = "(real lab capture, 120 Hz)", "(real lab capture at 120 Hz)"
    assert old in source
    with edited_sheet(each_build, {(SAMPLE, "source"): source.replace(old, new)}):
        jobs = planned_jobs(each_build)
    assert jobs == {"case_figures": 1, "fig3": 1, "all": 1}, jobs


def test_svg_switch_plans_only_the_figure_jobs(each_build):
    assert load_config(each_build)["figures"]["svg"] is False
    with edited_config(each_build, {"figures.svg": True}):
        jobs = planned_jobs(each_build)
    cases = len(case_ids(each_build))
    assert jobs["case_figures"] == cases and jobs["fig3"] == 1, jobs
    assert jobs["uncertainty_fig3"] == 1, jobs
    assert set(jobs) <= FIGURE_RULES, jobs


def test_simulation_gain_plans_only_that_stage_and_what_depends_on_it(each_build):
    assert load_config(each_build)["simulation"]["kp_per_s"] == 2000.0
    with edited_config(each_build, {"simulation.kp_per_s": 2500.0}):
        jobs = planned_jobs(each_build)
    assert jobs["simulate"] == len(case_ids(each_build)), jobs
    assert not set(jobs) & {"kinematics", "dynamics"}, jobs
    downstream = {"case_figures", "tables", "fig3", "qc_case", "qc_table"}
    numeric = {"simulate", "accuracy_table", "accuracy_shipped", "input_quality", "all"}
    assert set(jobs) <= numeric | downstream


def test_uncertainty_bands_tables_and_more_draws(each_build):
    """Every case has bands with ordered percentiles, Table 1 and the peaks have intervals,
    the truth cases' coverage is reported; more draws plan only the new batch."""
    from aclmoments.studies.band_keys import PERCENTILES, percentile_column

    built = each_build
    cases = case_ids(built)
    draws = smoke_config()["uncertainty"]["draws"]
    assert load_config(built)["uncertainty"]["draws"] == draws == 4
    for case in cases:
        band, meta = read_table(built / "results" / case / "uncertainty.parquet")
        assert meta["draws"] == draws
        col = "right_knee_valgus_ext_Nm"  # both legs are in every band file
        values = band[[percentile_column(col, p) for p in PERCENTILES]].to_numpy()
        assert np.all(np.diff(values, axis=1) >= -1e-9)
        assert (built / "results" / "figures" / case / "overview_bands.png").stat().st_size > 1e4
    peaks, _ = read_table(built / "results" / "tables" / "peaks_with_intervals.parquet")
    assert set(peaks["case_id"]) == set(cases)
    coverage, _ = read_table(built / "results" / "tables" / "uncertainty_coverage.parquet")
    truth_cases = set(truth_case_ids(built))
    assert truth_cases and set(coverage["case_id"]) == truth_cases
    assert len(coverage) == 6 * len(truth_cases)
    md = (built / "results" / "tables" / "uncertainty_coverage.md").read_text()
    if not coverage["meets_target"].all():
        assert "Under-coverage" in md
    with edited_config(built, {"uncertainty.draws": 2 * draws}):
        jobs = planned_jobs(built)
    assert jobs["uncertainty_draws"] == len(cases), jobs  # batch 001 only
    assert not set(jobs) & {"kinematics", "dynamics", "simulate"}, jobs


def test_a_grf_override_of_one_quality_plans_only_that_qualitys_cases(each_build):
    video = {r["case_id"] for r in sheet_rows(each_build) if r["quality"] == "video"}
    assert video and len(video) < len(case_ids(each_build))
    key = "grf.by_quality.video.lean_weight"
    assert load_config(each_build)["grf"]["by_quality"]["video"]["lean_weight"] == 1.0e-2
    with edited_config(each_build, {key: 2.0e-2}):
        jobs = planned_jobs(each_build)
    assert jobs["dynamics"] == len(video), jobs
    assert "kinematics" not in jobs, jobs


def test_unused_settings_plan_nothing(each_build):
    """The gain study's grid is not part of a case's simulation, and the moving-average
    window is not read while the Butterworth filter is selected. (Both at once: a job is
    planned when a setting it reads changed, so no job for both means none for either.)"""
    smoothing = load_config(each_build)["kinematics"]["smoothing"]
    assert smoothing["method"] == "butterworth"
    changes = {"simulation.sweep_kp_per_s.0": 300.0, "kinematics.smoothing.wma.window_s": 0.08}
    with edited_config(each_build, changes):
        assert planned_jobs(each_build) == {}


def test_slurm_profile_plans_the_whole_workflow(tmp_path):
    import snakemake_executor_plugin_slurm  # noqa: F401  (the profile's executor)

    repo = copy_repo(tmp_path / "repo")
    proc = run([*SNAKEMAKE, "--profile", "profiles/slurm", "-n"], repo)
    out = proc.stdout
    assert "Using profiles profiles/slurm" in proc.stdout + proc.stderr
    jobs = job_stats(out)
    cases = case_ids(repo)
    per_case = {"kinematics", "simulate", "case_figures"}
    assert {rule: jobs.get(rule) for rule in per_case} == dict.fromkeys(per_case, len(cases))
    # A case with a measured force has its own dynamics rule.
    measured = len(measured_case_ids(repo))
    assert measured
    assert jobs.get("dynamics", 0) + jobs.get("dynamics_measured", 0) == len(cases)
    assert jobs.get("dynamics_measured", 0) == jobs.get("grf_vs_measured_figure", 0) == measured
    assert {"tables", "fig3", "accuracy_table", "input_quality", "all"} <= set(jobs)
    # One cluster job per case runs its chain.
    assert out.count("Group job case") == len(cases)


def test_bad_config_stops_before_any_job(tmp_path):
    repo = copy_repo(tmp_path / "repo")
    sample_sheet(repo, body_mass_kg="-70")
    proc = run([*SNAKEMAKE, "--cores", "2"], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "case 'cmu_127_13', column 'body_mass_kg'" in message
    assert ">= 20" in message
    assert not (repo / "results").exists()


def test_sample_case_body_model_grf_and_inverse_dynamics(each_build):
    from aclmoments.physics import engines
    from aclmoments.physics.com import com_columns

    built = each_build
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
    from aclmoments.estimation.grf import LOAD_COM_COLUMNS

    # The pose's COM, then the COM path that grf.parquet's force drives.
    assert list(com.columns) == com_columns() + LOAD_COM_COLUMNS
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


def test_report_builds(each_build):
    run([*SNAKEMAKE, "--report", "results/report.html"], each_build)
    html = (each_build / "results" / "report.html").read_text(errors="replace")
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


def test_accuracy_of_shipped_truth_cases_is_bounded(each_build):
    """Every truth case of the build is scored (with ``-m full`` every shipped one, a lab and
    a video case among them: test_shipped_truth_cases_have_lab_and_video_quality), and none
    is worse than its bound."""
    draws, _ = read_table(each_build / "results" / "tables" / "accuracy_shipped_draws.parquet")
    draws = draws[draws["source"] == "id"]
    truth = {r["case_id"]: r["quality"] for r in sheet_rows(each_build) if r["truth_file"]}
    assert set(draws["case_id"]) == set(truth)
    assert set(draws["quality"]) == set(truth.values())
    draws = draws.assign(
        abs_peak_vertical_grf_error_percent=draws["peak_vertical_grf_error_percent"].abs()
    )
    for _, row in draws.iterrows():
        for metric, bound in ACCURACY_BOUNDS[row["quality"]].items():
            assert np.isfinite(row[metric]), (row["case_id"], metric)
            assert row[metric] <= bound, (row["case_id"], metric, row[metric], bound)


def test_wrong_frame_time_is_carried_through_with_a_failed_gate_and_strict_stops(
    doubled_frame_time,
):
    """The sample file's Frame Time doubled (60 Hz read for 120 Hz data): the run finishes,
    qc.md fails the case on its flight COM acceleration and the figures carry the mark; with
    qc.strict the run stops at that gate. The sample case alone, with the smoke
    configuration's uncertainty draws (repo_copy.setup_doubled_frame_time)."""
    repo = doubled_frame_time
    for target in FRAME_TIME_TARGETS:
        assert (repo / target).is_file(), target
    qc_md = (repo / "results" / "tables" / "qc.md").read_text()
    assert "| cmu_127_13 | FAIL | flight_com_acceleration" in qc_md
    table, _ = read_table(repo / "results" / "tables" / "qc.parquet")
    row = table[table["gate"] == "flight_com_acceleration"].iloc[0]
    assert row["status"] == "fail" and -3.5 < row["value"] < -1.0  # about -9.81 / 4
    with edited_config(repo, {"qc.strict": True}):
        proc = run([*SNAKEMAKE, "--cores", "2", *FRAME_TIME_TARGETS], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "gate flight_com_acceleration failed" in message
    assert "Traceback" not in message


def test_bad_input_is_one_line_without_traceback(tmp_path):
    repo = copy_repo(tmp_path / "repo")
    sample_sheet(repo, frame_rate_hz="60")
    proc = run([*SNAKEMAKE, "--cores", "2", "results/cmu_127_13/pose.parquet"], repo, check=False)
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert (
        "case cmu_127_13: data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh: gate "
        "frame_rate" in message
    )
    assert "Traceback" not in message
    assert not (repo / "results" / "cmu_127_13" / "pose.parquet").exists()


EMPTY_SHEETS = {"empty": "", "comments": "# a comment only\n\n", "header": None}


@pytest.fixture(scope="module")
def empty_sheet_runs(tmp_path_factory) -> dict:
    """``snakemake -n`` on copies whose sheet is empty, only comments, or only the header
    (all at once)."""
    repos = []
    for name, content in EMPTY_SHEETS.items():
        repo = copy_repo(tmp_path_factory.mktemp(name) / "repo")
        sheet = repo / "config" / "cases.tsv"
        sheet.write_text(sheet.read_text().splitlines()[0] + "\n" if content is None else content)
        repos.append(repo)
    procs = run_all([([*SNAKEMAKE, "-n", "--cores", "2"], repo) for repo in repos], check=False)
    return dict(zip(EMPTY_SHEETS, procs, strict=True))


@pytest.mark.parametrize("content", list(EMPTY_SHEETS))
def test_empty_sheet_is_one_clean_line(empty_sheet_runs, content):
    proc = empty_sheet_runs[content]
    assert proc.returncode != 0
    message = proc.stdout + proc.stderr
    assert "Invalid configuration: config/cases.tsv: the cases sheet has no" in message
    assert "Traceback" not in message and 'File "' not in message


def test_real_running_trial_is_scored_against_its_force_plate(each_build):
    """The shipped running trial (OpenSim model, IK motion, force plates, OpenSim inverse
    dynamics) goes through every stage; its estimate is scored against the plate."""
    built = each_build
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
    path = built / "results" / "figures" / "bmc_running" / "grf_vs_measured.png"
    assert path.stat().st_size > 10_000


@pytest.mark.parametrize(
    "key, value", [("grf.contact_threshold_N", 30.0), ("grf.measured_cutoff_hz", 12.0)]
)
def test_cases_without_force_are_untouched_by_the_measured_force(each_build, key, value):
    """A BVH case without a force file: no measured-force files or metadata, the Newton's-law
    GRF in grf.parquet, and no setting of the measured force reruns any of its jobs."""
    built = each_build
    case = built / "results" / "cmu_127_13"
    assert not (case / "grf_estimated.parquet").exists()
    assert not (case / "newton_euler_estimated.parquet").exists()
    grf, meta = read_table(case / "grf.parquet")
    assert "grf_source" not in meta["diagnostics"]
    assert "unmeasured_contact" not in grf
    assert set(meta["params"]["settings"]) >= {"height_threshold_m", "cop_method"}
    with edited_config(built, {key: value}):
        jobs = planned_jobs(built)
    cases = set(measured_case_ids(built))
    assert cases
    assert jobs.get("dynamics", 0) == 0, jobs
    assert jobs.get("dynamics_measured", 0) == len(cases), jobs
    assert jobs.get("kinematics", 0) == 0, jobs


def test_csv_case_without_force_builds_as_before(each_build):
    """A CSV case of model coordinates (written from the sample case's pose) builds through
    import and dynamics with the Newton's-law GRF, whatever the measured-force settings."""
    built = each_build
    pose, _ = read_table(built / "results" / "cmu_127_13" / "pose.parquet")
    csv = built / "data" / "raw" / "csv_case" / "pose.csv"
    csv.parent.mkdir(exist_ok=True)
    pose.to_csv(csv, index=False)
    row = {
        "case_id": "csv_case",
        "pose_file": "data/raw/csv_case/pose.csv",
        "format": "csv",
        "body_mass_kg": "70",
        "height_m": "1.75",
        "sex": "male",
        "injured_side": "right",
    }
    with edited_sheet(built, add=[row]):
        target = "results/csv_case/newton_euler.parquet"
        run([*SNAKEMAKE, "--cores", "2", target], built)
        grf, meta = read_table(built / "results" / "csv_case" / "grf.parquet")
        assert "grf_source" not in meta["diagnostics"]
        assert not (built / "results" / "csv_case" / "grf_estimated.parquet").exists()
        ne, _ = read_table(built / target)
        assert np.isfinite(ne["right_knee_flexion_Nm"]).all()
        with edited_config(built, {"grf.method": "estimate"}):
            jobs = planned_jobs(built, "--cores", "2", target)
        assert jobs == {}, jobs
