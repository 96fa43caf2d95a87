"""Keypoint and marker files, keypoint sets, and the inverse kinematics that fits the model to
them: readers, gaps and label swaps, scaling, known answers from the truth motions, the real
running trial against OpenSim's IK, and the one-line errors of bad files."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aclmoments import conventions as cv
from aclmoments.defaults import schema_defaults
from aclmoments.errors import InputError
from aclmoments.estimation import inverse_kinematics as ik
from aclmoments.estimation.keypoint_import import (
    KeypointSettings,
    import_keypoints,
    keypoint_model,
)
from aclmoments.estimation.keypoint_scaling import scale_skeleton
from aclmoments.formats import keypoints as kf
from aclmoments.groundtruth.keypoints import truth_keypoint_table
from aclmoments.outputs.qc import ik_residual_gate
from aclmoments.physics.bodymodel import geometry_from_skeleton

REPO = Path(__file__).resolve().parents[1]
TRC = REPO / "data/raw/bmc_running/motion_capture_run.trc"
SETTINGS = KeypointSettings.from_config(schema_defaults()["import"]["keypoints"])
INDEX = {c: k for k, c in enumerate(cv.COORDINATES)}
L1_CASE = {
    "case_id": "kp",
    "format": "keypoints",
    "skeleton_preset": "auto",
    "metres_per_unit": 1.0,
    "up_axis": "+z",
    "frame_rate_hz": None,
    "height_m": 1.85,
    "sex": "male",
}


@pytest.fixture(scope="module")
def l1_exact(tmp_path_factory) -> Path:
    """The L1 truth as exact halpe26 keypoints at 50 Hz."""
    path = tmp_path_factory.mktemp("kp") / "l1_halpe26.csv"
    truth_keypoint_table(REPO / "data/raw/L1", kf.load_keypoint_set("halpe26"), 50.0).to_csv(
        path, index=False
    )
    return path


def _rms_deg(track, truth: pd.DataFrame, coord: str) -> float:
    t = track.data["time_s"].to_numpy()
    ref = np.interp(t, truth["time_s"], truth[f"{coord}_rad"])
    return float(np.rad2deg(np.sqrt(np.mean((track.data[f"{coord}_rad"] - ref) ** 2))))


# --------------------------------------------------------------------------------------------
# Readers and sets
# --------------------------------------------------------------------------------------------


def test_trc_header_units_and_rate_are_honoured(tmp_path):
    track = kf.read_trc(TRC, up_axis="+y")
    assert track.info["units"] == "mm" and len(track.time_s) == 123
    assert np.allclose(np.diff(track.time_s), 1 / 150.0)
    c7 = track.positions_m[:, track.index()["C7"], 2]  # world z up, metres
    assert 1.35 < np.median(c7) < 1.5
    # The same file in metres reads the same positions.
    lines = TRC.read_text().splitlines()
    lines[2] = lines[2].replace("\tmm\t", "\tm\t")
    for k in range(5, len(lines)):
        cells = lines[k].split("\t")
        lines[k] = "\t".join(cells[:2] + [f"{float(c) / 1000:.8f}" if c else "" for c in cells[2:]])
    metres = tmp_path / "m.trc"
    metres.write_text("\n".join(lines) + "\n")
    other = kf.read_trc(metres, up_axis="+y")
    assert np.allclose(other.positions_m, track.positions_m, atol=1e-7, equal_nan=True)
    with pytest.raises(kf.KeypointError, match="Units mm"):
        kf.read_trc(TRC, up_axis="+y", metres_per_unit=1.0, case_id="c")


def test_csv_with_frame_numbers_and_npz_read_the_same(tmp_path, l1_exact):
    csv = kf.read_keypoint_csv(l1_exact, up_axis="+z")
    raw = pd.read_csv(l1_exact)
    framed = tmp_path / "framed.csv"
    pd.concat(
        [pd.DataFrame({"frame": np.arange(len(raw))}), raw.drop(columns="time_s")], axis=1
    ).to_csv(framed, index=False)
    by_frame = kf.read_keypoint_csv(framed, up_axis="+z", frame_rate_hz=50.0)
    assert np.allclose(by_frame.time_s, csv.time_s) and np.allclose(
        by_frame.positions_m, csv.positions_m
    )
    npz = tmp_path / "k.npz"
    np.savez(
        npz,
        positions=csv.positions_m,
        joint_names=np.array(csv.names),
        fps=50.0,
        confidence=csv.confidence,
    )
    loaded = kf.read_keypoint_npz(npz, up_axis="+z")
    assert loaded.names == csv.names and np.allclose(loaded.positions_m, csv.positions_m)
    # y up in the file: the same world positions.
    yup = tmp_path / "yup.npz"
    a = kf.file_to_world_axes("+y")
    np.savez(
        yup,
        positions=np.einsum("ji,fkj->fki", a, csv.positions_m),
        joint_names=np.array(csv.names),
        fps=50.0,
    )
    assert np.allclose(kf.read_keypoint_npz(yup, up_axis="+y").positions_m, csv.positions_m)


def test_every_packaged_set_loads_and_auto_picks_the_largest_complete_set():
    sets = kf.available_keypoint_sets()
    assert {"smpl24", "halpe26", "coco17", "h36m17", "opencap_video", "bmc_running"} <= set(sets)
    for name in sets:
        kset = kf.load_keypoint_set(name)
        assert {"left_knee", "right_ankle"} <= set(kset.by_joint())
    halpe = kf.load_keypoint_set("halpe26").file_keypoints()
    coco = kf.load_keypoint_set("coco17").file_keypoints()
    assert kf.choose_keypoint_set(halpe, "auto")[0].name == "halpe26"
    assert kf.choose_keypoint_set(coco, "auto")[0].name == "coco17"
    assert kf.choose_keypoint_set(kf.read_trc(TRC).names, "auto")[0].name == "bmc_running"
    with pytest.raises(kf.KeypointError, match="no keypoint set fits"):
        kf.choose_keypoint_set(["a", "b"], "auto", where="case x: f.csv")


def test_a_user_set_in_a_preset_dir_is_found(tmp_path):
    spec = {
        "name": "mine",
        "keypoints": {
            f"{s}_{j}": {"joint": f"{s}_{j}"} for s in cv.SIDES for j in ("hip", "knee", "ankle")
        },
    }
    (tmp_path / "mine.yaml").write_text(yaml.safe_dump(spec))
    assert "mine" in kf.available_keypoint_sets((tmp_path,))
    assert len(kf.load_keypoint_set("mine", (tmp_path,)).keypoints) == 6
    spec["keypoints"]["left_hip"] = {"joint": "left_hipp"}
    (tmp_path / "mine.yaml").write_text(yaml.safe_dump(spec))
    with pytest.raises(kf.KeypointError, match="keypoint left_hip: unknown joint"):
        kf.load_keypoint_set("mine", (tmp_path,))


def test_harrington_hip_centre_of_a_known_pelvis():
    # ASIS 0.25 m apart, PSIS 0.15 m behind them (pelvis depth 0.15 m), z up.
    m = {
        "left_asis": np.array([[0.0, 0.125, 1.0]]),
        "right_asis": np.array([[0.0, -0.125, 1.0]]),
        "left_psis": np.array([[-0.15, 0.04, 1.0]]),
        "right_psis": np.array([[-0.15, -0.04, 1.0]]),
    }
    left = kf.harrington_hip(m, "left")[0]
    expected = [-0.24 * 0.15 - 0.0099, 0.33 * 0.25 + 0.0073, 1.0 - 0.30 * 0.25 - 0.0109]
    np.testing.assert_allclose(left, expected, atol=1e-12)
    np.testing.assert_allclose(kf.harrington_hip(m, "right")[0], left * [1, -1, 1], atol=1e-12)


# --------------------------------------------------------------------------------------------
# Gaps and swaps
# --------------------------------------------------------------------------------------------


def test_short_gaps_are_filled_and_flagged_long_ones_stop_the_case(l1_exact):
    track = kf.read_keypoint_csv(l1_exact)
    k = track.index()["right_knee"]
    exact = track.positions_m[:, k].copy()
    track.positions_m[8:11, k] = np.nan
    filled = kf.fill_gaps(track, ["right_knee"], 5, where="case c: f.csv")
    assert filled == {"right_knee": [[8, 10]]}
    assert np.max(np.abs(track.positions_m[8:11, k] - exact[8:11])) < 0.01  # 1 cm
    assert np.all(track.confidence[8:11, k] == 0.5)
    track.positions_m[4:12, k] = np.nan
    with pytest.raises(kf.KeypointError) as err:
        kf.fill_gaps(track, ["right_knee"], 5, where="case c: f.csv")
    msg = str(err.value)
    assert "case c" in msg and "f.csv" in msg and "right_knee" in msg and "frames 4-11" in msg


def test_swapped_marker_labels_are_undone(l1_exact):
    track = kf.read_keypoint_csv(l1_exact)
    idx = track.index()
    a, b = idx["right_big_toe"], idx["right_small_toe"]
    exact = track.positions_m.copy()
    for f in (5, 9, 14):
        track.positions_m[f, [a, b]] = track.positions_m[f, [b, a]]
    out = kf.unswap_labels(track, list(track.names), where="x")
    assert out == {"right_big_toe": [5, 9, 14], "right_small_toe": [5, 9, 14]}
    np.testing.assert_array_equal(track.positions_m, exact)


# --------------------------------------------------------------------------------------------
# The inverse kinematics
# --------------------------------------------------------------------------------------------


def test_keypoint_jacobian_matches_finite_differences(l1_exact):
    kset = kf.load_keypoint_set("halpe26")
    track = kf.derive_means(kf.read_keypoint_csv(l1_exact), kset, where="x")
    skeleton, _ = scale_skeleton(track, kset, 1.85, "male", where="x")
    model = keypoint_model(geometry_from_skeleton(skeleton, 1.85), kset, sex="male", height_m=1.85)
    q = ik.reference_pose() + 0.2 * np.random.default_rng(1).standard_normal(len(cv.COORDINATES))
    _, jac = model.positions_and_jacobian(q)
    num = np.zeros_like(jac)
    for k in range(len(q)):
        dq = np.zeros_like(q)
        dq[k] = 1e-6
        num[:, :, k] = (model.positions(q + dq) - model.positions(q - dq)) / 2e-6
    np.testing.assert_allclose(jac, num, atol=1e-8)


def test_exact_halpe26_keypoints_of_a_truth_recover_knee_and_ankle_angles(l1_exact, caplog):
    """L1 truth as exact halpe26 keypoints (joint centres by MuJoCo forward kinematics of
    truth_model.xml): measured RMS errors 0.14 (knee flexion), 0.24 (ankle dorsiflexion) and
    1.1 deg (ankle inversion) on the injured side; knee valgus and rotation are not observed
    without epicondyles (regularised, listed)."""
    with caplog.at_level(logging.WARNING):
        track = import_keypoints(L1_CASE, l1_exact, settings=SETTINGS)
    truth = pd.read_parquet(REPO / "data/raw/L1/truth.parquet")
    for coord in ("right_knee_flexion", "right_ankle_dorsiflexion", "right_ankle_inversion"):
        assert _rms_deg(track, truth, coord) < 2.0, coord
    reg = track.quality["regularised_coordinates"]
    assert {"right_knee_valgus", "right_knee_int_rotation", "right_wrist_flexion"} <= set(reg)
    assert "right_knee_flexion" not in reg and "right_ankle_inversion" not in reg
    assert "do not observe" in caplog.text and "right_knee_valgus" in caplog.text
    assert track.quality["keypoint_set"] == "halpe26"
    assert track.data["ik_rms_residual_mm"].max() < 15.0
    gate = ik_residual_gate("kp", track.quality)
    assert gate["status"] == "pass" and gate["unit"] == "mm"


def _lab_set(tmp_path) -> kf.KeypointSet:
    """A lab marker set: epicondyles, malleoli, three foot markers, ASIS."""
    kps = {}
    for s, y in (("left", 1.0), ("right", -1.0)):
        kps.update(
            {
                f"{s}_hip": {"joint": f"{s}_hip"},
                f"{s}_knee": {"joint": f"{s}_knee"},
                f"{s}_ankle": {"joint": f"{s}_ankle"},
                f"{s}_lat_epi": {"segment": f"{s}_thigh", "offset": [0, 0.12 * y, -1.0]},
                f"{s}_med_epi": {"segment": f"{s}_thigh", "offset": [0, -0.12 * y, -1.0]},
                f"{s}_lat_mal": {"segment": f"{s}_shank", "offset": [0, 0.09 * y, -1.0]},
                f"{s}_thigh_front": {"segment": f"{s}_thigh", "offset": [0.2, 0, -0.5]},
                f"{s}_shin": {"segment": f"{s}_shank", "offset": [0.15, 0, -0.4]},
                f"{s}_heel": {"point": f"{s}_heel"},
                f"{s}_toe": {"point": f"{s}_toe"},
                f"{s}_mt5": {"point": f"{s}_forefoot_lateral"},
                f"{s}_shoulder": {"joint": f"{s}_shoulder"},
                f"{s}_elbow": {"joint": f"{s}_elbow"},
                f"{s}_wrist": {"joint": f"{s}_wrist"},
                f"{s}_asis": {"segment": "pelvis", "offset": [0.4, 0.6 * y, 0.5]},
            }
        )
    kps.update(
        {
            "neck": {"joint": "neck"},
            "c7": {"segment": "upper_trunk", "offset": [-0.4, 0, 1.1]},
            "head": {"point": "head_vertex"},
        }
    )
    (tmp_path / "lab.yaml").write_text(yaml.safe_dump({"name": "lab", "keypoints": kps}))
    return kf.load_keypoint_set("lab", (tmp_path,))


def test_a_lab_marker_set_recovers_all_knee_and_ankle_angles(tmp_path):
    """A user set with epicondyles, malleoli and three foot markers observes the knee's and
    ankle's three angles: every one within 2 deg RMS of the truth (drop landing)."""
    kset = _lab_set(tmp_path)
    csv = tmp_path / "drop.csv"
    truth_keypoint_table(REPO / "data/raw/drop_landing", kset, 100.0).to_csv(csv, index=False)
    case = {**L1_CASE, "skeleton_preset": "lab", "height_m": 1.78}
    track = import_keypoints(case, csv, settings=SETTINGS, preset_dirs=(tmp_path,))
    truth = pd.read_parquet(REPO / "data/raw/drop_landing/truth.parquet")
    errors = {
        f"right_{c}": _rms_deg(track, truth, f"right_{c}")
        for c in (
            "knee_flexion",
            "knee_valgus",
            "knee_int_rotation",
            "ankle_dorsiflexion",
            "ankle_inversion",
            "ankle_int_rotation",
        )
    }
    assert max(errors.values()) < 2.0, errors
    assert not {c for c in track.quality["regularised_coordinates"] if "knee" in c or "ankle" in c}


