"""Uncertainty bands: the perturbed chain is the deterministic one when nothing is perturbed,
draws are deterministic and independent of batching, and the band, share and coverage
arithmetic is right."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aclmoments.physics.com import state_arrays
from aclmoments.physics.sole import sole_trajectories
from aclmoments.pipeline.body import com_and_sole
from aclmoments.pipeline.case import run_case
from aclmoments.studies import band_keys as bk
from aclmoments.studies import uncertainty as unc
from aclmoments.studies import uncertainty_bands as ub
from aclmoments.workflow_config import batch_indices

REPO = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
#: The shipped video-quality case L1 (50 Hz, 22 frames): a short track, quick to run.
L1 = {
    "case_id": "L1",
    "pose_file": "data/raw/L1/L1.bvh",
    "format": "bvh",
    "skeleton_preset": "aclmoments",
    "metres_per_unit": 0.01,
    "up_axis": "+y",
    "frame_rate_hz": 50.0,
    "body_mass_kg": 91.0,
    "height_m": 1.85,
    "sex": "male",
    "injured_side": "right",
    "ic_time_s": 0.12,
    "smoothing_cutoff_hz": 6.0,
}


@pytest.fixture(scope="module")
def case():
    """The shipped case L1 through run_case (the workflow's chain in memory) and its draws'
    inputs from the same stage parameters."""
    result = run_case("L1", config=REPO / "config" / "config.yaml", simulate=False)
    kp, dp = result.params["kinematics"], result.params["dynamics"]
    pose, kin = result.stage_tables["pose"], result.stage_tables["kinematics"]
    inputs = unc.case_inputs(
        {**kp["case"], **dp["case"]},
        pose.data,
        kin.meta,
        smoothing=kp["smoothing"],
        analysis_rate_hz=kp["analysis_rate_hz"],
        grf=dp["grf"],
        body_model=dp["body_model"],
        conventions=dp["conventions"],
        body_mass_kg=dp["case"]["body_mass_kg"],
    )
    quality = CONFIG["groundtruth"]["qualities"]["video"]
    settings = unc.UncertaintySettings.from_config(
        CONFIG["uncertainty"],
        quality,
        {"mass_mismatch_percent": 15.0, "length_mismatch_m": 0.015},
    )
    nominal = unc.run_draws(inputs, [unc.nominal_perturbation()])[0]
    return {"inputs": inputs, "settings": settings, "nominal": nominal, "result": result}


def _perturbations(case, indices, stream=0, sources=unc.SOURCES):
    t = case["inputs"].pose["time_s"].to_numpy()
    return [
        unc.draw_perturbation(
            case["settings"], t, 16, True, unc.draw_seed(7, "L1", stream, k), k, sources
        )
        for k in indices
    ]


def test_zero_perturbation_reproduces_the_deterministic_chain(case):
    """A draw with every perturbation off equals the case's own outputs (run_case, which
    equals the workflow's files: tests/test_pipeline.py): its published knee and ankle
    moments those of newton_euler, its GRF columns those of grf, to round-off."""
    tables = case["result"].tables
    ne, grf = tables["newton_euler"], tables["grf"]
    series = case["nominal"].series
    np.testing.assert_allclose(case["nominal"].time_s, ne["time_s"], rtol=0, atol=1e-12)
    assert case["nominal"].ic_time_s == pytest.approx(
        case["result"].stage_tables["grf"].meta["diagnostics"]["ic_time_s"], abs=1e-12
    )
    published = [c for c in series if c.endswith(("_Nm", "_Nm_kg")) and c in ne]
    assert len(published) >= 24, published
    for col in series:
        expected = ne[col] if col in ne else grf[col]
        scale = max(1.0, float(np.abs(expected).max()))
        np.testing.assert_allclose(series[col], expected, rtol=0, atol=1e-9 * scale, err_msg=col)


def test_the_com_pass_without_momentum_gives_the_same_com():
    """The draws' COM pass of a COP method without the angular momentum (pin.centerOfMass)
    gives the COM columns of the full pass (centroidal momentum over the mass) and the same
    sole points, the angular columns NaN."""
    result = run_case("L1", config=REPO / "config" / "config.yaml", simulate=False)
    kin = result.stage_tables["kinematics"].data
    t = kin["time_s"].to_numpy()
    q, v, a = state_arrays(kin)
    body = result.body
    full, sole = com_and_sole(body, t, q, v, a)
    plain, plain_sole = com_and_sole(body, t, q, v, a, momentum=False, segments=False)
    for col in [c for c in plain if c.startswith("com_")]:
        np.testing.assert_allclose(plain[col], full[col], rtol=0, atol=1e-10, err_msg=col)
    assert plain["angular_momentum_rate_x_Nm"].isna().all()
    assert not any(c.endswith("_com_x_m") for c in plain)
    for side, points in sole.items():
        for point, xyz in points.items():
            np.testing.assert_array_equal(plain_sole[side][point], xyz)
    # The sole points of the pass are MuJoCo's sites of the same model.
    mj_sole, _, _ = sole_trajectories(body.mj, body.cmap, q)
    for side, points in mj_sole.items():
        for point, xyz in points.items():
            np.testing.assert_allclose(sole[side][point], xyz, rtol=0, atol=1e-12)


def test_an_all_off_perturbation_is_the_nominal_draw(case):
    (p,) = _perturbations(case, [0], sources=())
    (r,) = unc.run_draws(case["inputs"], [p], case["nominal"])
    pd.testing.assert_frame_equal(r.series, case["nominal"].series)


def test_draws_are_deterministic_and_independent_of_batching(case):
    together = unc.run_draws(case["inputs"], _perturbations(case, [0, 1, 2]), case["nominal"])
    again = unc.run_draws(case["inputs"], _perturbations(case, [2]), case["nominal"])
    pd.testing.assert_frame_equal(together[2].series, again[0].series)
    a = _perturbations(case, [1])[0]
    b = _perturbations(case, [1])[0]
    np.testing.assert_array_equal(a.pose_error, b.pose_error)
    assert a.cop_shift_m == b.cop_shift_m and a.cutoff_factor == b.cutoff_factor
    # Other seeds, other draws; a draw differs from the nominal.
    c = unc.draw_perturbation(
        case["settings"], case["inputs"].pose["time_s"].to_numpy(), 16, True,
        unc.draw_seed(8, "L1", 0, 1), 1,
    )  # fmt: skip
    assert not np.array_equal(a.pose_error, c.pose_error)
    assert not together[0].series.equals(case["nominal"].series)


def test_draws_smoothed_in_chunks_equal_the_draws_smoothed_together(case, monkeypatch):
    # A long trial's draws are smoothed a few at a time (bounded memory); each draw's
    # result is the same as when the whole batch is smoothed together.
    perturbations = _perturbations(case, [0, 1, 2])
    together = unc.run_draws(case["inputs"], perturbations, case["nominal"])
    monkeypatch.setattr(unc, "CHUNK_SAMPLES", 1)
    assert unc.draws_per_chunk(case["inputs"]) == 1
    apart = unc.run_draws(case["inputs"], perturbations, case["nominal"])
    for a, b in zip(together, apart, strict=True):
        pd.testing.assert_frame_equal(a.series, b.series)
    monkeypatch.setattr(unc, "CHUNK_SAMPLES", 10**9)
    assert unc.draws_per_chunk(case["inputs"]) > len(perturbations)


def test_one_source_draws_share_that_source_with_the_all_source_draw(case):
    everything = _perturbations(case, [3])[0]
    cop_only = _perturbations(case, [3], sources=("cop",))[0]
    assert cop_only.cop_shift_m == everything.cop_shift_m
    assert cop_only.pose_error is None and cop_only.cutoff_factor == 1.0
    assert not cop_only.body_changed and cop_only.ic_shift_frames == 0


def test_pose_error_has_the_amplitudes_of_the_quality(case):
    settings = replace(case["settings"], quality={"drift_deg": 0.0, "frame_noise_deg": 2.0})
    t = np.arange(2000) / 50.0
    p = unc.draw_perturbation(settings, t, 16, True, [1, 2, 3, 4], 0)
    angle = list(unc.cv.COORDINATES).index("right_knee_valgus")
    assert np.rad2deg(p.pose_error[:, angle]).std() == pytest.approx(2.0, rel=0.1)
    assert np.all(p.pose_error[:, :3] == 0.0)  # translations: no amplitude given


def _long(values: np.ndarray, times: np.ndarray, column="x_ext_Nm") -> pd.DataFrame:
    """Draws (D, T) as the long layout of the draw files."""
    d, n = values.shape
    return pd.DataFrame(
        {
            "time_s": np.repeat(times, d),
            "time_from_ic_s": np.repeat(times, d),
            "draw": np.tile(np.arange(d, dtype=float), n),
            column: values.T.reshape(-1),
        }
    )


def test_percentiles_are_ordered_and_right():
    rng = np.random.default_rng(0)
    times = np.linspace(0.0, 0.2, 21)
    values = rng.standard_normal((200, len(times))) * (1.0 + times)
    band = ub.bands(_long(values, times))
    cols = [bk.percentile_column("x_ext_Nm", p) for p in bk.PERCENTILES]
    assert cols[0] == "x_ext_p05_Nm"
    arr = band[cols].to_numpy()
    assert np.all(np.diff(arr, axis=1) >= 0)
    np.testing.assert_allclose(band["x_ext_p50_Nm"], np.median(values, axis=0))
    np.testing.assert_allclose(band["x_ext_p95_Nm"], np.percentile(values, 95, axis=0))


def test_coverage_of_a_known_case():
    """Band [-1, 1]; the truth a ramp from -2 to 2 over the window: half its samples inside."""
    times = np.linspace(-0.05, 0.3, 351)
    coords = ub.leg_coordinates("right")
    band = {"time_s": times, "time_from_ic_s": times}
    truth = {"time_s": times}
    for c in coords:
        col = f"{c}_ext_Nm"
        band[bk.percentile_column(col, 5)] = -np.ones_like(times)
        band[bk.percentile_column(col, 50)] = np.zeros_like(times)
        band[bk.percentile_column(col, 95)] = np.ones_like(times)
        truth[col] = np.interp(times, [0.0, 0.15], [-2.0, 2.0])
    rows = ub.coverage_rows(
        "k", pd.DataFrame(band), pd.DataFrame(truth), 0.0, "right", "ext", (0.0, 0.15), 0.8
    )
    assert len(rows) == 6
    for row in rows:
        assert row["samples"] == 151
        assert row["coverage"] == pytest.approx(0.5, abs=0.01)
        assert not row["meets_target"]
        assert row["mean_band_width_Nm"] == pytest.approx(2.0)
    note = ub.coverage_note(rows, 0.8)
    assert "Under-coverage" in note and "6 of 6" in note


def test_variance_shares_sum_to_one():
    rng = np.random.default_rng(1)
    per = {s: rng.standard_normal(10) * 3.0**k for k, s in enumerate(unc.SOURCES)}
    shares = ub.variance_shares(per)
    assert sum(shares.values()) == pytest.approx(1.0)
    assert max(shares, key=shares.get) == unc.SOURCES[-1]
    assert all(np.isnan(v) for v in ub.variance_shares({"a": np.ones(4)}).values())


def test_peak_rows_on_real_draws(case):
    nominal = case["nominal"]
    results = unc.run_draws(case["inputs"], _perturbations(case, range(4)), nominal)
    draws = unc.draws_table(results, nominal.ic_time_s, (-0.05, 0.3))
    nom = unc.draws_table([nominal], nominal.ic_time_s, (-0.05, 0.3))
    shares = []
    for i, s in enumerate(unc.SOURCES):
        r = unc.run_draws(case["inputs"], _perturbations(case, range(3), 1 + i, (s,)), nominal)
        shares.append(unc.draws_table(r, nominal.ic_time_s, (-0.05, 0.3)).assign(source=s))
    rows = ub.peak_rows({"case_id": "L1"}, nom, draws, pd.concat(shares), "right", "ext")
    assert len(rows) == 6 * 2 * 2
    for row in rows:
        assert row["p05"] <= row["p50"] <= row["p95"]
        assert sum(row[f"share_{s}"] for s in unc.SOURCES) == pytest.approx(1.0)
        assert row["dominant_source"] in unc.SOURCES


def test_batches_cover_every_draw_once():
    batches = batch_indices(45, 20)
    assert [len(b) for b in batches] == [20, 20, 5]
    assert sum(batches, []) == list(range(45))
    assert unc.default_quality(200.0) == "lab" and unc.default_quality(50.0) == "video"


def test_a_coordinate_the_track_holds_constant_gets_no_pose_error(case):
    pose = case["inputs"].pose.copy()
    pose["right_knee_valgus_rad"] = 0.0
    inputs = replace(case["inputs"], pose=pose)
    (p,) = _perturbations(case, [0], sources=("pose",))
    ((_, q, _, _, _),) = unc.batch_kinematics(inputs, [p])
    k = list(unc.cv.COORDINATES).index("right_knee_valgus")
    assert np.all(q[:, k] == 0.0)
    assert np.ptp(q[:, k + 1]) > 0.0


@pytest.fixture(scope="module")
def batches(case):
    """A batch of two all-source draws and a shares batch of two draws per source, as the
    uncertainty_draws rule runs them."""
    settings = replace(case["settings"], share_draws=2)
    return (
        settings,
        unc.run_batch(case["inputs"], settings, "000", [0, 1], {"rule": "params"}),
        unc.run_batch(case["inputs"], settings, "shares", [], {"rule": "params"}),
    )


def test_a_batch_is_the_nominal_draw_and_its_seeded_draws(case, batches):
    settings, batch, shares = batches
    draws = batch["draws"].data
    assert set(draws["source"]) == {"nominal", "all"}
    t = case["inputs"].pose["time_s"].to_numpy()
    perturbations = [
        unc.draw_perturbation(
            settings, t, 16, True, unc.draw_seed(settings.seed, "L1", 0, k), k, unc.SOURCES
        )
        for k in (0, 1)
    ]
    results = unc.run_draws(case["inputs"], perturbations, case["nominal"], settings.window_s)
    expected = unc.draws_table(results, case["nominal"].ic_time_s, settings.window_s)
    got = draws[draws["source"] == "all"].drop(columns="source").reset_index(drop=True)
    pd.testing.assert_frame_equal(got, expected)
    assert batch["draws"].meta["params"] == {"rule": "params"}
    assert batch["draws"].meta["cost"]["draws"] == 2
    assert list(batch["summary"].data["source"]) == ["nominal", "all", "all"]
    per_source = shares["summary"].data["source"].value_counts()
    assert per_source["nominal"] == 1 and all(per_source[s] == 2 for s in unc.SOURCES)


def test_case_bands_peaks_and_table1_from_the_batches(batches):
    _, batch, shares = batches
    case = {"case_id": "L1", "injured_side": "right", "height_m": 1.85}
    draws, summary = batch["draws"], batch["summary"]
    tables = ub.case_bands(
        case,
        [(draws.data, draws.meta)],
        [summary.data],
        (shares["draws"].data, shares["draws"].meta),
    )
    band = tables["bands"].data
    assert len(band) == draws.data["time_s"].nunique()
    col = "right_knee_valgus_ext_Nm"
    nominal = draws.data[draws.data["source"] == "nominal"]
    np.testing.assert_array_equal(band[col], nominal[col])
    assert tables["bands"].meta["draws"] == 2
    peaks, table1 = tables["peaks"].data, tables["table1"].data
    assert len(peaks) == 6 * 2 * 2 and (peaks["draws"] == 2).all()
    assert table1["draws"].tolist() == [2]
    long = ub.peaks_with_intervals(table1, peaks)
    assert len(long) == len(bk.TABLE1_KEYS) + len(peaks)
    assert "peak" not in long and long["value"].notna().any()
    # Error curves of 1 % BW x height on the valgus axis: the calibrated median is the
    # deterministic chain less that error.
    residuals = pd.DataFrame(
        {
            "quality": "video",
            "design": "other",
            "axis": "knee_valgus",
            "draw_id": np.repeat(["a", "b"], 3),
            "time_from_ic_s": np.tile([-0.05, 0.1, 0.3], 2),
            "residual_pct_BWh": 1.0,
        }
    )
    calibrated = ub.case_bands(
        case, [(draws.data, draws.meta)], [summary.data], (shares["draws"].data, {"cost": {}}),
        residuals, quality="video", design="L1", calibration_file="errors.parquet",
    )  # fmt: skip
    band = calibrated["bands"].data
    mass = float(nominal["body_mass_kg"].iloc[0])
    expected = band[col] - 0.01 * mass * unc.cv.G_M_S2 * 1.85
    np.testing.assert_allclose(band[unc.cv.calibrated_column(col, 50)], expected, atol=1e-9)
    assert calibrated["bands"].meta["calibration_file"] == "errors.parquet"
    # Only the valgus axis has error curves: its peaks say whether their calibrated band keeps
    # to one side of zero at the peak, and in how much of the window; the other axes have no
    # verdict; a peak whose band straddles zero is listed as not resolved in the metadata.
    peaks = calibrated["peaks"].data
    valgus = peaks[peaks["axis"] == "knee_valgus"]
    assert valgus["sign_resolved_fraction"].between(0.0, 1.0).all()
    assert valgus["peak_sign_resolved"].isin([0.0, 1.0]).all()
    others = peaks[peaks["axis"] != "knee_valgus"]
    assert others[["sign_resolved_fraction", "peak_sign_resolved"]].isna().all().all()
    expected_unresolved = sorted(
        f"knee_valgus ({w})" for w in valgus.loc[valgus["peak_sign_resolved"] == 0.0, "window"]
    )
    assert calibrated["peaks"].meta["peak_sign_not_resolved"] == sorted(set(expected_unresolved))
    assert tables["peaks"].data["peak_sign_resolved"].isna().all()
    # A case whose chain applies a measured force gets no calibrated band from the load
    # estimator's error curves, and says why.
    measured = ub.case_bands(
        case, [(draws.data, draws.meta)], [summary.data], (shares["draws"].data, {"cost": {}}),
        residuals, quality="video", design="L1", measured_loads=True,
    )  # fmt: skip
    assert unc.cv.calibrated_column(col, 50) not in measured["bands"].data
    assert measured["bands"].meta["calibration"].startswith("none: the chain applies")
    assert measured["peaks"].data["peak_sign_resolved"].isna().all()


def test_the_sign_of_a_moment_is_resolved_where_its_calibrated_band_excludes_zero():
    # Ten samples in the window: the band above zero at three, below at two, straddling zero
    # at five; a sample outside the window and one past the draws' span (NaN) do not count.
    col = "right_knee_valgus_ext_Nm"
    t = np.array([-0.05, *np.linspace(0.0, 0.09, 10), 0.095])
    lo = np.array([5.0, 1, 2, 3, -9, -8, -1, -1, -1, -1, -1, np.nan])
    hi = np.array([9.0, 4, 5, 6, -2, -1, 1, 1, 1, 1, 1, np.nan])
    band = pd.DataFrame({"time_from_ic_s": t, unc.cv.calibrated_column(col, 5): lo,
                         unc.cv.calibrated_column(col, 95): hi})  # fmt: skip
    assert ub.sign_resolved_fraction(band, col, (0.0, 0.1)) == pytest.approx(0.5)
    assert np.isnan(ub.sign_resolved_fraction(None, col, (0.0, 0.1)))
    assert np.isnan(ub.sign_resolved_fraction(band, "right_knee_flexion_ext_Nm", (0.0, 0.1)))
    # A peak's sign: resolved where every path inside the band over the window peaks to that
    # side. Over 0-25 ms the band lies at 1-6 N m: a positive peak is resolved, a negative
    # one not. Over 0-45 ms it also reaches down to -9 N m, farther than the +3 N m it
    # surely reaches up: neither sign is resolved, though the band is above zero at 0-20 ms.
    # Over 30-45 ms it lies at -9 to -1 N m: a negative peak is resolved.
    assert ub.peak_sign_resolved(band, col, (0.0, 0.025), 1.0) == 1.0
    assert ub.peak_sign_resolved(band, col, (0.0, 0.025), -1.0) == 0.0
    assert ub.peak_sign_resolved(band, col, (0.0, 0.045), 1.0) == 0.0
    assert ub.peak_sign_resolved(band, col, (0.0, 0.045), -1.0) == 0.0
    assert ub.peak_sign_resolved(band, col, (0.03, 0.045), -1.0) == 1.0
    # Where the band straddles zero (50-90 ms) nothing is resolved; past the draws' span
    # (NaN) there is no verdict.
    assert ub.peak_sign_resolved(band, col, (0.05, 0.09), 1.0) == 0.0
    assert np.isnan(ub.peak_sign_resolved(band, col, (0.094, 0.096), 1.0))


def test_coverage_table_without_truth_cases_is_empty():
    table = ub.coverage_table([], [], [], {"moment_convention": "external"}, (0.0, 0.15), 0.8)
    assert list(table.columns) == ["case_id"] and table.empty
    assert "No case with a truth file" in ub.coverage_markdown(table, "Caption", 0.8)
