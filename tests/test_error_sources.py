"""The swap analysis of the accuracy errors (aclmoments.studies.error_sources), on a shipped truth:
known answers without a workflow run."""

import functools
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from settings_presets import plain_grf

from aclmoments import conventions as cv
from aclmoments.estimation.grf import GrfSettings, compute_grf
from aclmoments.formats.io import read_table
from aclmoments.physics.com import com_kinematics, state_arrays
from aclmoments.physics.engines import load_model, pinocchio_body_joints
from aclmoments.physics.inverse_dynamics import joint_moments_table
from aclmoments.physics.loads import FootLoads, load_bandwidth, matched_load_table
from aclmoments.physics.sole import sole_trajectories
from aclmoments.studies import error_sources as es
from aclmoments.studies.validation import draw_metrics

#: Engine agreement of the inverse dynamics (newton_euler.engine_tolerance of the shipped
#: config).
case_variants = functools.partial(es.case_variants, tolerance=1e-6)

REPO = Path(__file__).resolve().parents[1]
TRUTH = REPO / "data" / "raw" / "lab_cut" / "truth.parquet"
NO_FILTER = {"smoothing_info": {"method": "none"}}
BUTTERWORTH = {
    "smoothing_info": {"method": "butterworth", "butterworth_cutoff_hz": 10.0,
                       "butterworth_order": 2}
}  # fmt: skip
LOAD_METRICS = ("peak_vertical_grf_error_percent", "vertical_grf_rms_error_BW", "cop_rms_error_mm")


@pytest.fixture(scope="module")
def shipped():
    """The truth, its body (the truth model), exact kinematics and loads on its own grid."""
    truth, meta = read_table(TRUTH)
    model = load_model(TRUTH.parent / meta["model_file"])
    time_s = truth["time_s"].to_numpy()
    case = es.Case.from_fields({**meta, "case_id": "lab_cut", "contact_end_s": None})
    return {
        "truth": truth,
        "model": model,
        "case": case,
        "kinematics": es.truth_kinematics_on(truth, time_s),
        "loads": es.truth_loads_on(truth, time_s),
        "weight": float(sum(model[0].body_mass)) * 9.81,
    }


def perturbed(loads: pd.DataFrame, side: str, late_samples: int = 10) -> pd.DataFrame:
    """An 'estimate' of the truth's loads: force x 0.8, COP 3 cm anterior and 1 cm lateral,
    free moment x 0.5, and contact starting ``late_samples`` late."""
    est = loads.copy()
    est[[f"{side}_grf_{a}_N" for a in "xyz"]] *= 0.8
    on = est[f"{side}_contact"].to_numpy(bool)
    est.loc[on, f"{side}_cop_x_m"] += 0.03
    est.loc[on, f"{side}_cop_y_m"] -= 0.01
    est[f"{side}_free_moment_Nm"] *= 0.5
    late = np.flatnonzero(on)[:late_samples]
    cols = [c for c in est if c.startswith(f"{side}_") and not c.endswith("_contact")]
    est.loc[late, cols] = 0.0
    est.loc[late, f"{side}_contact"] = False
    return est


def test_truth_loads_on_the_truth_grid_are_the_truth(shipped):
    truth, loads, side = shipped["truth"], shipped["loads"], shipped["case"].injured_side
    for a in "xyz":
        np.testing.assert_allclose(loads[f"{side}_grf_{a}_N"], truth[f"{side}_grf_{a}_N"])
    given = np.isfinite(truth[f"{side}_cop_x_m"]).to_numpy()
    assert given.sum() > 100
    for a in "xyz":
        np.testing.assert_allclose(
            loads.loc[given, f"{side}_cop_{a}_m"], truth.loc[given, f"{side}_cop_{a}_m"], atol=1e-9
        )
    np.testing.assert_allclose(
        loads.loc[given, f"{side}_free_moment_Nm"],
        truth.loc[given, f"{side}_free_moment_Nm"],
        atol=1e-6,
    )
    # Below the truth's COP threshold the foot is still loaded (the wrench is kept).
    assert loads[f"{side}_contact"].sum() >= given.sum()