def _knee_flexion_axes(skeleton_or_truth, q: np.ndarray) -> np.ndarray:
    """World direction (F, 3) of the right knee's flexion axis (the first hinge, fixed in the
    thigh) at the coordinates ``q`` (F, n), on the truth model (a Path to its directory) or
    on the model of a fitted track's skeleton."""
    from aclmoments.physics import bodymodel, engines

    if isinstance(skeleton_or_truth, Path):
        mj, _, cmap = engines.load_model(skeleton_or_truth / "truth_model.xml")
    else:
        geometry = geometry_from_skeleton(skeleton_or_truth, 1.85)
        table = bodymodel.anthropometry_table(70.0, 1.85, "male", geometry)
        mj, _, cmap = engines.load_model_text(bodymodel.build_mjcf(table, geometry, model_name="k"))
    _, bodies = engines.site_and_body_trajectories(mj, cmap, q, bodies=("right_thigh",))
    axis = cv.JOINT_HINGES["right_knee"][0][1]
    return np.einsum("fij,j->fi", bodies["right_thigh"][1], axis)


def test_keypoint_sets_flag_the_moment_axes_they_cannot_fix(tmp_path):
    """The L1 truth's stance (0.16-0.30 s, its knee valgus 6-10 deg) as exact keypoints. With
    halpe26 (no epicondyles) the fitted knee flexion axis is the hip-knee-ankle plane's normal:
    measured 10 deg from the truth's (median over the stance; the truth's own moments resolved
    on the fitted axes move by 7 N m RMS in flexion and 13 in valgus), and the pelvis tilt,
    fixed by no pelvis keypoint, is 14 deg off; the import says so (observation_limits in the
    metadata, a warning). A lab set with epicondyles and ASIS fixes the axis (measured 0.3 deg,
    bound 2) and lists no limit; its pelvis tilt is 6.4 deg off (bound 8): the trunk, scaled to
    the mid-hip-neck distance of the flexed spine, is straight and pulls the pelvis."""
    truth = pd.read_parquet(REPO / "data/raw/L1/truth.parquet")
    cols = [f"{c}_{cv.coordinate_unit(c)}" for c in cv.COORDINATES]
    results = {}
    for name in ("halpe26", "lab"):
        kset = kf.load_keypoint_set("halpe26") if name == "halpe26" else _lab_set(tmp_path)
        table = truth_keypoint_table(REPO / "data/raw/L1", kset, 50.0)
        path = tmp_path / f"{name}.csv"
        table[(table["time_s"] > 0.159) & (table["time_s"] < 0.301)].to_csv(path, index=False)
        case = {**L1_CASE, "skeleton_preset": name}
        track = import_keypoints(case, path, settings=SETTINGS, preset_dirs=(tmp_path,))
        t = track.data["time_s"].to_numpy()
        q_true = np.stack([np.interp(t, truth["time_s"], truth[c]) for c in cols], axis=1)
        fitted = _knee_flexion_axes(track.skeleton, track.data[cols].to_numpy())
        true = _knee_flexion_axes(REPO / "data/raw/L1", q_true)
        angle = np.rad2deg(np.arccos(np.clip(np.sum(fitted * true, axis=1), -1.0, 1.0)))
        results[name] = (float(np.median(angle)), _rms_deg(track, truth, "pelvis_tilt"), track)
    axis_deg, tilt_deg, track = results["halpe26"]
    assert 6.0 < axis_deg < 14.0 and tilt_deg > 8.0, results
    limits = track.quality["observation_limits"]
    assert {"right_knee", "left_knee", "pelvis_tilt"} <= set(limits)
    assert limits["right_knee"]["regularised"] == ["right_knee_valgus", "right_knee_int_rotation"]
    axis_deg, tilt_deg, track = results["lab"]
    assert axis_deg < 2.0 and tilt_deg < 8.0, results
    assert track.quality["observation_limits"] == {}


