"""Measured loads: OpenSim external loads, C3D force platforms, the ExternalLoads writer and
the scores of an estimated GRF against a measured one, on known answers."""

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from aclmoments import conventions as cv
from aclmoments.formats.forceplate import (
    ForceDataError,
    centre_of_pressure,
    compare_reference_moments,
    load_table,
    moment_about_origin,
    prepare_measured_loads,
    read_c3d_force_plates,
    read_external_loads,
    read_external_loads_xml,
    score_grf,
    score_moments,
)
from aclmoments.formats.opensim_export import external_loads_xml, grf_table, storage_text
from aclmoments.formats.opensim_io import read_storage_file

REPO = Path(__file__).resolve().parents[1]
BMC = REPO / "data/raw/bmc_running"


def test_cop_and_free_moment_keep_the_wrench():
    rng = np.random.default_rng(1)
    n = 50
    force = rng.normal(0, 100, (n, 3))
    force[:, 2] = rng.uniform(100, 1500, n)
    point = np.column_stack([rng.normal(0, 0.5, (n, 2)), np.full(n, 0.02)])
    vertical = np.zeros((n, 3))
    vertical[:, 2] = rng.normal(0, 5, n)
    m0 = moment_about_origin(force, point, vertical)
    cop, free, on = centre_of_pressure(force, m0, 0.02, 20.0)
    assert on.all()
    assert_allclose(cop, point, atol=1e-12)
    assert_allclose(free, vertical[:, 2], atol=1e-9)
    # A horizontal torque moves the COP but the wrench is kept.
    torque = rng.normal(0, 10, (n, 3))
    m0 = moment_about_origin(force, point, torque)
    cop, free, _ = centre_of_pressure(force, m0, 0.0, 20.0)
    back = moment_about_origin(force, cop, np.column_stack([np.zeros((n, 2)), free]))
    assert_allclose(back, m0, atol=1e-9)
    assert_allclose(cop[:, 2], 0.0)


def test_shipped_external_loads_in_the_world_frame():
    loads, info = read_external_loads(BMC / "grf_setup.xml")
    _, raw = read_storage_file(BMC / "grf_run.mot")
    assert info["forces"]["right"] == {"body": "calcn_r", "side": "right"}
    assert info["sample_rate_hz"] == pytest.approx(300.0, rel=1e-5)
    on = loads["right_contact"].to_numpy()
    # OpenSim y up -> world z; OpenSim z (right) -> world -y.
    assert_allclose(loads["right_grf_z_N"][on], raw["R_ground_force_vy"][on])
    assert_allclose(loads["right_grf_y_N"][on], -raw["R_ground_force_vz"][on])
    assert_allclose(loads["right_cop_x_m"][on], raw["R_ground_force_px"][on], atol=1e-9)
    assert_allclose(loads["right_cop_y_m"][on], -raw["R_ground_force_pz"][on], atol=1e-9)
    assert_allclose(loads["right_free_moment_Nm"][on], raw["R_ground_torque_y"][on], atol=1e-9)
    assert loads["right_grf_z_N"].max() == pytest.approx(1751.2, abs=0.1)
    assert loads["left_grf_z_N"].max() == pytest.approx(1623.0, abs=0.1)
    t_on = loads["time_s"][on]
    assert t_on.min() == pytest.approx(0.0567, abs=1e-3) and t_on.max() == pytest.approx(
        0.2967, abs=1e-3
    )
    assert not (loads["right_contact"] & loads["left_contact"]).any()


def synthetic_loads(time_s):
    n = len(time_s)
    s = np.sin(np.pi * np.clip((time_s - 0.05) / 0.2, 0, 1))
    force = {
        "right": np.column_stack([120 * s, -40 * s, 1500 * s]),
        "left": np.zeros((n, 3)),
    }
    cop = np.column_stack([0.3 + 0.15 * time_s, 0.1 + 0 * time_s, 0 * time_s])
    torque = np.column_stack([0 * s, 0 * s, 4 * s])
    moment = {
        "right": moment_about_origin(force["right"], cop, torque),
        "left": np.zeros((n, 3)),
    }
    return load_table(time_s, force, moment, {"right": 0.0, "left": 0.0})