def test_resampled_truth_loads_keep_the_wrench(shipped):
    """Between the truth's samples, force and moment about the origin are the interpolated
    ones; the COP lies on the ground."""
    truth, side = shipped["truth"], shipped["case"].injured_side
    t = truth["time_s"].to_numpy()
    grid = t[:-1] + 0.0004
    loads = es.truth_loads_on(truth, grid)
    table = FootLoads.from_table(loads)
    on = table.contact[side]
    moment = table.moment_about(side, np.zeros(3))[on]
    for k, a in enumerate("xyz"):
        want = np.interp(grid, t, truth[f"{side}_plate_moment_{a}_Nm"])[on]
        np.testing.assert_allclose(moment[:, k], want, atol=1e-6)
        np.testing.assert_allclose(
            table.force_N[side][:, k], np.interp(grid, t, truth[f"{side}_grf_{a}_N"]), atol=1e-9
        )
    np.testing.assert_allclose(table.cop_m[side][on, 2], 0.0)


def _perturbed_variants(shipped, kinematics_meta, *variants):
    """:func:`case_variants` of the shipped truth with the perturbed loads as the estimate."""
    est = perturbed(shipped["loads"], shipped["case"].injured_side)
    return case_variants(
        shipped["model"], shipped["kinematics"], kinematics_meta, est, shipped["truth"],
        shipped["case"], plain_grf(), variants=variants,
    )  # fmt: skip


def test_exact_kinematics_truth_body_and_true_loads_give_no_error(shipped):
    """The true loads on the exact kinematics through the truth body give zero load error
    and, without a load filter, the truth's joint moments (round-off)."""
    rows, moments = _perturbed_variants(shipped, NO_FILTER, "true_loads",
                                        "exact_kinematics_true_loads")  # fmt: skip
    for row in rows:
        for metric in LOAD_METRICS:
            assert abs(row[metric]) < 1e-9, (row["variant"], metric, row[metric])
        for joint in ("knee", "ankle"):
            assert row[f"{joint}_rms_error_pct_BW_h"] < 1e-6, (row["variant"], joint)
    side = shipped["case"].injured_side
    for joint in ("knee", "ankle"):
        for coord, _ in cv.JOINT_HINGES[f"{side}_{joint}"]:
            np.testing.assert_allclose(
                moments["true_loads"][f"{coord}_Nm"], shipped["truth"][f"{coord}_Nm"], atol=1e-6
            )


def test_exact_kinematics_with_true_loads_are_not_filtered_against_a_filtered_case(shipped):
    """A case whose kinematics were low-passed (a Butterworth bandwidth) still gives the exact
    kinematics' variant unfiltered loads: through the truth body with true loads its moments
    are the truth's (round-off), where loads filtered against unfiltered coordinates would
    leave the mismatch artefact of the bandwidth step (several N m at the impact)."""
    rows, moments = _perturbed_variants(shipped, BUTTERWORTH, "exact_kinematics_true_loads")
    for joint in ("knee", "ankle"):
        assert rows[0][f"{joint}_rms_error_pct_BW_h"] < 1e-6, joint
    side = shipped["case"].injured_side
    for coord, _ in cv.JOINT_HINGES[f"{side}_knee"]:
        np.testing.assert_allclose(
            moments["exact_kinematics_true_loads"][f"{coord}_Nm"],
            shipped["truth"][f"{coord}_Nm"],
            atol=1e-6,
        )


def test_the_rate_of_angular_momentum_of_exact_kinematics_is_zero_in_flight(shipped):
    """Through the truth's own body the exact kinematics' rate of angular momentum about the
    COM vanishes in flight (the truth conserves it: below 1e-4 N m, the grid's interpolation)
    and is the truth's over the stance; the estimated kinematics carry their error into it."""
    est = perturbed(shipped["loads"], shipped["case"].injured_side)
    # A pose error: the lumbar flexion off by 1 deg at 5 Hz, its derivatives alike.
    kin = shipped["kinematics"].copy()
    w, amp = 2 * np.pi * 5.0, np.radians(1.0)
    phase = w * kin["time_s"].to_numpy()
    kin["lumbar_flexion_rad"] += amp * np.sin(phase)
    kin["lumbar_flexion_rad_s"] += amp * w * np.cos(phase)
    kin["lumbar_flexion_rad_s2"] -= amp * w**2 * np.sin(phase)
    rows, _ = case_variants(
        shipped["model"], kin, NO_FILTER, est, shipped["truth"], shipped["case"], plain_grf(),
        variants=("estimate", "exact_kinematics_true_loads"),
    )  # fmt: skip
    by = {row["variant"]: row for row in rows}
    exact = by["exact_kinematics_true_loads"]
    assert exact["flight_hdot_noise_Nm"] < 1e-4
    assert exact["stance_hdot_rms_Nm"] > 1.0
    assert by["estimate"]["flight_hdot_noise_Nm"] > 1.0