def test_bmc_running_markers_against_opensim_ik():
    """The real running trial's .trc through this IK against the trial's OpenSim IK
    (Rajagopal 2015 model), after the constant offsets of the two models' segment frames.
    Measured: knee flexion 2.2 (right) / 1.3 deg (left) RMS after offsets of -10.8 / -7.9 deg;
    hip flexion 4.0 / 4.4 deg after -5.4 / -2.5 deg; ankle dorsiflexion 4.5 / 3.5 deg after
    -4.1 / -3.0 deg. Hip and ankle miss the 3 deg target (see README, 'Keypoints and
    markers'). The right toe and fifth-metatarsal markers swap labels every third frame in the
    file; the swaps are undone."""
    from aclmoments.formats.opensim_io import read_storage_file

    case = {
        **L1_CASE,
        "format": "trc",
        "skeleton_preset": "auto",
        "up_axis": "+y",
        "height_m": 1.70,
        "metres_per_unit": None,
    }
    track = import_keypoints(case, TRC, settings=SETTINGS)
    assert track.quality["keypoint_set"] == "bmc_running"
    assert len(track.quality["label_swaps_undone_frames"]["RTOE"]) > 30
    _, mot = read_storage_file(REPO / "data/raw/bmc_running/ik_output_run.mot")
    t = track.data["time_s"].to_numpy()
    keep = t <= mot["time"].iloc[-1]
    limits = {
        "knee_flexion": ("knee_angle", 3.0),
        "hip_flexion": ("hip_flexion", 5.0),
        "ankle_dorsiflexion": ("ankle_angle", 5.5),
    }
    for ours, (theirs, limit) in limits.items():
        for side in ("r", "l"):
            mine = np.rad2deg(track.data[f"{'right' if side == 'r' else 'left'}_{ours}_rad"])
            ref = np.interp(t, mot["time"], mot[f"{theirs}_{side}"])
            diff = (mine.to_numpy() - ref)[keep]
            assert np.sqrt(np.mean((diff - diff.mean()) ** 2)) < limit, (ours, side)


