"""BVH reader and import: known rotations give known clinical angles on both sides."""

import numpy as np
import pytest
from bvh_factory import euler_for_order, make_bvh
from numpy.testing import assert_allclose

from aclmoments import conventions as cv
from aclmoments.formats.bvh import BvhFormatError, forward_kinematics, parse_bvh
from aclmoments.formats.pose import PoseImportError, file_to_model_axes, import_bvh, load_preset

POSER = load_preset("poser")
CM = 0.01


def imported(frames, order="ZXY", **kw):
    motion = parse_bvh(make_bvh(frames, order=order, **kw), source="test.bvh")
    return import_bvh(motion, POSER, metres_per_unit=CM, up_axis="+y")


def deg(track, coord):
    return np.rad2deg(track.data[f"{coord}_rad"].to_numpy())


def not_shoulder(columns):
    return [c for c in columns if c.endswith("_rad") and "shoulder" not in c]


def test_rest_pose_is_zero_and_lengths_are_read():
    track = imported([{}, {}, {}, {}])
    assert_allclose(track.data[not_shoulder(track.data.columns)].to_numpy(), 0.0, atol=1e-12)
    # T-pose arms: abducted by 90 degrees.
    assert_allclose(deg(track, "left_shoulder_adduction"), -90.0, atol=1e-9)
    assert_allclose(deg(track, "right_shoulder_adduction"), -90.0, atol=1e-9)
    lengths = track.skeleton["segment_lengths_m"]
    assert lengths["left_thigh"] == pytest.approx(0.43)
    assert lengths["right_shank"] == pytest.approx(0.42)
    assert lengths["left_upper_arm"] == pytest.approx(0.29)
    # The hip centres lie at +-9 cm (left +y) and 5 cm below the hip joint of the file.
    hip = track.skeleton["joint_centres"]["left_hip"]["position_m"]
    assert_allclose(hip, [0.0, 0.09, 0.0], atol=1e-12)  # pelvis origin: mid-hip
    assert track.data["pelvis_z_m"].iloc[0] == pytest.approx(0.90)


# (joint in the file, channel, value in degrees) -> expected model coordinate and value.
# File axes: x = left, y = up, z = forward. Model: x forward, y left, z up.
KNOWN = [
    ("lShin", "Xrotation", 30.0, "left_knee_flexion", 30.0),
    ("rShin", "Xrotation", 30.0, "right_knee_flexion", 30.0),
    ("lShin", "Zrotation", 10.0, "left_knee_valgus", 10.0),
    ("rShin", "Zrotation", 10.0, "right_knee_valgus", -10.0),
    ("lShin", "Yrotation", -15.0, "left_knee_int_rotation", 15.0),
    ("rShin", "Yrotation", 15.0, "right_knee_int_rotation", 15.0),
    ("lThigh", "Xrotation", -40.0, "left_hip_flexion", 40.0),
    ("rThigh", "Zrotation", 12.0, "right_hip_adduction", 12.0),
    ("lThigh", "Zrotation", 12.0, "left_hip_adduction", -12.0),
    ("lFoot", "Xrotation", -15.0, "left_ankle_dorsiflexion", 15.0),
    ("rFoot", "Zrotation", 12.0, "right_ankle_inversion", 12.0),
    ("lFoot", "Zrotation", -12.0, "left_ankle_inversion", 12.0),
    ("rFoot", "Yrotation", 8.0, "right_ankle_int_rotation", 8.0),
    ("abdomen", "Xrotation", 20.0, "lumbar_flexion", 20.0),
    ("hip", "Yrotation", 30.0, "pelvis_rotation", 30.0),
]


@pytest.mark.parametrize("joint, channel, value, coord, expected", KNOWN)
def test_single_rotation_gives_known_clinical_angle(joint, channel, value, coord, expected):
    track = imported([{joint: {channel: value}}] * 4)
    assert_allclose(deg(track, coord), expected, atol=1e-9)
    others = [c for c in not_shoulder(track.data.columns) if c != f"{coord}_rad"]
    assert_allclose(track.data[others].to_numpy(), 0.0, atol=1e-9)


def test_knee_flexion_moves_the_ankle_back_and_valgus_moves_it_out():
    """The signs are checked against the geometry of the file, not the axis table."""
    text = make_bvh([{"lShin": {"Xrotation": 30.0, "Zrotation": 10.0}}])
    motion = parse_bvh(text)
    pos, _ = forward_kinematics(motion)
    a = file_to_model_axes("+y", "+z")
    knee, ankle = (a @ pos[0, motion.index(n)] for n in ("lShin", "lFoot"))
    assert ankle[0] < knee[0]  # flexed: the ankle is behind the knee
    assert ankle[1] > knee[1]  # valgus of the left knee: the ankle is lateral (+y)


@pytest.mark.parametrize("order", ["ZXY", "ZYX", "XYZ", "YZX"])
@pytest.mark.parametrize("side", ["left", "right"])
def test_random_knee_and_ankle_angles_round_trip_through_bvh(order, side):
    # Any channel order: the relative rotation of known Cardan angles, written as that order's
    # Euler angles with 8 decimals, must come back to 1e-6 deg.
    rng = np.random.default_rng(7)
    a = file_to_model_axes("+y", "+z")
    truth = {}
    frames = []
    for _ in range(5):
        frame = {}
        for joint, name in (("knee", "Shin"), ("ankle", "Foot"), ("hip", "Thigh")):
            angles = np.deg2rad(rng.uniform([-30, -25, -40], [120, 25, 40]))
            rel_model = cv.joint_rotation(f"{side}_{joint}", angles)
            frame[side[0] + name] = euler_for_order(a.T @ rel_model @ a, order)
            truth.setdefault(joint, []).append(np.rad2deg(angles))
        frames.append(frame)
    track = imported(frames, order=order)
    for joint, values in truth.items():
        got = np.stack([deg(track, c) for c, _ in cv.JOINT_HINGES[f"{side}_{joint}"]], axis=1)
        assert_allclose(got, np.array(values), atol=1e-6)