def test_true_loads_have_no_load_error_through_the_load_filter(shipped):
    """Loads are scored as given, before the bandwidth step."""
    est = perturbed(shipped["loads"], shipped["case"].injured_side)
    rows, _ = case_variants(
        shipped["model"], shipped["kinematics"], BUTTERWORTH, est, shipped["truth"],
        shipped["case"], plain_grf(), variants=("true_loads", "estimate"),
    )  # fmt: skip
    true_row, estimate_row = rows
    for metric in LOAD_METRICS:
        assert abs(true_row[metric]) < 1e-9
    assert estimate_row["peak_vertical_grf_error_percent"] == pytest.approx(-20.0, abs=1e-6)
    assert estimate_row["cop_rms_error_mm"] == pytest.approx(1000 * np.hypot(0.03, 0.01), rel=1e-6)
    assert estimate_row["knee_rms_error_pct_BW_h"] > true_row["knee_rms_error_pct_BW_h"]


def test_swapping_nothing_reproduces_the_estimate(shipped):
    """The estimate variant is the pipeline's computation: its loads are the estimate's, its
    moments those of joint_moments_table with the matched loads, its scores draw_metrics."""
    case, truth = shipped["case"], shipped["truth"]
    est = perturbed(shipped["loads"], case.injured_side)
    est["newton_grf_z_N"] = 1.0  # a column the loads do not carry
    loads = es.swapped_loads(est, shipped["loads"], "estimate", shipped["weight"])
    pd.testing.assert_frame_equal(loads, es.load_columns(est))
    rows, moments = case_variants(
        shipped["model"], shipped["kinematics"], BUTTERWORTH, est, truth, case, plain_grf(),
        variants=("estimate",),
    )  # fmt: skip
    mj, pm, cmap = shipped["model"]
    q, v, a = state_arrays(shipped["kinematics"])
    bandwidth = load_bandwidth(BUTTERWORTH["smoothing_info"])
    applied = FootLoads.from_table(matched_load_table(est, bandwidth, shipped["weight"]))
    want, _ = joint_moments_table(
        mj, pm, cmap, truth["time_s"].to_numpy(), q, v, a, applied, tolerance=1e-6
    )
    pd.testing.assert_frame_equal(moments["estimate"], want)
    metrics = draw_metrics(
        est, want, truth, side=case.injured_side, mass_kg=case.body_mass_kg,
        height_m=case.height_m, cutoff_hz=10.0,
    )  # fmt: skip
    for key, value in metrics.items():
        assert rows[0][key] == pytest.approx(value, nan_ok=True), key


def test_true_cop_and_true_force_take_the_truth_where_stated(shipped):
    side, weight = shipped["case"].injured_side, shipped["weight"]
    true = shipped["loads"]
    est = perturbed(true, side)
    force = [f"{side}_grf_{a}_N" for a in "xyz"]
    cop = [f"{side}_cop_{a}_m" for a in "xyz"]
    free = f"{side}_free_moment_Nm"
    loaded = (true[f"{side}_grf_z_N"] > es.LOADED_FZ_BW * weight).to_numpy()
    assert 0 < loaded.sum() < len(true)

    swapped = es.swapped_loads(est, true, "true_cop", weight)
    np.testing.assert_array_equal(swapped[force], est[force])
    np.testing.assert_array_equal(swapped.loc[loaded, cop], true.loc[loaded, cop])
    np.testing.assert_array_equal(swapped.loc[loaded, free], true.loc[loaded, free])
    np.testing.assert_array_equal(swapped.loc[~loaded, cop], est.loc[~loaded, cop])
    np.testing.assert_array_equal(swapped[f"{side}_contact"], est[f"{side}_contact"])

    swapped = es.swapped_loads(est, true, "true_force", weight)
    np.testing.assert_array_equal(swapped[force], true[force])
    est_on = est[f"{side}_contact"].to_numpy(bool)
    np.testing.assert_array_equal(swapped.loc[est_on, cop], est.loc[est_on, cop])
    np.testing.assert_array_equal(swapped.loc[est_on, free], est.loc[est_on, free])
    # Where only the truth touches, the estimate's nearest COP in contact is held.
    late = true[f"{side}_contact"].to_numpy(bool) & ~est_on
    assert late.sum() == 10
    first = np.flatnonzero(est_on)[0]
    np.testing.assert_array_equal(
        swapped.loc[late, cop].to_numpy(), np.repeat(est.loc[[first], cop].to_numpy(), 10, axis=0)
    )
    assert (swapped.loc[late, free] == 0.0).all()
    assert swapped[f"{side}_contact"].sum() == true[f"{side}_contact"].sum()
    np.testing.assert_allclose(swapped["grf_z_N"], true["grf_z_N"])