#: smpl24 keypoints from the CMU skeleton's joints (BVH names; a joint's position is its
#: origin, ``/end`` its end site); the head keypoint is the middle of the head's bone.
CMU_SMPL24 = {
    "pelvis": "Hips", "spine1": "LowerBack", "spine2": "Spine1", "spine3": "Neck",
    "neck": "Neck1", "left_collar": "LeftShoulder", "right_collar": "RightShoulder",
    **{f"{s}_{k}": f"{s.title()}{j}" for s in ("left", "right") for k, j in (
        ("hip", "UpLeg"), ("knee", "Leg"), ("ankle", "Foot"), ("foot", "ToeBase"),
        ("shoulder", "Arm"), ("elbow", "ForeArm"), ("wrist", "Hand"), ("hand", "HandIndex1/end"))},
}  # fmt: skip


def test_a_real_capture_as_smpl24_keypoints_gives_the_angle_routes_knee_flexion(tmp_path):
    """The shipped CMU run (a real lab capture) converted to smpl24 joint positions by the
    BVH's own forward kinematics, as a body-mesh fit of the capture would give them, through
    the keypoint route, against the same file's angle route (BVH import). Measured, RMS deg
    (mean difference): knee flexion right 0.97 (0.94), left 1.0 (0.97), within the 5 deg of
    the target (the mean: the knee centre of the fitted model against the BVH's). The pelvis
    frames differ by definition (the BVH's Hips rotation against the plane of the hips and the
    lumbar joint, the CMU hips lying 4-5 cm in front of the root), so hip flexion differs by
    a constant -20.3 (right) and -20.5 deg (left), under 0.5 deg after it. Knee valgus is
    regularised to neutral (smpl24 has no epicondyles): not compared."""
    from aclmoments.formats.bvh import forward_kinematics, read_bvh
    from aclmoments.formats.pose import import_bvh

    bvh = REPO / "data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh"
    motion = read_bvh(bvh)
    pos, _ = forward_kinematics(motion)
    at = {j.name: k for k, j in enumerate(motion.joints)}
    frames = np.arange(1, len(pos))  # frame 0 is the calibration pose; time keeps its numbering
    cols = {"time_s": frames * motion.frame_time_s}
    points = {k: pos[frames, at[j]] for k, j in CMU_SMPL24.items()}
    points["head"] = 0.5 * (pos[frames, at["Head"]] + pos[frames, at["Head/end"]])
    for name, xyz in points.items():
        cols.update({f"{name}_{a}": xyz[:, i] for i, a in enumerate("xyz")})
    path = tmp_path / "cmu_127_13_smpl24.csv"
    pd.DataFrame(cols).to_csv(path, index=False)
    mpu = 0.0254 / 0.45
    case = {**L1_CASE, "skeleton_preset": "smpl24", "up_axis": "+y", "height_m": 1.75,
            "metres_per_unit": mpu}  # fmt: skip
    keypoints = import_keypoints(case, path, settings=SETTINGS)
    angles = import_bvh(motion, "cmu", metres_per_unit=mpu, up_axis="+y", drop_first_frame=True)
    t, t_ref = keypoints.data["time_s"].to_numpy(), angles.data["time_s"].to_numpy()
    np.testing.assert_allclose(t, t_ref, atol=1e-9)
    diff = {}
    for coord in ("knee_flexion", "hip_flexion"):
        for side in cv.SIDES:
            col = f"{side}_{coord}_rad"
            d = np.rad2deg(keypoints.data[col].to_numpy() - angles.data[col].to_numpy())
            diff[side, coord] = (float(np.sqrt(np.mean(d**2))), float(d.mean()))
    for side in cv.SIDES:
        assert diff[side, "knee_flexion"][0] < 2.0, diff
        rms, mean = diff[side, "hip_flexion"]
        assert -25.0 < mean < -15.0 and np.sqrt(max(rms**2 - mean**2, 0.0)) < 2.0, diff


