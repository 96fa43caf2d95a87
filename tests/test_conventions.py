"""Cardan decompositions and the clinical sign conventions, by identities and geometry."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from aclmoments import conventions as cv

RNG = np.random.default_rng(20261214)


def random_angles(n, middle_limit=1.48):  # 85 degrees
    a = RNG.uniform(-np.pi, np.pi, n)
    b = RNG.uniform(-middle_limit, middle_limit, n)
    c = RNG.uniform(-np.pi, np.pi, n)
    return np.stack([a, b, c], axis=1)


@pytest.mark.parametrize("joint", list(cv.JOINTS))
def test_joint_cardan_round_trip(joint):
    # Round-off only: 1e-9 rad away from gimbal lock (|middle angle| < 85 deg).
    angles = random_angles(500)
    rot = cv.joint_rotation(joint, angles)
    assert_allclose(
        rot @ np.swapaxes(rot, -1, -2), np.broadcast_to(np.eye(3), rot.shape), atol=1e-12
    )
    assert_allclose(cv.joint_angles(joint, rot), angles, atol=1e-9)


def test_root_round_trip():
    angles = random_angles(500)
    assert_allclose(cv.root_angles(cv.root_rotation(angles)), angles, atol=1e-9)


def test_coordinates_are_unique_and_complete():
    assert len(set(cv.COORDINATES)) == len(cv.COORDINATES) == 3 + 3 + 15 * 3
    assert len(cv.JOINTS) == 15 and len(cv.SEGMENTS) == 16
    for parent, child in cv.JOINTS.values():
        assert cv.SEGMENTS.index(parent) < cv.SEGMENTS.index(child)


def distal_after(joint, coord_index, angle_deg, point):
    """Where a point of the distal segment (in its frame) goes when one coordinate is set."""
    angles = np.zeros(3)
    angles[coord_index] = np.deg2rad(angle_deg)
    return cv.joint_rotation(joint, angles) @ np.asarray(point, float)


@pytest.mark.parametrize("side, medial", [("left", -1.0), ("right", 1.0)])
def test_clinical_signs_by_geometry(side, medial):
    down = (0, 0, -0.4)  # distal end of a hanging limb segment
    toe = (0.2, 0, 0)  # a point ahead of the ankle
    # Hip flexion +: the knee moves anterior.
    assert distal_after(f"{side}_hip", 0, 20, down)[0] > 0.1
    # Hip adduction +: the knee moves toward the midline.
    assert medial * distal_after(f"{side}_hip", 1, 20, down)[1] > 0.1
    # Hip internal rotation +: a point ahead of the thigh turns toward the midline.
    assert medial * distal_after(f"{side}_hip", 2, 20, toe)[1] > 0.05
    # Knee flexion +: the ankle moves posterior.
    assert distal_after(f"{side}_knee", 0, 20, down)[0] < -0.1
    # Knee valgus +: the ankle moves away from the midline (the knee toward it).
    assert medial * distal_after(f"{side}_knee", 1, 20, down)[1] < -0.1
    # Knee internal rotation +: the foot's toe turns toward the midline.
    assert medial * distal_after(f"{side}_knee", 2, 20, toe)[1] > 0.05
    # Ankle dorsiflexion +: the toe rises.
    assert distal_after(f"{side}_ankle", 0, 20, toe)[2] > 0.05
    # Ankle inversion +: the medial border of the foot rises (the sole faces the midline).
    assert distal_after(f"{side}_ankle", 1, 20, (0, 0.05 * medial, 0))[2] > 0.01
    # Ankle internal rotation +: the toe turns toward the midline.
    assert medial * distal_after(f"{side}_ankle", 2, 20, toe)[1] > 0.05
    # Shoulder flexion +: the hand moves anterior; elbow flexion +: the wrist moves anterior.
    assert distal_after(f"{side}_shoulder", 0, 20, down)[0] > 0.1
    assert distal_after(f"{side}_elbow", 0, 20, down)[0] > 0.1


def test_midline_signs_and_root():
    up = (0, 0, 0.3)
    assert distal_after("lumbar", 0, 20, up)[0] > 0.05  # flexion: the top moves anterior
    assert distal_after("lumbar", 1, 20, up)[1] > 0.05  # lateral bending to the left +
    assert distal_after("lumbar", 2, 20, (0.1, 0, 0))[1] > 0.02  # axial rotation to the left
    rot = cv.root_rotation(np.deg2rad([90.0, 0.0, 0.0]))
    assert_allclose(rot @ [1, 0, 0], [0, 1, 0], atol=1e-12)  # yaw +90: facing world +y
    tilt = cv.root_rotation(np.deg2rad([0.0, 10.0, 0.0]))
    assert (tilt @ [0, 0, 1])[0] > 0  # anterior tilt: the top of the pelvis moves anterior


def test_minimal_rotation():
    for _ in range(20):
        a, b = RNG.normal(size=3), RNG.normal(size=3)
        r = cv.minimal_rotation(a, b)
        assert_allclose(r @ (a / np.linalg.norm(a)), b / np.linalg.norm(b), atol=1e-12)
        assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)
        # It rotates about a x b: that axis stays fixed.
        axis = np.cross(a, b)
        assert_allclose(r @ axis, axis, atol=1e-12)
    with pytest.raises(ValueError, match="opposite"):
        cv.minimal_rotation([0, 0, 1], [0, 0, -1])


def test_a_single_angle_rotation_is_the_array_rotation_to_the_bit():
    """The single-angle path of ``elementary_rotation`` (the ground-truth solver's) equals
    ``axis_rotation`` of the same axis bit for bit, and the array path of the same angles;
    it is a proper rotation by the angle about that axis."""
    angles = np.random.default_rng(5).uniform(-7.0, 7.0, 500)
    for k, axis in enumerate("xyz"):
        stacked = cv.elementary_rotation(axis, angles)
        for i, angle in enumerate(angles):
            single = cv.elementary_rotation(axis, float(angle))
            assert np.array_equal(single, cv.axis_rotation(np.eye(3)[k], angle))
            assert np.array_equal(single, stacked[i])
        r = cv.elementary_rotation(axis, 0.3)
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-15)
        np.testing.assert_allclose(r @ np.eye(3)[k], np.eye(3)[k], atol=0)
        assert np.trace(r) == pytest.approx(1.0 + 2.0 * np.cos(0.3), abs=1e-15)
    with pytest.raises(ValueError, match="axis"):
        cv.elementary_rotation("w", 0.1)
