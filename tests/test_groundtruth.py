"""Tests of the ground-truth generator (aclmoments.groundtruth).

The truth cases are simulated once per module (a few seconds each) from the tuned designs of
``data/groundtruth_cases.yaml``; the tuning search itself is not run here.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from aclmoments import conventions as cv
from aclmoments import groundtruth as gt
from aclmoments.bvh import read_bvh
from aclmoments.com import com_kinematics
from aclmoments.engines import load_pinocchio, pinocchio_body_joints
from aclmoments.grf import G_M_S2
from aclmoments.inverse_dynamics import pinocchio_inverse_dynamics
from aclmoments.io import read_table
from aclmoments.loads import SIDES, FootLoads
from aclmoments.pose import coordinate_columns, import_bvh, load_preset
from aclmoments.tables import paper_table1

PAPER_CASES = ("L1", "L2", "L3")


@pytest.fixture(scope="module")
def designs() -> dict[str, gt.GroundTruthDesign]:
    return gt.load_designs()


@pytest.fixture(scope="module")
def truths(designs) -> dict[str, gt.TruthResult]:
    return {name: gt.simulate_truth(design) for name, design in designs.items()}


@pytest.fixture(scope="module")
def pinocchio_model(truths, tmp_path_factory):
    """Pinocchio model of L1's truth body (from the same MJCF text, contact-free)."""
    truth = truths["L1"]
    path = tmp_path_factory.mktemp("model") / "model.xml"
    path.write_text(truth.model.mjcf_free)
    pm = load_pinocchio(path)
    return pm, pinocchio_body_joints(truth.model.mj_free, pm)


def _loads_where_loaded(truth: gt.TruthResult) -> FootLoads:
    """The recorded foot loads with every sample that carries force counted as contact."""
    loads = FootLoads.from_table(truth.table)
    contact = {s: np.linalg.norm(loads.force_N[s], axis=1) > 0.0 for s in SIDES}
    return FootLoads(loads.time_s, loads.force_N, loads.cop_m, loads.free_moment_Nm, contact)


# --------------------------------------------------------------------------------------------
# Designs and building blocks
# --------------------------------------------------------------------------------------------


def test_design_file_has_the_four_cases_with_the_papers_body_masses(designs):
    assert set(designs) == {"L1", "L2", "L3", "lab_cut"}
    paper = paper_table1()
    for case in PAPER_CASES:
        design = designs[case]
        assert design.targets["max_vertical_grf_N"] == paper.loc[case, "max_vertical_grf_N"]
        assert design.targets["knee_flexion_min_deg"] == paper.loc[case, "knee_flexion_min_deg"]
        assert design.targets["knee_flexion_max_deg"] == paper.loc[case, "knee_flexion_max_deg"]
    assert [designs[c].body_mass_kg for c in PAPER_CASES] == [91.0, 67.0, 76.0]
    assert 4.0 <= designs["lab_cut"].approach_speed_m_s <= 5.0
    assert all(d.flight_s >= 0.1 for d in designs.values())


def test_unknown_design_keys_are_refused(designs):
    data = designs["L1"].to_dict()
    data.pop("name")
    gt.design_from_dict("copy", data)  # a design's own fields round-trip
    with pytest.raises(ValueError, match="unknown keys"):
        gt.design_from_dict("bad", {**data, "knee_stiffnes": 1.0})


def test_profiles_are_smooth_steps_between_knots():
    """Knot values are met exactly, constant outside, monotone in between (no overshoot)."""
    t = np.linspace(-0.1, 0.3, 4001)
    y = np.rad2deg(gt.profile_values([[0.0, -7.0], [0.15, 8.0]], t))
    assert y[0] == pytest.approx(-7.0) and y[-1] == pytest.approx(8.0)
    assert np.all(np.diff(y) >= -1e-12)
    assert np.rad2deg(gt.profile_values([[0.0, -7.0], [0.15, 8.0]], np.array([0.075])))[0] == (
        pytest.approx(0.5)
    )
    assert_allclose(gt.profile_values(12.0, t), np.deg2rad(12.0))


def test_mass_mismatch_keeps_body_mass_and_bounds(designs):
    model = gt.truth_model(designs["L1"], mass_mismatch_percent=10.0, seed=3)
    masses = model.anthropometry["mass_kg"].to_numpy()
    assert masses.sum() == pytest.approx(91.0, rel=1e-12)
    factors = np.array(list(model.segment_mass_factors.values()))
    # Renormalisation can move a factor slightly beyond +-10 %.
    assert np.all(np.abs(factors - 1.0) < 0.12) and np.std(factors) > 0.01
    again = gt.truth_model(designs["L1"], mass_mismatch_percent=10.0, seed=3)
    assert_allclose(again.anthropometry["mass_kg"], masses, rtol=0, atol=0)