def test_exact_kinematics_estimated_loads_are_the_projects_estimate(shipped):
    """The estimated-loads variant uses compute_grf on the COM kinematics of the exact
    coordinates through the given body, with the case's IC."""
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    settings = GrfSettings.from_config(config["grf"])
    case, kin = shipped["case"], shipped["kinematics"]
    est = perturbed(shipped["loads"], case.injured_side)
    rows, _ = case_variants(
        shipped["model"], kin, NO_FILTER, est, shipped["truth"], case, settings,
        variants=("exact_kinematics_estimated_loads",),
    )  # fmt: skip
    mj, pm, cmap = shipped["model"]
    t = kin["time_s"].to_numpy()
    q, v, a = state_arrays(kin)
    com = com_kinematics(pm, cmap, pinocchio_body_joints(mj, pm), t, q, v, a)
    sole, _, _ = sole_trajectories(mj, cmap, q)
    grf, _ = compute_grf(
        t, com, sole, float(sum(mj.body_mass)), case.injured_side, settings,
        ic_time_s=case.ic_time_s,
    )  # fmt: skip
    peak = grf.loc[grf[f"{case.injured_side}_contact"], f"{case.injured_side}_grf_z_N"].max()
    assert rows[0]["peak_vertical_grf_N"] == pytest.approx(peak)
    assert np.isfinite(rows[0]["knee_rms_error_pct_BW_h"])


def test_markdown_has_the_caption_and_a_row_per_variant(shipped):
    est = perturbed(shipped["loads"], shipped["case"].injured_side)
    rows, _ = case_variants(
        shipped["model"], shipped["kinematics"], NO_FILTER, est, shipped["truth"],
        shipped["case"], plain_grf(), variants=("estimate", "true_loads", "true_cop"),
    )  # fmt: skip
    text = es.markdown(pd.DataFrame(rows))
    caption, table = text.split("\n\n")
    for name in es.VARIANTS:
        assert f"{name}:" in caption
    assert "% BW x height" in caption and "(mm)" in caption
    lines = table.strip().splitlines()
    assert len(lines) == 2 + 3
    assert lines[3].split(" | ")[2:5] == ["0", "0", "0"]  # true_loads: no load error


def test_unknown_variant_is_refused(shipped):
    with pytest.raises(ValueError, match="unknown"):
        es.swapped_loads(shipped["loads"], shipped["loads"], "true_mass", shipped["weight"])


def test_the_table_of_the_cases_records_how_the_estimate_reproduces(shipped):
    """error_sources_table: every variant of each case, and the estimate against the
    pipeline's own moments (here the estimate itself: no difference)."""
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    case = shipped["case"]
    est = perturbed(shipped["loads"], case.injured_side)
    _, moments = case_variants(
        shipped["model"], shipped["kinematics"], NO_FILTER, est, shipped["truth"], case,
        GrfSettings.from_config(config["grf"]), variants=("estimate",),
    )  # fmt: skip
    fields = {**case.__dict__, "cop_method": None}
    tables = {
        "model": shipped["model"],
        "kinematics": (shipped["kinematics"], NO_FILTER),
        "grf": est,
        "truth": shipped["truth"],
        "newton_euler": moments["estimate"],
    }
    table = es.error_sources_table([fields], [config["grf"]], [tables], tolerance=1e-6)
    assert table.data["variant"].tolist() == list(es.VARIANTS)
    assert table.meta["estimate_vs_newton_euler_max_abs_Nm"] == {case.case_id: 0.0}
    assert table.meta["params"]["cases"][0]["case_id"] == case.case_id