def test_crlf_tabs_and_spaces_are_tolerated():
    frames = [{"lShin": {"Xrotation": 30.0}}] * 3
    plain = parse_bvh(make_bvh(frames))
    messy = parse_bvh(make_bvh(frames, newline="\r\n", indent=" \t  "))
    assert plain.joint_names == messy.joint_names
    assert_allclose(plain.frames, messy.frames)
    assert plain.frame_time_s == pytest.approx(0.01)


def test_wrong_channel_count_names_the_line():
    lines = make_bvh([{}, {}]).splitlines()
    lines[-1] = lines[-1] + " 0.0"
    with pytest.raises(BvhFormatError, match=rf"line {len(lines)}: motion frame 1 has"):
        parse_bvh("\n".join(lines), source="bad.bvh")


def test_frame_count_mismatch_and_bad_hierarchy():
    text = make_bvh([{}, {}]).replace("Frames: 2", "Frames: 3")
    with pytest.raises(BvhFormatError, match="Frames: 3 but 2"):
        parse_bvh(text)
    text = make_bvh([{}]).replace("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zr", 1)
    with pytest.raises(BvhFormatError, match=r"line \d+"):
        parse_bvh(text)
    with pytest.raises(BvhFormatError, match="no MOTION"):
        parse_bvh("HIERARCHY\nROOT a\n{\n}\n")


def test_drop_first_frame_and_rate_override():
    motion = parse_bvh(make_bvh([{}] * 6, frame_time=0.04))
    track = import_bvh(
        motion, POSER, metres_per_unit=CM, up_axis="+y", frame_rate_hz=50.0, drop_first_frame=True
    )
    assert_allclose(track.data["time_s"], np.arange(1, 6) * 0.02)


def test_wrong_up_axis_is_refused():
    motion = parse_bvh(make_bvh([{}] * 4))
    with pytest.raises(PoseImportError, match="up axis"):
        import_bvh(motion, POSER, metres_per_unit=CM, up_axis="+z")


def test_preset_must_match_the_file():
    motion = parse_bvh(make_bvh([{}] * 4))
    with pytest.raises(PoseImportError, match="LowerBack.*is the skeleton preset right"):
        import_bvh(motion, load_preset("cmu"), metres_per_unit=CM, up_axis="+y")
    with pytest.raises(PoseImportError, match="unknown skeleton preset"):
        load_preset("no_such_preset")


def test_folded_collar_rotation_is_reported():
    track = imported([{"lCollar": {"Zrotation": 20.0}}] * 4)
    # The shoulder centre is 14 cm from the collar joint: a 20 deg turn moves it 4.9 cm.
    assert track.quality["fold_displacement_m"]["left_shoulder"] == pytest.approx(
        2 * 0.14 * np.sin(np.deg2rad(10)), rel=1e-6
    )
    assert track.quality["fold_displacement_m"]["right_shoulder"] < 1e-12


def test_written_bvh_reads_back_to_the_same_coordinates_and_geometry():
    """bvh_export writes a skeleton from the model geometry; the aclmoments preset reads it
    back. Six decimals in cm and degrees: the round trip holds to 1e-7 rad and 1e-7 m."""
    from aclmoments.formats.bvh_export import bvh_text
    from aclmoments.formats.pose import coordinate_columns
    from aclmoments.physics import bodymodel

    geometry = bodymodel.geometry_from_height(1.80, "female")
    rng = np.random.default_rng(3)
    q = rng.uniform(-0.7, 0.7, (6, len(cv.COORDINATES)))
    q[:, :3] = [0.3, -0.2, 0.97]
    track = import_bvh(
        parse_bvh(bvh_text(0.02, q, geometry)),
        load_preset("aclmoments"),
        metres_per_unit=0.01,
        up_axis="+y",
    )
    assert_allclose(track.data[coordinate_columns()].to_numpy(), q, atol=1e-7)
    assert_allclose(track.data["time_s"], np.arange(6) * 0.02)
    back = bodymodel.geometry_from_skeleton(track.skeleton, 1.80)
    for joint in cv.JOINTS:
        assert_allclose(back.joint_centres[joint], geometry.joint_centres[joint], atol=1e-7)


def test_angle_csv_reads_degrees_or_radians_and_names_missing_columns(tmp_path):
    from aclmoments.formats.pose import coordinate_columns, read_angle_csv

    track = imported([{"lShin": {"Xrotation": float(k)}} for k in range(6)])
    table = track.data.copy()
    table["left_knee_flexion_deg"] = np.rad2deg(table.pop("left_knee_flexion_rad"))
    path = tmp_path / "angles.csv"
    table.to_csv(path, index=False)
    back = read_angle_csv(path)
    assert_allclose(back.data[coordinate_columns()], track.data[coordinate_columns()], atol=1e-12)
    assert back.skeleton == {}
    table.drop(columns=["right_ankle_inversion_rad"]).to_csv(path, index=False)
    with pytest.raises(PoseImportError, match="right_ankle_inversion_rad"):
        read_angle_csv(path)
    table.iloc[[0, 1, 3, 4]].to_csv(path, index=False)
    with pytest.raises(PoseImportError, match="not uniformly spaced"):
        read_angle_csv(path)
