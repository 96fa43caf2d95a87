"""BVH dialects: every preset reads its generated skeleton, ``auto`` finds it, and landmarks a
file lacks are estimated with a warning and a flag instead of stopping the import."""

import logging
from pathlib import Path

import numpy as np
import pytest
from bvh_factory import DIALECTS, make_bvh
from numpy.testing import assert_allclose

from aclmoments.formats.bvh import parse_bvh, read_bvh
from aclmoments.formats.pose import (
    PoseImportError,
    detect_preset,
    estimate_landmark,
    import_bvh,
    load_preset,
)

REPO = Path(__file__).resolve().parents[1]


def motion_of(dialect, frames=None):
    joints, ends = DIALECTS[dialect][:2]
    text = make_bvh(frames or [{}] * 4, joints=joints, end_sites=ends)
    return parse_bvh(text, source=f"{dialect}.bvh")


def angles(track, hanging):
    cols = [c for c in track.data.columns if c.endswith("_rad")]
    if not hanging:
        cols = [c for c in cols if "shoulder" not in c]
    return track.data[cols].to_numpy()


@pytest.mark.parametrize("dialect", sorted(DIALECTS))
def test_auto_picks_the_dialects_preset_and_the_rest_pose_is_zero(dialect, caplog):
    _, _, preset, _, missing, hanging = DIALECTS[dialect]
    with caplog.at_level(logging.INFO, logger="aclmoments.formats.pose"):
        track = import_bvh(motion_of(dialect), "auto", metres_per_unit=0.01, up_axis="+y")
    assert track.quality["preset"] == preset
    assert track.quality["preset_choice"]["chosen"] == preset
    assert f"skeleton preset {preset!r} chosen automatically" in caplog.text
    assert_allclose(angles(track, hanging), 0.0, atol=1e-9)
    lengths = track.skeleton["segment_lengths_m"]
    for side in ("left", "right"):
        assert lengths[f"{side}_thigh"] == pytest.approx(0.43)
        assert lengths[f"{side}_shank"] == pytest.approx(0.42)
    assert sorted(track.quality["estimated_landmarks"]) == sorted(missing)
    assert track.quality["landmarks_estimated"] is bool(missing)


@pytest.mark.parametrize("dialect", sorted(DIALECTS))
def test_known_knee_rotations_give_known_angles_in_every_dialect(dialect):
    _, _, _, knee, _, _ = DIALECTS[dialect]
    frames = [{knee["left"]: {"Xrotation": 30.0}, knee["right"]: {"Zrotation": 10.0}}] * 4
    track = import_bvh(motion_of(dialect, frames), "auto", metres_per_unit=0.01, up_axis="+y")
    assert_allclose(np.rad2deg(track.data["left_knee_flexion_rad"]), 30.0, atol=1e-9)
    assert_allclose(np.rad2deg(track.data["right_knee_valgus_rad"]), -10.0, atol=1e-9)
    assert_allclose(track.data["left_knee_valgus_rad"], 0.0, atol=1e-9)


def test_missing_landmarks_are_estimated_with_a_warning_and_a_flag(caplog):
    with caplog.at_level(logging.WARNING, logger="aclmoments.formats.pose"):
        track = import_bvh(
            motion_of("cmu_thumb_only_no_toes"), "cmu", metres_per_unit=0.01, up_axis="+y"
        )
    for lm in ("left_hand_tip", "right_hand_tip", "left_toe_tip", "right_toe_tip"):
        assert f"for landmark {lm}; estimated from anthropometry" in caplog.text
        assert track.skeleton["landmarks"][lm]["estimated"] is True
    assert "head_vertex" not in track.quality["estimated_landmarks"]
    # de Leva proportions of a 0.85 m leg (stature 1.716 m): hand WJC-MET3 8.5 cm, toe tip
    # 0.8 of a 25.4 cm foot ahead of the ankle and 6.7 cm below it.
    stature = 0.85 * 1741.0 / 862.5
    hand = track.skeleton["landmarks"]["left_hand_tip"]["position_m"]
    assert_allclose(hand, [0.0, 0.0, -stature * 86.2 / 1741.0], atol=1e-9)
    toe = track.skeleton["landmarks"]["right_toe_tip"]["position_m"]
    assert_allclose(toe, [0.8 * stature * 258.1 / 1741.0, 0.0, -0.039 * stature], atol=1e-9)
    assert track.skeleton["segment_lengths_m"]["left_hand"] == pytest.approx(
        stature * 86.2 / 1741.0
    )


def test_the_old_failure_of_a_hand_without_index_finger_is_gone():
    # The file: CMU names with LFingers/LThumb hands read through the cmu preset.
    track = import_bvh(
        motion_of("cmu_lfingers_lthumb"), load_preset("cmu"), metres_per_unit=0.01, up_axis="+y"
    )
    assert track.quality["estimated_landmarks"] == {}
    assert track.quality["bvh_names"]["left_hand_tip"] == "LFingers/end"


def test_estimate_of_the_head_vertex_follows_the_upper_trunk():
    rest = {
        "thoracic": np.array([0.0, 0.0, 0.3]),
        "neck": np.array([0.0, 0.0, 0.5]),
        **{f"{s}_hip": np.array([0.0, y, 0.0]) for s, y in (("left", 0.1), ("right", -0.1))},
        **{f"{s}_knee": np.array([0.0, y, -0.4]) for s, y in (("left", 0.1), ("right", -0.1))},
        **{f"{s}_ankle": np.array([0.0, y, -0.8]) for s, y in (("left", 0.1), ("right", -0.1))},
    }
    point, how = estimate_landmark("head_vertex", rest)
    assert_allclose(point, [0.0, 0.0, 0.5 + 0.8 * 1741.0 / 862.5 * 242.9 / 1741.0])
    assert "VERT-CERV" in how


def test_no_preset_fits_names_the_closest():
    joints = [("root", None, (0.0, 95.0, 0.0)), ("a", "root", (0.0, 10.0, 0.0))]
    motion = parse_bvh(make_bvh([{}] * 4, joints=joints, end_sites={"a": (0.0, 1.0, 0.0)}))
    with pytest.raises(PoseImportError, match="no skeleton preset fits.*closest"):
        detect_preset(motion)


def test_auto_reads_the_shipped_cmu_file_with_the_cmu_preset():
    motion = read_bvh(REPO / "data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh")
    preset, report = detect_preset(motion)
    assert preset.name == "cmu"
    assert report["candidates"]["cmu"]["missing_joints"] == []
    assert report["candidates"]["poser"]["missing_joints"]


def test_user_preset_directory_wins_a_tie(tmp_path):
    text = (REPO / "src/aclmoments/presets/poser.yaml").read_text()
    (tmp_path / "my_poser.yaml").write_text(text.replace("name: poser", "name: my_poser"))
    preset, report = detect_preset(motion_of("poser"), (tmp_path,))
    assert preset.name == "my_poser"
    assert report["also_complete"] == ["poser"]