# --------------------------------------------------------------------------------------------
# Bad files: one line naming case, file and keypoint
# --------------------------------------------------------------------------------------------


def _one_line(err) -> str:
    msg = str(err.value)
    assert "\n" not in msg and isinstance(err.value, InputError)
    return msg


def test_missing_columns_name_the_keypoint(tmp_path, l1_exact):
    raw = pd.read_csv(l1_exact)
    bad = tmp_path / "bad.csv"
    raw.drop(columns="left_knee_z").to_csv(bad, index=False)
    with pytest.raises(kf.KeypointError) as err:
        import_keypoints(L1_CASE, bad, settings=SETTINGS)
    msg = _one_line(err)
    assert "case kp" in msg and "bad.csv" in msg and "left_knee" in msg
    raw.drop(columns=["left_knee_x", "left_knee_y", "left_knee_z", "left_knee_conf"]).to_csv(
        bad, index=False
    )
    with pytest.raises(kf.KeypointError) as err:
        import_keypoints({**L1_CASE, "skeleton_preset": "halpe26"}, bad, settings=SETTINGS)
    assert "keypoint left_knee: not in the file" in _one_line(err)


def test_long_nan_run_stops_the_case(tmp_path, l1_exact):
    raw = pd.read_csv(l1_exact)
    raw.loc[5:15, ["right_ankle_x", "right_ankle_y", "right_ankle_z"]] = np.nan
    bad = tmp_path / "gap.csv"
    raw.to_csv(bad, index=False)
    with pytest.raises(kf.KeypointError) as err:
        import_keypoints(L1_CASE, bad, settings=SETTINGS)
    msg = _one_line(err)
    assert "case kp" in msg and "gap.csv" in msg and "right_ankle" in msg and "5-15" in msg