def test_external_loads_xml_round_trips_with_grf_mot(tmp_path):
    loads = synthetic_loads(np.arange(0, 0.3, 0.002))
    (tmp_path / "grf.mot").write_text(storage_text("grf", grf_table(loads), in_degrees=False))
    text = external_loads_xml("grf.mot", {"right": "calcn_r", "left": "calcn_l"})
    (tmp_path / "grf_external_loads.xml").write_text(text)
    root = ET.fromstring(text)
    forces = root.findall(".//ExternalForce")
    assert [f.findtext("applied_to_body") for f in forces] == ["calcn_r", "calcn_l"]
    assert forces[0].findtext("force_identifier") == "r_ground_force_v"
    assert root.findtext(".//datafile") == "grf.mot"
    spec = read_external_loads_xml(tmp_path / "grf_external_loads.xml")
    assert spec["forces"][1]["torque_identifier"] == "l_ground_torque_"
    back, _ = read_external_loads(tmp_path / "grf_external_loads.xml")
    cols = [c for c in loads.columns if c != "time_s"]
    assert_allclose(back[cols].to_numpy(float), loads[cols].to_numpy(float), atol=1e-6)


def test_external_loads_refuse_body_frames_and_unknown_feet(tmp_path):
    text = external_loads_xml("grf.mot").replace(
        "<point_expressed_in_body>ground", "<point_expressed_in_body>calcn_r", 1
    )
    (tmp_path / "x.xml").write_text(text)
    loads = synthetic_loads(np.arange(0, 0.1, 0.01))
    (tmp_path / "grf.mot").write_text(storage_text("grf", grf_table(loads), in_degrees=False))
    with pytest.raises(ForceDataError, match="expressed in ground"):
        read_external_loads(tmp_path / "x.xml")
    (tmp_path / "y.xml").write_text(external_loads_xml("grf.mot", {"right": "plate"}))
    with pytest.raises(ForceDataError, match="not a left or right foot"):
        read_external_loads(tmp_path / "y.xml")
    back, _ = read_external_loads(tmp_path / "y.xml", body_sides={"plate": "right"})
    assert back["right_grf_z_N"].max() > 0


# --------------------------------------------------------------------------------------------
# C3D
# --------------------------------------------------------------------------------------------