def test_error_sources_over_draws_are_the_mean_and_sd_of_each_design_quality_and_variant():
    rows = [
        {"case_id": f"{d}_{q}_{k}", "variant": v, "swapped": "", "knee_rms_error_pct_BW_h": x}
        for (d, q), base in ((("L1", "lab"), 1.0), (("L1", "video"), 3.0))
        for k in range(3)
        for v, x in (("estimate", base + k), ("true_loads", base / 2))
    ]
    draws = [
        {"case_id": f"{d}_{q}_{k}", "design": d, "quality": q, "draw": k}
        for d, q in (("L1", "lab"), ("L1", "video"))
        for k in range(3)
    ]
    summary = es.error_sources_over_draws(pd.DataFrame(rows), draws)
    pick = summary.set_index(["quality", "variant", "metric"])
    lab = pick.loc[("lab", "estimate", "knee_rms_error_pct_BW_h")]
    assert (
        lab["n_draws"] == 3
        and lab["mean"] == pytest.approx(2.0)
        and lab["sd"] == pytest.approx(1.0)
    )
    assert pick.loc[("video", "true_loads", "knee_rms_error_pct_BW_h"), "mean"] == 1.5
    text = es.markdown_over_draws(summary)
    assert "| L1 | lab | estimate |" in text and "L1 lab: 3" in text
    with pytest.raises(ValueError, match="no validation draw"):
        es.error_sources_over_draws(pd.DataFrame(rows), draws[:2])


# --------------------------------------------------------------------------------------------
# On real force plates (aclmoments.studies.measured_error_sources)
# --------------------------------------------------------------------------------------------


def test_the_real_plate_error_sources_go_through_the_pipelines_own_chain():
    # bmc_running: the plate-load moments recomputed here are the published ones exactly;
    # the estimate variant's moment differences are those of newton_euler_estimated against
    # newton_euler over 0-150 ms after the plate's stance start; swapping the plate's force in
    # leaves no vertical force difference and the plate's COP no COP difference.
    from aclmoments.estimation.measured import measured_stance
    from aclmoments.pipeline.case import run_case
    from aclmoments.studies import measured_error_sources as mes

    result = run_case("bmc_running", REPO / "config/config.yaml", simulate=False)
    tables, stages, body = result.tables, result.stage_tables, result.body
    case = {"case_id": "bmc_running", "injured_side": "left", "height_m": result.row["height_m"],
            "contact_end_s": None, "cop_method": None}  # fmt: skip
    grf_config = yaml.safe_load((REPO / "config/config.yaml").read_text())["grf"]
    table = mes.measured_error_sources_table(
        [case],
        [{"model": (body.mj, body.pm, body.cmap),
          "kinematics": (tables["kinematics"], stages["kinematics"].meta),
          **{k: tables[k] for k in ("grf", "grf_estimated", "newton_euler", "com")},
          "grf_estimated_meta": stages["grf_estimated"].meta}],
        tolerance=1e-6, grf_params=[grf_config],
    )  # fmt: skip
    assert table.extra["reference_vs_newton_euler_max_abs_Nm"]["bmc_running"] < 1e-9
    rows = table.data.set_index("variant")
    start, _ = measured_stance(tables["grf"], "left")
    ne, est = tables["newton_euler"], tables["newton_euler_estimated"]
    t = ne["time_s"].to_numpy() - start
    window = (t >= 0.0 - 1e-9) & (t <= 0.15 + 1e-9)
    d = (est["left_knee_flexion_Nm"] - ne["left_knee_flexion_Nm"]).to_numpy()[window]
    assert rows.loc["estimate", "knee_flexion_rms_difference_Nm"] == pytest.approx(
        np.sqrt(np.mean(d**2)), rel=1e-9
    )
    assert rows.loc["measured_force", "vertical_grf_rms_difference_BW"] == 0.0
    assert rows.loc["measured_cop", "cop_rms_difference_mm"] == 0.0
    assert rows.loc["estimate", "vertical_grf_rms_difference_BW"] > 0.1
    # On this running trial the COP holds the ankle error: with the plate's COP the ankle
    # dorsiflexion difference falls from 4.4 to 0.75 % BW x h (measured), with the plate's
    # force it does not fall.
    ankle = rows["ankle_dorsiflexion_rms_difference_pct_BW_h"]
    assert ankle["measured_cop"] < 0.3 * ankle["estimate"] < ankle["measured_force"]
    # The estimator recovers the plate's force from the COM path that force drives (a known
    # answer: 3.6 % BW RMS with the weight chosen by cross-validation), not from the pose's
    # COM with any weight of these (20-24 % BW): the pose's COM holds the vertical force.
    vertical = rows["vertical_grf_rms_difference_BW"]
    assert vertical["plate_com_gcv"] < 0.06
    assert min(vertical[["pose_com", "pose_com_gcv", "estimate"]]) > 2.5 * vertical["plate_com_gcv"]
    # With the configured weight the fit smooths the plate's own path about as much.
    assert vertical["plate_com"] > 0.15
