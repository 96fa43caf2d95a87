"""OpenSim import: model + IK motion -> pose track, checked against the motion's coordinates."""

import logging
from pathlib import Path

import numpy as np
import pytest
import yaml
from numpy.testing import assert_allclose

from aclmoments import conventions as cv
from aclmoments.formats.opensim_io import (
    body_mass_kg,
    import_opensim,
    load_body_map,
    read_storage_file,
)
from aclmoments.formats.pose import PoseImportError, coordinate_columns

REPO = Path(__file__).resolve().parents[1]
BMC = REPO / "data/raw/bmc_running"
RAJAGOPAL = BMC / "Rajagopal2015_scaled.osim"
LAI = REPO / "tests/data/opencap/LaiUhlrich2022.osim"


@pytest.fixture(scope="module")
def running():
    return import_opensim(RAJAGOPAL, BMC / "ik_output_run.mot")


def write_motion(path, model_coordinates, rows, in_degrees=True):
    """A .mot with the given coordinates (others zero) for each row dict."""
    names = list(model_coordinates)
    lines = ["Coordinates", "version=1", f"nRows={len(rows)}", f"nColumns={len(names) + 1}"]
    lines += [f"inDegrees={'yes' if in_degrees else 'no'}", "endheader"]
    lines.append("\t".join(["time", *names]))
    for k, row in enumerate(rows):
        lines.append("\t".join([f"{k * 0.01:.6f}", *(f"{row.get(n, 0.0):.10f}" for n in names)]))
    path.write_text("\n".join(lines) + "\n")
    return path


def coordinates_of(model_path):
    _, table = read_storage_file(
        BMC / "ik_output_run.mot"
        if model_path == RAJAGOPAL
        else LAI.with_name("walking1_videoAndMocap.mot")
    )
    return [c for c in table.columns if c != "time"]


def test_storage_reader_takes_old_and_new_headers():
    header, grf = read_storage_file(BMC / "grf_run.mot")
    assert header["datarows"] == "246" and grf.shape == (246, 19)
    assert grf.columns[1] == "R_ground_force_vx"
    header, ik = read_storage_file(BMC / "ik_output_run.mot")
    assert header["indegrees"] == "yes" and ik.shape == (122, 40)


def test_running_trial_knee_hip_and_lumbar_reappear_with_the_project_signs(running):
    _, ik = read_storage_file(BMC / "ik_output_run.mot")
    data = running.data
    assert list(data.columns) == ["time_s", *coordinate_columns()]
    assert_allclose(data["time_s"], ik["time"], atol=1e-7)  # the file rounds to 1e-8 s
    deg = {c: np.rad2deg(data[f"{c}_rad"].to_numpy()) for c in cv.ANGLE_COORDINATES}
    # Hip: OpenSim's CustomJoint has the same flexion-adduction-rotation Cardan sequence.
    for side, s in (("right", "r"), ("left", "l")):
        assert_allclose(deg[f"{side}_hip_flexion"], ik[f"hip_flexion_{s}"], atol=1e-9)
        assert_allclose(deg[f"{side}_hip_adduction"], ik[f"hip_adduction_{s}"], atol=1e-9)
        assert_allclose(deg[f"{side}_hip_int_rotation"], ik[f"hip_rotation_{s}"], atol=1e-9)
        # The walker knee turns about an axis slightly oblique to the femur's: within 1 deg.
        assert_allclose(deg[f"{side}_knee_flexion"], ik[f"knee_angle_{s}"], atol=1.0)
        assert_allclose(deg[f"{side}_knee_valgus"], 0.0, atol=0.0)
        assert_allclose(deg[f"{side}_knee_int_rotation"], 0.0, atol=0.0)
        assert_allclose(deg[f"{side}_ankle_dorsiflexion"], ik[f"ankle_angle_{s}"], atol=1.0)
    # OpenSim's lumbar extension is the project's lumbar flexion with the opposite sign.
    assert_allclose(deg["lumbar_flexion"], -ik["lumbar_extension"], atol=1e-9)
    # One torso: thoracic and neck are rigid.
    for joint in ("thoracic", "neck"):
        for name, _ in cv.JOINT_HINGES[joint]:
            assert np.all(deg[name] == 0.0)


def test_running_trial_metadata(running):
    q = running.quality
    assert q["model_mass_kg"] == pytest.approx(70.0)
    assert q["body_map"] == "opensim_fullbody"
    assert set(q["one_dof_knees"]) == {"left_knee", "right_knee"}
    assert q["one_dof_knees"]["right_knee"]["coordinate"] == "knee_angle_r"
    assert q["rigid_segments"] == {"upper_trunk": "torso", "head": "torso"}
    assert {"head_vertex", "right_toe_tip", "left_hand_tip"} <= set(q["estimated_landmarks"])
    assert q["opensim_coordinates"]["right_knee_flexion"] == pytest.approx(
        {"coordinate": "knee_angle_r", "sign": 1.0, "max_abs_difference_deg": 0.61}, abs=0.05
    )
    # The walker knee slides its centre by a few millimetres over the trial.
    assert 0.001 < q["fold_displacement_m"]["right_knee"] < 0.02
    assert q["fold_displacement_m"]["right_hip"] < 1e-9
    assert body_mass_kg(None, q) == pytest.approx(70.0)
    assert body_mass_kg(72.5, q) == 72.5