# --------------------------------------------------------------------------------------------
# Consistency of the truth
# --------------------------------------------------------------------------------------------


def test_total_contact_force_equals_mass_times_com_acceleration(truths, pinocchio_model):
    """F = M (a_com - g) with a_com = J qacc + Jdot v from the recorded exact state (Pinocchio),
    against the sum of MuJoCo's contact forces: equal to round-off (1e-6 of body weight)."""
    truth = truths["L1"]
    pm, body_joint = pinocchio_model
    com = com_kinematics(
        pm, truth.model.cmap, body_joint, truth.time_s, truth.q, truth.v, truth.qacc
    )
    acc = com[[f"com_{a}_m_s2" for a in "xyz"]].to_numpy()
    newton = truth.design.body_mass_kg * (acc - np.array([0.0, 0.0, -G_M_S2]))
    measured = truth.table[[f"grf_{a}_N" for a in "xyz"]].to_numpy()
    weight = truth.design.body_mass_kg * G_M_S2
    assert np.abs(measured[:, 2]).max() > 3.0 * weight  # there is a landing in it
    assert_allclose(newton, measured, atol=1e-6 * weight)


def test_inverse_dynamics_with_the_recorded_loads_gives_the_applied_torques(truths):
    """Pinocchio RNEA on the exact state with the force-plate loads (force at the COP plus
    free moment) returns every applied hinge torque, no force on the root translation and the
    assist on the root rotation: COP and free moment are the contacts' exact wrench."""
    truth = truths["L1"]
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "model.xml"
        path.write_text(truth.model.mjcf_free)
        pm = load_pinocchio(path)
    body_joint = pinocchio_body_joints(truth.model.mj_free, pm)
    tau = pinocchio_inverse_dynamics(
        pm, truth.model.cmap, body_joint, truth.q, truth.v, truth.qacc, _loads_where_loaded(truth)
    )
    scale = np.abs(truth.applied_Nm).max()
    assert_allclose(tau, truth.applied_Nm, atol=1e-7 * scale)
    for coord in gt.KNEE_ANKLE_COORDINATES:
        assert_allclose(truth.table[f"{coord}_Nm"], tau[:, cv.COORDINATES.index(coord)], atol=1e-4)


def test_replaying_the_applied_forces_reproduces_the_motion(truths):
    """Open loop from the same initial state with the recorded generalised forces (hinges and
    assist, 1 kHz, held over each step): the same motion (deterministic; 1e-9 rad)."""
    truth = truths["L2"]
    n = int(round((truth.ic_time_s + 0.08) / gt.CONTROL_STEP_S))
    q = gt.replay(truth, n)
    assert_allclose(q, truth.q[:n], atol=1e-9, rtol=0)


def test_truth_moments_are_the_applied_knee_and_ankle_torques(truths):
    truth = truths["L3"]
    for coord in gt.KNEE_ANKLE_COORDINATES:
        k = cv.COORDINATES.index(coord)
        assert_allclose(truth.table[f"{coord}_Nm"], truth.applied_Nm[:, k], rtol=0, atol=0)
    for c in gt.ASSIST_COORDINATES:
        column = f"assist_{c.removeprefix('pelvis_')}_Nm"
        assert_allclose(truth.table[column], truth.applied_Nm[:, cv.COORDINATES.index(c)])
    # The root translation is never actuated.
    assert np.all(truth.applied_Nm[:, :3] == 0.0)


def test_flight_before_contact_and_foot_loads_only_in_contact(truths):
    for truth in truths.values():
        side = truth.design.injured_side
        table = truth.table
        assert truth.ic_time_s >= 0.1
        before = table["time_s"] < truth.ic_time_s - 0.002
        assert np.all(table.loc[before, ["left_grf_z_N", "right_grf_z_N"]].to_numpy() == 0.0)
        other = "left" if side == "right" else "right"
        assert np.all(table[f"{other}_grf_z_N"] == 0.0)
        loaded = table[f"{side}_contact"].to_numpy()
        assert np.all(table.loc[loaded, f"{side}_grf_z_N"] > gt.CONTACT_THRESHOLD_N)
        # The COP lies on the ground under the sole.
        assert np.all(table[f"{side}_cop_z_m"] == 0.0)