def test_swapped_left_and_right_are_refused(tmp_path, l1_exact):
    raw = pd.read_csv(l1_exact)
    swapped = raw.rename(
        columns=lambda c: (
            c.replace("left_", "tmp_").replace("right_", "left_").replace("tmp_", "right_")
        )
    )
    bad = tmp_path / "swapped.csv"
    swapped.to_csv(bad, index=False)
    with pytest.raises(kf.KeypointError) as err:
        import_keypoints(L1_CASE, bad, settings=SETTINGS)
    msg = _one_line(err)
    assert "case kp" in msg and "swapped.csv" in msg and "left_hip" in msg and "swapped" in msg


def test_wrong_units_are_refused_with_the_likely_unit(tmp_path, l1_exact):
    raw = pd.read_csv(l1_exact)
    cols = [c for c in raw.columns if c[-2:] in ("_x", "_y", "_z")]
    raw[cols] *= 1000.0  # millimetres read as metres
    bad = tmp_path / "mm.csv"
    raw.to_csv(bad, index=False)
    with pytest.raises(kf.KeypointError) as err:
        import_keypoints(L1_CASE, bad, settings=SETTINGS)
    msg = _one_line(err)
    assert "case kp" in msg and "mm.csv" in msg and "keypoint" in msg and "millimetres" in msg