def test_segment_lengths_are_the_models_joint_centre_distances(running):
    import opensim

    model = opensim.Model(str(RAJAGOPAL))
    state = model.initSystem()
    for coord in model.getCoordinateSet():
        coord.setValue(state, 0.0, False)
    model.realizePosition(state)

    def centre(joint):
        v = model.getJointSet().get(joint).getChildFrame().getPositionInGround(state)
        return np.array([v.get(0), v.get(1), v.get(2)])

    lengths = running.skeleton["segment_lengths_m"]
    thigh = np.linalg.norm(centre("hip_r") - centre("walker_knee_r"))
    shank = np.linalg.norm(centre("walker_knee_r") - centre("ankle_r"))
    assert lengths["right_thigh"] == pytest.approx(thigh, abs=1e-12)
    assert lengths["right_shank"] == pytest.approx(shank, abs=1e-12)
    assert 0.3 < thigh < 0.5 and 0.3 < shank < 0.5
    # Pelvis origin at the mid-hip point: the hip centres lie at +-y in the pelvis frame.
    hip = running.skeleton["joint_centres"]["left_hip"]["position_m"]
    assert hip[1] > 0.05 and abs(hip[0]) < 1e-12 and abs(hip[2]) < 1e-12


@pytest.mark.parametrize("model_path", [RAJAGOPAL, LAI], ids=["rajagopal", "laiuhlrich"])
def test_default_pose_gives_zero_angles_and_known_rotations_known_angles(model_path, tmp_path):
    names = coordinates_of(model_path)
    rows = [
        {},
        {"hip_flexion_r": 30.0},
        {"hip_adduction_l": 10.0},
        {"knee_angle_l": 45.0, "knee_angle_l_beta": 45.0},
        {"lumbar_extension": 20.0},
        {"pelvis_tz": 0.5, "pelvis_ty": 0.9},
    ]
    track = import_opensim(model_path, write_motion(tmp_path / "m.mot", names, rows))
    deg = track.data[[c for c in coordinate_columns() if c.endswith("_rad")]].apply(np.rad2deg)
    assert_allclose(deg.iloc[0].to_numpy(), 0.0, atol=1e-9)
    assert deg["right_hip_flexion_rad"].iloc[1] == pytest.approx(30.0, abs=1e-9)
    assert deg["left_hip_adduction_rad"].iloc[2] == pytest.approx(10.0, abs=1e-9)
    assert deg["left_knee_flexion_rad"].iloc[3] == pytest.approx(45.0, abs=1.5)
    assert deg["lumbar_flexion_rad"].iloc[4] == pytest.approx(-20.0, abs=1e-9)
    for row, moved in (
        (1, "right_hip_flexion_rad"),
        (2, "left_hip_adduction_rad"),
        (4, "lumbar_flexion_rad"),
    ):
        others = deg.drop(columns=moved).iloc[row].to_numpy()
        assert_allclose(others, 0.0, atol=1e-9)
    # OpenSim's +z (right) is the world's -y; its +y (up) the world's +z.
    shift = track.data[["pelvis_x_m", "pelvis_y_m", "pelvis_z_m"]].to_numpy()
    assert_allclose(shift[5] - shift[0], [0.0, -0.5, 0.9], atol=1e-9)
    # Radians give the same.
    rad_rows = [{k: (np.deg2rad(v) if "_t" not in k else v) for k, v in r.items()} for r in rows]
    back = import_opensim(
        model_path, write_motion(tmp_path / "r.mot", names, rad_rows, in_degrees=False)
    )
    assert_allclose(back.data.to_numpy(), track.data.to_numpy(), atol=1e-9)


def test_opencap_motion_reads_with_the_laiuhlrich_model():
    track = import_opensim(LAI, LAI.with_name("walking1_videoAndMocap.mot"))
    _, ik = read_storage_file(LAI.with_name("walking1_videoAndMocap.mot"))
    assert len(track.data) == 158
    assert track.quality["frame_time_s"] == pytest.approx(0.01)
    assert track.quality["model_mass_kg"] == pytest.approx(75.337)
    assert_allclose(np.rad2deg(track.data["right_knee_flexion_rad"]), ik["knee_angle_r"], atol=1.0)
    # LaiUhlrich's subtalar joint is free: the ankle has two OpenSim coordinates.
    assert track.quality["opensim_dof"]["right_ankle"] == ["subtalar_angle_r", "ankle_angle_r"]


def test_user_map_without_arms_reports_them_absent(tmp_path, caplog):
    raw = yaml.safe_load((REPO / "src/aclmoments/data/opensim_fullbody.yaml").read_text())
    for seg in ("upper_arm", "forearm", "hand"):
        raw["segments"][f"{{side}}_{seg}"] = None
    for joint in ("shoulder", "elbow", "wrist"):
        del raw["joint_centres"][f"{{side}}_{joint}"]
    raw["name"] = "no_arms"
    path = tmp_path / "no_arms.yaml"
    path.write_text(yaml.safe_dump(raw))
    with caplog.at_level(logging.WARNING):
        track = import_opensim(RAJAGOPAL, BMC / "ik_output_run.mot", body_map=path, height_m=1.7)
    q = track.quality
    assert q["body_map"] == "no_arms"
    assert "left_upper_arm" in q["absent_segments"] and "has no bodies for" in caplog.text
    assert np.all(track.data["right_shoulder_flexion_rad"] == 0.0)
    elbow = track.skeleton["joint_centres"]["left_elbow"]["position_m"]
    assert elbow[2] == pytest.approx(-1.7 * 281.7 / 1741.0)  # de Leva upper arm, hanging
    assert track.skeleton["joint_centres"]["left_elbow"]["estimated"] is True


def test_bad_map_and_missing_header_are_named(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("segments: {pelvis: pelvis}\n")
    with pytest.raises(PoseImportError, match="must name every model segment"):
        load_body_map(path)
    mot = tmp_path / "m.mot"
    mot.write_text("Coordinates\nendheader\ntime\tknee_angle_r\n0\t1\n0.01\t2\n")
    with pytest.raises(PoseImportError, match="inDegrees"):
        import_opensim(RAJAGOPAL, mot)