def write_c3d(path, plates, n_analog=60, rate=1000.0):
    """A C3D with type-2 platforms; each plate: corners (4, 3) mm in the lab, and the ground
    reaction on the foot: force (3,) N, COP (3,) m and free moment Tz (N m), constant after
    the first 10 samples. The channels hold the action on the plate in the plate's axes."""
    import ezc3d

    vec_i, vec_u = ezc3d.ezc3d.VecInt, ezc3d.ezc3d.VecUInt
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate / 10]
    c["parameters"]["POINT"]["LABELS"]["value"] = ["M1"]
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    points = np.zeros((4, 1, n_analog // 10))
    points[3] = 1.0
    c["data"]["points"] = points
    c["parameters"]["ANALOG"]["RATE"]["value"] = [rate]
    labels, units, analogs = [], [], []
    corners_all = []
    for k, plate in enumerate(plates, start=1):
        corners = np.asarray(plate["corners_mm"], float)
        x = corners[0] - corners[1]
        y = corners[0] - corners[3]
        z = np.cross(x, y)
        y = np.cross(z, x)
        r = np.column_stack([v / np.linalg.norm(v) for v in (x, y, z)])  # plate axes in lab
        centre = corners.mean(axis=0) / 1000.0
        action_f = -np.asarray(plate["force"], float)
        lever = np.asarray(plate["cop"], float) - centre
        action_m = np.cross(lever, action_f) - np.array([0.0, 0.0, plate["tz"]])
        raw = np.concatenate([r.T @ action_f, 1000.0 * (r.T @ action_m)])
        on = (np.arange(n_analog) >= 10).astype(float)
        analogs += [v * on for v in raw]
        labels += [f"{n}{k}" for n in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")]
        units += ["N"] * 3 + ["Nmm"] * 3
        corners_all.append(corners.T)
    c["parameters"]["ANALOG"]["LABELS"]["value"] = labels
    c["parameters"]["ANALOG"]["UNITS"]["value"] = units
    c["data"]["analogs"] = np.array(analogs)[None]
    c.add_parameter("FORCE_PLATFORM", "USED", len(plates))
    group = c["parameters"]

    def add_int(name, values, dims):
        p = ezc3d.ezc3d.Parameter(name)
        p.set(vec_i(values), vec_u(dims))
        group.add_parameter("FORCE_PLATFORM", p)

    add_int("TYPE", [2] * len(plates), [len(plates)])
    add_int("ZERO", [1, 0], [2])
    add_int("CHANNEL", list(range(1, 6 * len(plates) + 1)), [6, len(plates)])
    c.add_parameter("FORCE_PLATFORM", "CORNERS", np.stack(corners_all, axis=2))
    c.add_parameter("FORCE_PLATFORM", "ORIGIN", np.zeros((3, len(plates))))
    c.add_parameter("FORCE_PLATFORM", "CAL_MATRIX", np.zeros((6, 6, len(plates))))
    c.write(str(path))
    return path


PLATES = [
    {  # axes of the lab (z up)
        "corners_mm": [[600, 400, 0], [0, 400, 0], [0, 0, 0], [600, 0, 0]],
        "force": [100.0, -50.0, 700.0],
        "cop": [0.35, 0.18, 0.0],
        "tz": 3.0,
    },
    {  # z down, y reversed (a common mounting)
        "corners_mm": [[1200, 0, 0], [600, 0, 0], [600, 400, 0], [1200, 400, 0]],
        "force": [-80.0, 30.0, 650.0],
        "cop": [1.0, 0.25, 0.0],
        "tz": -2.0,
    },
]


def test_c3d_platforms_give_the_known_reaction_cop_and_free_moment(tmp_path):
    path = write_c3d(tmp_path / "trial.c3d", PLATES)
    loads, info = read_c3d_force_plates(path, foot_of_plate={1: "right", 2: "left"})
    assert info["sample_rate_hz"] == 1000.0
    assert info["plates"][1]["sign"] == -1.0  # the channels held the action on the plate
    on = loads["right_contact"].to_numpy()
    assert on.sum() == 50 and not on[:10].any()
    for side, plate in (("right", PLATES[0]), ("left", PLATES[1])):
        f = loads[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy()[on]
        c = loads[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy()[on]
        assert_allclose(f, np.tile(plate["force"], (on.sum(), 1)), atol=1e-6)
        assert_allclose(c, np.tile(plate["cop"], (on.sum(), 1)), atol=1e-9)
        assert_allclose(loads[f"{side}_free_moment_Nm"][on], plate["tz"], atol=1e-6)
    assert_allclose(loads["time_s"], np.arange(60) / 1000.0)


def test_c3d_plates_go_to_the_nearest_foot_and_a_lab_rotation_applies(tmp_path):
    path = write_c3d(tmp_path / "trial.c3d", PLATES)
    t = np.linspace(0, 0.1, 11)
    feet = {
        "left": (t, np.tile([0.95, 0.3, 0.08], (11, 1))),
        "right": (t, np.tile([0.4, 0.2, 0.08], (11, 1))),
    }
    loads, info = read_c3d_force_plates(path, foot_points=feet)
    assert info["plates"][1]["side"] == "right" and info["plates"][2]["side"] == "left"
    with pytest.raises(ForceDataError, match="say which foot"):
        read_c3d_force_plates(path)
    turn = cv.elementary_rotation("z", np.pi / 2)
    turned, _ = read_c3d_force_plates(
        path, foot_of_plate={1: "right", 2: "left"}, lab_to_world=turn
    )
    on = turned["right_contact"].to_numpy()
    f = turned[[f"right_grf_{a}_N" for a in "xyz"]].to_numpy()[on][0]
    assert_allclose(f, turn @ PLATES[0]["force"], atol=1e-6)


# --------------------------------------------------------------------------------------------
# Filtering, resampling, scores
# --------------------------------------------------------------------------------------------


def test_prepare_resamples_and_filters_without_moving_a_steady_cop():
    t = np.arange(0, 0.4, 1 / 300)
    loads = synthetic_loads(t)
    fine = np.arange(-0.05, 0.45, 0.001)
    out = prepare_measured_loads(loads, fine, cutoff_hz=None)
    inside = (fine > 0.1) & (fine < 0.2)
    assert_allclose(out["right_cop_y_m"][inside], 0.1, atol=1e-9)
    assert_allclose(
        out["right_grf_z_N"][inside], np.interp(fine[inside], t, loads["right_grf_z_N"]), atol=1e-9
    )
    assert not out["right_contact"][fine < 0].any()
    smooth = prepare_measured_loads(loads, fine, cutoff_hz=20.0)
    assert_allclose(smooth["right_cop_y_m"][inside], 0.1, atol=1e-6)
    peak = loads["right_grf_z_N"].max()
    assert smooth["right_grf_z_N"].max() == pytest.approx(peak, rel=0.02)


def test_scores_recover_known_errors():
    t = np.arange(0, 0.4, 0.001)
    measured = synthetic_loads(t)
    estimated = measured.copy()
    mass = 70.0
    bw = mass * 9.81
    on = measured["right_contact"].to_numpy()
    estimated["right_grf_z_N"] *= 1.1
    estimated.loc[on, "right_grf_x_N"] += 0.05 * bw
    estimated.loc[on, "right_cop_y_m"] += 0.02
    score = score_grf(estimated, measured, body_mass_kg=mass, side="right")
    assert score["peak_vertical_error_percent"] == pytest.approx(10.0)
    fz = measured["right_grf_z_N"].to_numpy()[on]
    assert score["vertical_rms_error_percent_bw"] == pytest.approx(
        100 * 0.1 * np.sqrt(np.mean(fz**2)) / bw
    )
    assert score["horizontal_rms_error_percent_bw"] == pytest.approx(5.0)
    assert score["cop_rms_error_mm"] == pytest.approx(20.0)
    assert score["cop_mean_error_mm"] == pytest.approx(20.0)


def test_moment_scores_in_percent_body_weight_times_height():
    t = np.arange(0, 0.2, 0.001)
    cols = [
        f"right_{j}_{a}_Nm"
        for j, axes in (
            ("knee", ("flexion", "valgus", "int_rotation")),
            ("ankle", ("dorsiflexion", "inversion", "int_rotation")),
        )
        for a in axes
    ]
    rng = np.random.default_rng(0)
    measured = pd.DataFrame({"time_s": t, **{c: rng.normal(0, 50, len(t)) for c in cols}})
    estimated = measured.copy()
    mass, height = 70.0, 1.8
    estimated["right_knee_valgus_Nm"] += 0.01 * mass * 9.81 * height
    score = score_moments(estimated, measured, body_mass_kg=mass, height_m=height, side="right")
    assert score["knee_valgus_rms_percent_bw_height"] == pytest.approx(1.0)
    assert score["knee_flexion_rms_percent_bw_height"] == 0.0
    # Against an OpenSim result with the opposite sign convention: no difference.
    reference = pd.DataFrame({"time": t, "knee_angle_r_moment": -measured["right_knee_flexion_Nm"]})
    diff = compare_reference_moments(
        measured,
        reference,
        {"right_knee_flexion": {"coordinate": "knee_angle_r", "sign": -1.0}},
        body_mass_kg=mass,
        height_m=height,
    )
    assert diff["right_knee_flexion"]["rms_difference_Nm"] == pytest.approx(0.0, abs=1e-9)
    assert diff["right_knee_flexion"]["samples"] == len(t)


def test_raw_peaks_keep_the_impact_that_the_bandwidth_match_removes():
    """A 12 ms impact of 3 BW early in a 2 BW stance, at a plate rate of 1000 Hz: the raw peak
    and its time are the impact's, the stance start the first sample above the threshold;
    the force low-passed at 10 Hz (the kinematics' bandwidth) peaks far lower."""
    from aclmoments.formats.forceplate import prepare_measured_loads, raw_peaks

    bw = 700.0
    t = np.arange(0.0, 0.6, 0.001)
    fz = np.where((t >= 0.1) & (t < 0.4), 2.0 * bw * np.sin(np.pi * (t - 0.1) / 0.3), 0.0)
    impact = np.exp(-0.5 * ((t - 0.115) / 0.003) ** 2) * 3.0 * bw
    fz = np.where(fz > 0, fz + impact, 0.0)
    zeros = np.zeros_like(t)
    table = pd.DataFrame({"time_s": t})
    for side, f in (("right", fz), ("left", zeros)):
        table[f"{side}_grf_x_N"], table[f"{side}_grf_y_N"], table[f"{side}_grf_z_N"] = (
            zeros, zeros, f,
        )  # fmt: skip
        for ax in "xyz":
            table[f"{side}_cop_{ax}_m"] = zeros
        table[f"{side}_free_moment_Nm"] = zeros
        table[f"{side}_contact"] = f > 20.0
    peaks = raw_peaks(table, 0.0, 0.6, 20.0)
    right = peaks["right"]
    assert right["peak_time_s"] == pytest.approx(0.115, abs=0.002)
    assert right["peak_vertical_N"] > 3.0 * bw
    assert right["stance_start_s"] == pytest.approx(0.102, abs=1e-9)  # first sample > 20 N
    assert right["rate_hz"] == pytest.approx(1000.0)
    assert peaks["left"]["peak_vertical_N"] is None
    # Outside the span asked for, nothing is found.
    assert raw_peaks(table, 0.45, 0.6, 20.0)["right"]["peak_vertical_N"] is None
    matched = prepare_measured_loads(table, t, cutoff_hz=10.0, order=2, threshold_N=20.0)
    assert matched["right_grf_z_N"].max() < 0.75 * right["peak_vertical_N"]