# --------------------------------------------------------------------------------------------
# The cases meet their targets
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", PAPER_CASES)
def test_paper_cases_meet_table1(truths, case):
    """Peak vertical GRF within 10 % and the knee flexion range within 5 degrees of the
    paper's Table 1; braking AP force and the ML force's sign as in the paper."""
    paper = paper_table1().loc[case]
    s = truths[case].summary
    assert s["max_vertical_grf_N"] == pytest.approx(paper["max_vertical_grf_N"], rel=0.10)
    assert s["knee_flexion_min_deg"] == pytest.approx(paper["knee_flexion_min_deg"], abs=5.0)
    assert s["knee_flexion_max_deg"] == pytest.approx(paper["knee_flexion_max_deg"], abs=5.0)
    assert s["ap_grf_at_max_N"] < 0.0
    assert math.copysign(1.0, s["ml_grf_at_max_N"]) == math.copysign(1.0, paper["ml_grf_at_max_N"])
    # Valgus and rotation: near the paper's ranges (2 degrees of tracking slack).
    assert s["knee_valgus_min_deg"] >= paper["knee_valgus_min_deg"] - 2.0
    assert s["knee_valgus_max_deg"] <= paper["knee_valgus_max_deg"] + 2.0
    assert s["knee_int_rotation_min_deg"] >= paper["knee_int_rotation_min_deg"] - 2.0
    assert s["knee_int_rotation_max_deg"] <= paper["knee_int_rotation_max_deg"] + 2.0


def test_plant_and_cut_changes_direction(truths):
    s = truths["lab_cut"].summary
    assert 30.0 <= s["heading_change_deg"] <= 60.0
    assert s["ml_grf_at_max_N"] > 0.0 and s["ap_grf_at_max_N"] < 0.0
    assert 0.1 <= s["contact_duration_s"] <= 0.4


def test_balance_assist_is_small_once_the_foot_is_loaded(truths):
    """The assist moment is what the designed motion needs beyond the foot load. From 30 ms
    after IC on, wherever the designed leg force is at least half the body weight, its RMS
    stays below 3 % of body weight times 1 m in the landings (it is large only around IC and
    near take-off, where the leg force is too small to supply the designed motion's rate of
    angular momentum). The cut turns the pelvis by 35 degrees in 0.2 s; the yaw moment that
    needs is beyond the free moment the design allows the foot (2.5 cm times the leg force),
    so there the assist is larger: below 15 %."""
    for name, truth in truths.items():
        table = truth.table
        weight = truth.design.body_mass_kg * G_M_S2
        leg = np.linalg.norm(truth.reference.leg_force_N[: len(table)], axis=1)
        loaded = (table["time_s"].to_numpy() > truth.ic_time_s + 0.03) & (leg > 0.5 * weight)
        assist = table.loc[loaded, [f"assist_{a}_Nm" for a in ("rotation", "tilt", "list")]]
        rms = np.sqrt(np.mean(np.sum(assist.to_numpy() ** 2, axis=1)))
        assert rms < (0.15 if name == "lab_cut" else 0.03) * weight, name


def test_quick_prediction_is_close_to_the_simulation(designs, truths):
    """The pendulum estimate the tuning search uses agrees with the simulation of L1 (peak
    vertical force 5 %, knee flexion 2 degrees)."""
    truth = truths["L1"]
    quick = gt.predict_table1(designs["L1"], truth.model)
    s = truth.summary
    assert quick["max_vertical_grf_N"] == pytest.approx(s["max_vertical_grf_N"], rel=0.05)
    assert quick["knee_flexion_max_deg"] == pytest.approx(s["knee_flexion_max_deg"], abs=2.0)


# --------------------------------------------------------------------------------------------
# Raw inputs
# --------------------------------------------------------------------------------------------


def _imported(path: Path) -> pd.DataFrame:
    track = import_bvh(
        read_bvh(path), load_preset("aclmoments"), metres_per_unit=0.01, up_axis="+y"
    )
    return track.data


def _truth_at(truth: gt.TruthResult, times: np.ndarray) -> np.ndarray:
    from scipy.interpolate import CubicSpline

    return CubicSpline(truth.time_s, truth.q, axis=0)(times)


def test_noise_free_bvh_reimports_to_the_exact_coordinates(truths, designs, tmp_path):
    """Without noise and jitter the written BVH reads back (preset aclmoments, 0.01 m per
    unit, y up) to the truth at the frame times k / rate (6 decimals: 1e-6)."""
    clean = gt.NoiseModel("clean", 100.0)
    row = gt.write_case(tmp_path, designs["L1"], clean, truth=truths["L1"])
    data = _imported(Path(row["pose_file"]))
    times = data["time_s"].to_numpy()
    assert_allclose(times, np.arange(len(times)) / 100.0)
    assert_allclose(
        data[coordinate_columns()].to_numpy(), _truth_at(truths["L1"], times), atol=1e-6
    )


