"""Uncertainty bands: the perturbed chain is the deterministic one when nothing is perturbed,
draws are deterministic and independent of batching, and the band, share and coverage
arithmetic is right."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aclmoments import bodymodel, engines
from aclmoments import uncertainty as unc
from aclmoments.com import com_kinematics, com_positions, state_arrays
from aclmoments.conventions import publish_moments
from aclmoments.grf import GrfSettings, compute_grf
from aclmoments.inputs import read_case_pose
from aclmoments.inverse_dynamics import joint_moments_table
from aclmoments.kinematics import case_kinematics
from aclmoments.loads import FootLoads, load_bandwidth, matched_load_table
from aclmoments.pose import coordinate_columns
from aclmoments.sole import sole_trajectories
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
    track = read_case_pose(L1, base_dir=REPO)
    kin, info, window = case_kinematics(
        track.data,
        analysis_rate_hz=1000.0,
        smoothing=CONFIG["kinematics"]["smoothing"],
        cutoff_hz=L1["smoothing_cutoff_hz"],
    )
    anthropometry = bodymodel.case_anthropometry(
        track.skeleton, L1["body_mass_kg"], L1["height_m"], L1["sex"]
    )
    inputs = unc.CaseInputs(
        case_id="L1",
        pose=track.data,
        skeleton=track.skeleton,
        smoothing=unc.case_smoothing(CONFIG["kinematics"]["smoothing"], 6.0),
        analysis_rate_hz=1000.0,
        window_s=None,
        body_mass_kg=L1["body_mass_kg"],
        height_m=L1["height_m"],
        sex="male",
        injured_side="right",
        ic_time_s=0.12,
        contact_end_s=None,
        grf_settings=GrfSettings.from_config(CONFIG["grf"]),
        body_model=CONFIG["body_model"],
        conventions=CONFIG["conventions"],
        anthropometry=anthropometry,
    )
    quality = CONFIG["groundtruth"]["qualities"]["video"]
    settings = unc.UncertaintySettings.from_config(
        CONFIG["uncertainty"],
        quality,
        {"mass_mismatch_percent": 15.0, "length_mismatch_m": 0.015},
    )
    nominal = unc.run_draws(inputs, [unc.nominal_perturbation()])[0]
    return {
        "inputs": inputs,
        "settings": settings,
        "nominal": nominal,
        "kin": kin,
        "info": info,
        "anthropometry": anthropometry,
    }


def _perturbations(case, indices, stream=0, sources=unc.SOURCES):
    t = case["inputs"].pose["time_s"].to_numpy()
    return [
        unc.draw_perturbation(
            case["settings"], t, 16, True, unc.draw_seed(7, "L1", stream, k), k, sources
        )
        for k in indices
    ]


def test_zero_perturbation_reproduces_the_deterministic_chain(case):
    """The chain of the dynamics rule (workflow/scripts/dynamics.py), written out here with
    the same functions: the
    unperturbed draw gives the same moments and GRF to round-off."""
    kin, info = case["kin"], case["info"]
    table, geometry = case["anthropometry"]
    model, _ = bodymodel.case_models(
        table,
        geometry,
        model_name="L1",
        timestep_s=0.001,
        contact_friction=1.0,
        contact_radius_m=0.02,
    )
    mj, pm, cmap = engines.load_model_text(model)
    t = kin["time_s"].to_numpy()
    q, v, a = state_arrays(kin)
    com = com_kinematics(pm, cmap, engines.pinocchio_body_joints(mj, pm), t, q, v, a)
    sole, _, _ = sole_trajectories(mj, cmap, q)
    mass = float(sum(mj.body_mass))
    pose = case["inputs"].pose
    raw_com = (
        pose["time_s"].to_numpy(float),
        com_positions(pm, cmap, pose[coordinate_columns()].to_numpy(float)),
    )
    grf, _ = compute_grf(
        t,
        com,
        sole,
        mass,
        "right",
        GrfSettings.from_config(CONFIG["grf"]),
        ic_time_s=0.12,
        raw_com=raw_com,
    )
    applied = matched_load_table(grf, load_bandwidth(info), mass * 9.81)
    moments, _ = joint_moments_table(mj, pm, cmap, t, q, v, a, FootLoads.from_table(applied))
    published = publish_moments(
        moments,
        unc.JOINTS,
        convention="external",
        frame="jcs",
        angles=kin,
        body_mass_kg=mass,
        height_m=1.85,
    )
    series = case["nominal"].series
    np.testing.assert_allclose(case["nominal"].time_s, t, rtol=0, atol=1e-12)
    for col in series:
        expected = published[col] if col in published else grf[col]
        scale = max(1.0, float(np.abs(expected).max()))
        np.testing.assert_allclose(series[col], expected, rtol=0, atol=1e-9 * scale, err_msg=col)
    # The COM columns the GRF reads are com_kinematics' own.
    body = case["nominal"].cache["body"]
    mine, soles = unc.com_table(body, t, q, v, a, momentum=True)
    for col in mine:
        np.testing.assert_allclose(mine[col], com[col], rtol=0, atol=1e-10, err_msg=col)
    # Without the momentum (the other COP methods) the COM columns are the same.
    plain, _ = unc.com_table(body, t, q, v, a, momentum=False)
    for col in [c for c in plain if c.startswith("com_")]:
        np.testing.assert_allclose(plain[col], com[col], rtol=0, atol=1e-10, err_msg=col)
    # ... and so are the sole points MuJoCo's sites give.
    for side, points in sole.items():
        for point, xyz in points.items():
            np.testing.assert_allclose(soles[side][point], xyz, rtol=0, atol=1e-12)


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
    band = unc.bands(_long(values, times))
    cols = [unc.percentile_column("x_ext_Nm", p) for p in unc.PERCENTILES]
    assert cols[0] == "x_ext_p05_Nm"
    arr = band[cols].to_numpy()
    assert np.all(np.diff(arr, axis=1) >= 0)
    np.testing.assert_allclose(band["x_ext_p50_Nm"], np.median(values, axis=0))
    np.testing.assert_allclose(band["x_ext_p95_Nm"], np.percentile(values, 95, axis=0))


def test_coverage_of_a_known_case():
    """Band [-1, 1]; the truth a ramp from -2 to 2 over the window: half its samples inside."""
    times = np.linspace(-0.05, 0.3, 351)
    coords = unc.leg_coordinates("right")
    band = {"time_s": times, "time_from_ic_s": times}
    truth = {"time_s": times}
    for c in coords:
        col = f"{c}_ext_Nm"
        band[unc.percentile_column(col, 5)] = -np.ones_like(times)
        band[unc.percentile_column(col, 50)] = np.zeros_like(times)
        band[unc.percentile_column(col, 95)] = np.ones_like(times)
        truth[col] = np.interp(times, [0.0, 0.15], [-2.0, 2.0])
    rows = unc.coverage_rows(
        "k", pd.DataFrame(band), pd.DataFrame(truth), 0.0, "right", "ext", (0.0, 0.15), 0.8
    )
    assert len(rows) == 6
    for row in rows:
        assert row["samples"] == 151
        assert row["coverage"] == pytest.approx(0.5, abs=0.01)
        assert not row["meets_target"]
        assert row["mean_band_width_Nm"] == pytest.approx(2.0)
    note = unc.coverage_note(rows, 0.8)
    assert "Under-coverage" in note and "6 of 6" in note


def test_variance_shares_sum_to_one():
    rng = np.random.default_rng(1)
    per = {s: rng.standard_normal(10) * 3.0**k for k, s in enumerate(unc.SOURCES)}
    shares = unc.variance_shares(per)
    assert sum(shares.values()) == pytest.approx(1.0)
    assert max(shares, key=shares.get) == unc.SOURCES[-1]
    assert all(np.isnan(v) for v in unc.variance_shares({"a": np.ones(4)}).values())


def test_peak_rows_on_real_draws(case):
    nominal = case["nominal"]
    results = unc.run_draws(case["inputs"], _perturbations(case, range(4)), nominal)
    draws = unc.draws_table(results, nominal.ic_time_s, (-0.05, 0.3))
    nom = unc.draws_table([nominal], nominal.ic_time_s, (-0.05, 0.3))
    shares = []
    for i, s in enumerate(unc.SOURCES):
        r = unc.run_draws(case["inputs"], _perturbations(case, range(3), 1 + i, (s,)), nominal)
        shares.append(unc.draws_table(r, nominal.ic_time_s, (-0.05, 0.3)).assign(source=s))
    rows = unc.peak_rows({"case_id": "L1"}, nom, draws, pd.concat(shares), "right", "ext")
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