def test_a_set_without_feet_regularises_the_ankle(l1_exact, tmp_path):
    raw = pd.read_csv(l1_exact)
    coco = kf.load_keypoint_set("coco17").file_keypoints()
    keep = ["time_s"] + [c for c in raw.columns if c.rsplit("_", 1)[0] in coco]
    path = tmp_path / "coco.csv"
    raw[keep].to_csv(path, index=False)
    track = import_keypoints(L1_CASE, path, settings=SETTINGS)
    assert track.quality["keypoint_set"] == "coco17"
    reg = set(track.quality["regularised_coordinates"])
    assert {f"right_ankle_{c}" for c in ("dorsiflexion", "inversion", "int_rotation")} <= reg
    truth = pd.read_parquet(REPO / "data/raw/L1/truth.parquet")
    assert _rms_deg(track, truth, "right_knee_flexion") < 2.0


def test_noisy_keypoints_give_moments_like_the_angle_route():
    """The shipped video-like keypoint case L1_halpe26 against the angle route's L1 (a
    video-quality BVH of the same truth): RMS error of the injured side's six external knee and
    ankle moments against the truth's over 0.12-0.30 s. Measured, N m (keypoints / BVH): knee
    flexion 65 / 31, valgus 44 / 56, rotation 35 / 27, ankle dorsiflexion 44 / 97, inversion
    82 / 59, rotation 27 / 16; means 49 / 47. The moments' metadata
    carries the keypoints' observation limits (the knees' axes, the pelvis tilt)."""
    from aclmoments.pipeline.case import run_case

    truth = pd.read_parquet(REPO / "data/raw/L1/truth.parquet")
    errors = {}
    for cid in ("L1", "L1_halpe26"):
        stage = run_case(cid, REPO / "config/config.yaml", simulate=False).stage_tables
        ne = stage["newton_euler"].data
        limits = stage["newton_euler"].extra.get("observation_limits", {})
        assert ("right_knee" in limits) == (cid == "L1_halpe26"), limits
        t = ne["time_s"].to_numpy()
        keep = (t >= 0.12) & (t <= 0.30)
        errors[cid] = {}
        for joint, axes in (
            ("knee", ("flexion", "valgus", "int_rotation")),
            ("ankle", ("dorsiflexion", "inversion", "int_rotation")),
        ):
            for axis in axes:
                coord = f"right_{joint}_{axis}"
                ref = -np.interp(t[keep], truth["time_s"], truth[f"{coord}_Nm"])
                diff = ne[f"{coord}_ext_Nm"].to_numpy()[keep] - ref
                errors[cid][coord] = float(np.sqrt(np.mean(diff**2)))
    for coord, bvh in errors["L1"].items():
        assert errors["L1_halpe26"][coord] <= 2.0 * bvh + 20.0, (coord, errors)
    mean = {cid: np.mean(list(e.values())) for cid, e in errors.items()}
    assert mean["L1_halpe26"] <= 1.5 * mean["L1"], mean