def test_lab_quality_bvh_reimports_within_the_noise(truths, designs, tmp_path):
    """Lab quality: 200 Hz, 0.5 deg and 2 mm noise. The re-imported coordinates differ from
    the truth by the noise: RMS within 15 % of it, no error beyond 5 standard deviations."""
    truth = truths["lab_cut"]
    row = gt.write_case(tmp_path, designs["lab_cut"], gt.LAB, seed=4, truth=truth)
    assert row["frame_rate_hz"] == 200.0 and row["case_id"] == "lab_cut_lab"
    data = _imported(Path(row["pose_file"]))
    times = data["time_s"].to_numpy()
    assert_allclose(np.diff(times), 0.005)
    diff = data[coordinate_columns()].to_numpy() - _truth_at(truth, times)
    angles = np.rad2deg(diff[:, 3:])
    trans = diff[:, :3]
    assert np.sqrt(np.mean(angles**2)) == pytest.approx(0.5, rel=0.15)
    assert np.abs(angles).max() < 5 * 0.5
    assert np.sqrt(np.mean(trans**2)) == pytest.approx(0.002, rel=0.15)
    assert np.abs(trans).max() < 5 * 0.002


def test_video_quality_has_offsets_jitter_and_is_seeded(truths):
    truth = truths["L2"]
    step, q = gt.degrade(truth, gt.VIDEO, seed=11)
    assert step == pytest.approx(1 / 50)
    nominal, sampled = gt.frame_times(truth, gt.VIDEO, seed=11)
    assert len(q) == len(nominal) and nominal[0] == 0.0
    jitter = sampled[1:-1] - nominal[1:-1]
    assert 0.002 < np.std(jitter) < 0.006 and np.abs(jitter).max() <= 3 * 0.004 + 1e-12
    diff = np.rad2deg(q[:, 3:] - _truth_at(truth, sampled)[:, 3:])
    offsets = diff.mean(axis=0)
    assert np.abs(offsets).max() <= 2.0 + 3 * 3.0 / np.sqrt(len(q))
    assert np.std(diff - offsets) == pytest.approx(3.0, rel=0.15)
    _, again = gt.degrade(truth, gt.VIDEO, seed=11)
    _, other = gt.degrade(truth, gt.VIDEO, seed=12)
    assert np.array_equal(q, again) and not np.allclose(q, other)


def test_write_case_writes_the_truth_table_and_the_cases_row(truths, designs, tmp_path):
    truth = truths["L3"]
    row = gt.write_case(tmp_path, designs["L3"], gt.VIDEO, seed=2, case_id="L3_video", truth=truth)
    expected = {
        "case_id",
        "pose_file",
        "format",
        "skeleton_preset",
        "metres_per_unit",
        "up_axis",
        "frame_rate_hz",
        "drop_first_frame",
        "body_mass_kg",
        "height_m",
        "sex",
        "injured_side",
        "ic_time_s",
        "source",
    }
    assert set(row) == expected
    assert row["format"] == "bvh" and row["skeleton_preset"] == "aclmoments"
    assert row["metres_per_unit"] == 0.01 and row["up_axis"] == "+y"
    assert row["body_mass_kg"] == 76.0 and row["source"].startswith("synthetic")
    assert row["ic_time_s"] == pytest.approx(truth.ic_time_s)
    table, meta = read_table(tmp_path / "truth.parquet")
    assert meta["stage"] == "groundtruth" and meta["case_id"] == "L3_video"
    assert meta["ic_time_s"] == pytest.approx(truth.ic_time_s)
    assert meta["units"]["right_knee_valgus_Nm"] == "N m"
    assert_allclose(table["time_s"], np.arange(len(table)) * 0.001, atol=1e-12)
    for column in (
        *[f"{c}_Nm" for c in gt.KNEE_ANKLE_COORDINATES],
        "assist_rotation_Nm",
        "assist_tilt_Nm",
        "assist_list_Nm",
        "pelvis_x_m",
        "right_knee_flexion_rad",
        "right_knee_flexion_rad_s",
        "right_knee_flexion_rad_s2",
        "grf_z_N",
    ):
        assert column in table
    loads = FootLoads.from_table(table)
    assert loads.contact["right"].any()
    ic = int(np.flatnonzero(table["right_contact"].to_numpy())[0])
    assert table["time_s"].iloc[ic] == pytest.approx(truth.ic_time_s, abs=0.006)


def test_simulation_is_deterministic(designs, truths):
    again = gt.simulate_truth(designs["L1"])
    assert np.array_equal(again.q, truths["L1"].q)
    assert again.summary == truths["L1"].summary


def test_left_injured_design_mirrors_the_right_one(designs, truths):
    """Lateral quantities are written for the injured side: the same design on the left
    side is the mirror image, with the same Table 1 summary (to 1e-6)."""
    from dataclasses import replace

    left = gt.simulate_truth(replace(designs["L1"], injured_side="left"))
    right = truths["L1"].summary
    for key, value in left.summary.items():
        assert value == pytest.approx(right[key], rel=1e-6, abs=1e-6), key
    assert np.all(left.table["right_grf_z_N"] == 0.0)
    assert_allclose(left.table["left_grf_y_N"], -truths["L1"].table["right_grf_y_N"], atol=1e-3)
