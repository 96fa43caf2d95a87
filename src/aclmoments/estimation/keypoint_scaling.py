"""Scaling of the body model to a keypoint track, and the checks of the track's geometry.

Segment lengths (the scaling step before the inverse kinematics)
    Every length that two keypoints measure is the median over the frames of their distance:
    thigh (hip to knee centre), shank (knee to ankle), upper arm (shoulder to elbow), forearm
    (elbow to wrist), hand (wrist to hand tip), half the hip width (between the hip centres),
    half the shoulder width, the trunk (mid-hip point to the neck joint, split into pelvis,
    middle and upper trunk by the lumbar and thoracic keypoints where the set has them, else in
    de Leva's proportions), the head (neck joint to vertex), the foot (heel to toe point, with
    the set's offsets taken out) and the ankle height (ankle centre to the heel-toe line). A
    length no keypoints measure is de Leva's (1996) proportion of the sheet's height. The result
    is a skeleton block like the BVH import's (joint centres and landmarks in the segment frames
    of the upright rest pose), which :func:`aclmoments.physics.bodymodel.geometry_from_skeleton`
    turns into the geometry of the IK model and of every later stage alike; the lengths and
    their sources are recorded in the pose metadata.

Checks (one-line errors naming case, file and keypoints)
    - Units: the long bones (thigh, shank, upper arm, forearm) against de Leva's lengths for
      the sheet's height; their median ratio beyond a factor ``UNIT_FACTOR`` means a wrong
      ``metres_per_unit`` (the nearest length unit is suggested); one segment beyond
      ``SEGMENT_FACTOR`` is an implausible length of its two keypoints.
    - Sides: the left hip must lie to the left of the right hip relative to the direction the
      body faces: the feet's (ankles to the keypoints ahead of them on the feet), else the
      face's (neck to the keypoints ahead on the head), else the direction of travel (frames
      where the mid-hip point moves faster than ``SIDE_SPEED_M_S``); when it lies to the right
      in more than ``SIDE_SWAP_FRACTION`` of the frames the file's left and right are
      swapped.
"""

from __future__ import annotations

import logging

import numpy as np

from .. import conventions as cv
from ..formats.keypoints import KeypointError, KeypointSet, KeypointTrack

log = logging.getLogger(__name__)

UNIT_FACTOR = 1.6
SEGMENT_FACTOR = 2.0
SIDE_SPEED_M_S = 0.5
SIDE_SWAP_FRACTION = 0.8
LONG_BONES = ("thigh", "shank", "upper_arm", "forearm")


def _median_distance(track: KeypointTrack, a: str, b: str) -> float | None:
    idx = track.index()
    ok = (track.confidence[:, idx[a]] > 0) & (track.confidence[:, idx[b]] > 0)
    if not ok.any():
        return None
    d = np.linalg.norm(track.positions_m[ok, idx[a]] - track.positions_m[ok, idx[b]], axis=1)
    return float(np.median(d))


def _plain(kset: KeypointSet, *, joint: str | None = None, point: str | None = None):
    """The keypoint marking a joint centre or model point without an offset, or None."""
    for kp in kset.keypoints.values():
        if (joint and kp.joint == joint or point and kp.point == point) and not any(kp.offset):
            return kp.name
    return None


def _foot(track, kset, side):
    """Foot length (heel to toe, m) and ankle height (m) from the heel and toe points, or
    None when the set lacks them."""
    heel = next((k for k in kset.keypoints.values() if k.point == f"{side}_heel"), None)
    toe = next((k for k in kset.keypoints.values() if k.point == f"{side}_toe"), None)
    ankle = _plain(kset, joint=f"{side}_ankle")
    if heel is None or toe is None:
        return None
    d = _median_distance(track, heel.name, toe.name)
    # Model: heel at (-f L, 0, sole), toe at ((1 - f) L, 0, sole), offsets in units of L.
    rel = np.array([1.0, 0.0, 0.0]) + np.subtract(toe.offset, heel.offset)
    length = d / float(np.linalg.norm(rel))
    height = None
    if ankle:
        idx = track.index()
        a, h, t = (track.positions_m[:, idx[n]] for n in (ankle, heel.name, toe.name))
        axis = t - h
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        off = (a - h) - np.sum((a - h) * axis, axis=1, keepdims=True) * axis
        lift = 0.5 * (heel.offset[2] + toe.offset[2]) * length
        height = float(np.median(np.linalg.norm(off, axis=1))) + lift
    return length, height


def scale_skeleton(
    track: KeypointTrack, kset: KeypointSet, height_m: float, sex: str, *, where: str
) -> tuple[dict, dict]:
    """The skeleton block (see the module docstring) and the scaling report: per length its
    value (m) and source."""
    from ..physics.anthropometry import HEEL_OFFSET_FRACTION
    from ..physics.bodymodel import ANKLE_HEIGHT_PER_HEIGHT, geometry_from_height

    base = geometry_from_height(float(height_m), sex)
    lengths = {s: float(v) for s, v in base.lengths_m.items()}
    source = {s: "de Leva proportion of height_m" for s in lengths}
    hw = float(base.joint_centres["left_hip"][1])
    sw = float(base.joint_centres["left_shoulder"][1])
    width_source = {"hip": "body-model proportion of height_m", "shoulder": "same"}
    joint = {j: _plain(kset, joint=j) for j in cv.JOINTS}

    def measure(seg, a, b):
        if a and b:
            d = _median_distance(track, a, b)
            if d:
                lengths[seg], source[seg] = d, f"keypoints {a}-{b}, median over frames"

    for side in cv.SIDES:
        s = f"{side}_"
        measure(s + "thigh", joint[s + "hip"], joint[s + "knee"])
        measure(s + "shank", joint[s + "knee"], joint[s + "ankle"])
        measure(s + "upper_arm", joint[s + "shoulder"], joint[s + "elbow"])
        measure(s + "forearm", joint[s + "elbow"], joint[s + "wrist"])
        measure(s + "hand", joint[s + "wrist"], _plain(kset, point=s + "hand_tip"))
    check_lengths(lengths, source, base.lengths_m, where)
    if joint["left_hip"] and joint["right_hip"]:
        hw = 0.5 * _median_distance(track, joint["left_hip"], joint["right_hip"])
        width_source["hip"] = f"keypoints {joint['left_hip']}-{joint['right_hip']}"
    if joint["left_shoulder"] and joint["right_shoulder"]:
        sw = 0.5 * _median_distance(track, joint["left_shoulder"], joint["right_shoulder"])
        width_source["shoulder"] = f"keypoints {joint['left_shoulder']}-{joint['right_shoulder']}"
    shoulder_dz = _trunk(track, kset, joint, lengths, source)
    head = _plain(kset, point="head_vertex")
    if head and joint["neck"]:
        measure("head", joint["neck"], head)
    toe_tips, ankle_height = {}, {}
    for side in cv.SIDES:
        foot = _foot(track, kset, side)
        h_default = ANKLE_HEIGHT_PER_HEIGHT * float(height_m)
        if foot is not None:
            lengths[f"{side}_foot"], h = foot
            source[f"{side}_foot"] = "heel and toe keypoints, median over frames"
            ankle_height[side] = h if h is not None else h_default
        else:
            ankle_height[side] = h_default
        toe_tips[side] = [
            (1.0 - HEEL_OFFSET_FRACTION) * lengths[f"{side}_foot"],
            0.0,
            -ankle_height[side],
        ]
    skeleton = _skeleton(lengths, hw, sw, shoulder_dz, toe_tips)
    report = {
        "segment_lengths_m": lengths,
        "length_source": source,
        "hip_half_width_m": hw,
        "shoulder_half_width_m": sw,
        "width_source": width_source,
        "shoulder_above_neck_m": shoulder_dz,
        "ankle_height_m": ankle_height,
    }
    return skeleton, report


def _trunk(track, kset, joint, lengths, source) -> float:
    """Pelvis, middle and upper trunk lengths from the mid-hip, lumbar, thoracic and neck
    keypoints (the neck: the mid-shoulder point when the set has no neck keypoint), in de
    Leva's proportions where the keypoints do not split them; returns the shoulders' height
    above the neck joint along the trunk (m)."""
    idx = track.index()
    lh, rh = joint["left_hip"], joint["right_hip"]
    mid_hip = 0.5 * (track.positions_m[:, idx[lh]] + track.positions_m[:, idx[rh]])
    shoulders = [joint[f"{s}_shoulder"] for s in cv.SIDES]
    mid_sh = (
        0.5 * (track.positions_m[:, idx[shoulders[0]]] + track.positions_m[:, idx[shoulders[1]]])
        if all(shoulders)
        else None
    )
    neck = track.positions_m[:, idx[joint["neck"]]] if joint["neck"] else mid_sh
    if neck is None:
        return 0.0
    chain = [("pelvis", mid_hip)]
    for j, seg in (("lumbar", "middle_trunk"), ("thoracic", "upper_trunk")):
        if joint[j]:
            chain.append((seg, track.positions_m[:, idx[joint[j]]]))
    chain.append(("end", neck))
    order = ["pelvis", "middle_trunk", "upper_trunk", "end"]
    for (seg, a), (nxt, b) in zip(chain[:-1], chain[1:], strict=True):
        # The segments from this keypoint up to the next share the measured distance.
        group = order[order.index(seg) : order.index(nxt)]
        d = float(np.median(np.linalg.norm(b - a, axis=1)))
        total = sum(lengths[g] for g in group)
        for g in group:
            lengths[g] = d * lengths[g] / total
            source[g] = "trunk keypoints, median over frames" + (
                ", split in de Leva's proportions" if len(group) > 1 else ""
            )
    if mid_sh is None or not joint["neck"]:
        return 0.0
    axis = neck - mid_hip
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    return float(np.median(np.sum((mid_sh - neck) * axis, axis=1)))


def _skeleton(lengths, hw, sw, shoulder_dz, toe_tips) -> dict:
    """The skeleton block (joint centres in their parent's frame, landmarks, lengths)."""
    up = np.array([0.0, 0.0, 1.0])
    centres = {
        "lumbar": ("pelvis", lengths["pelvis"] * up),
        "thoracic": ("middle_trunk", lengths["middle_trunk"] * up),
        "neck": ("upper_trunk", lengths["upper_trunk"] * up),
    }
    landmarks = {"head_vertex": ("head", lengths["head"] * up)}
    for side in cv.SIDES:
        s = 1.0 if side == "left" else -1.0
        centres[f"{side}_hip"] = ("pelvis", np.array([0.0, s * hw, 0.0]))
        centres[f"{side}_shoulder"] = (
            "upper_trunk",
            np.array([0.0, s * sw, lengths["upper_trunk"] + shoulder_dz]),
        )
        for j, seg in (
            ("knee", "thigh"),
            ("ankle", "shank"),
            ("elbow", "upper_arm"),
            ("wrist", "forearm"),
        ):
            centres[f"{side}_{j}"] = (f"{side}_{seg}", -lengths[f"{side}_{seg}"] * up)
        landmarks[f"{side}_hand_tip"] = (f"{side}_hand", -lengths[f"{side}_hand"] * up)
        landmarks[f"{side}_toe_tip"] = (f"{side}_foot", np.array(toe_tips[side], float))
    return {
        "joint_centres": {
            j: {"segment": s, "position_m": p.tolist()} for j, (s, p) in centres.items()
        },
        "landmarks": {
            k: {"segment": s, "position_m": p.tolist()} for k, (s, p) in landmarks.items()
        },
        "segment_lengths_m": {k: float(v) for k, v in lengths.items()},
        "rest_frames": {s: np.eye(3).tolist() for s in cv.SEGMENTS},
    }


def check_lengths(lengths: dict, source: dict, expected: dict, where: str) -> None:
    """Refuse measured long-bone lengths that a wrong unit or wrong keypoints explain (see the
    module docstring)."""
    from ..outputs.qc import KNOWN_UNITS

    measured = [
        (seg, lengths[seg] / expected[seg])
        for side in cv.SIDES
        for seg in (f"{side}_{b}" for b in LONG_BONES)
        if source[seg].startswith("keypoints")
    ]
    if not measured:
        return
    ratio = float(np.median([r for _, r in measured]))
    if max(ratio, 1.0 / ratio) > UNIT_FACTOR:
        unit, factor = min(KNOWN_UNITS.items(), key=lambda kv: abs(np.log(ratio * kv[1])))
        seg = measured[0][0]
        hint = f"; the file is likely in {unit}" if abs(np.log(ratio * factor)) < 0.3 else ""
        raise KeypointError(
            f"{where}: keypoint {source[seg].split()[1].split('-')[0]}: segment lengths are "
            f"{ratio:.3g} times those expected for the sheet's height_m ({seg} "
            f"{lengths[seg]:.4g} m from {source[seg].split(',')[0]}){hint}; check "
            "metres_per_unit (or the trc header's Units)"
        )
    for seg, r in measured:
        if max(r, 1.0 / r) > SEGMENT_FACTOR:
            pair = source[seg].split()[1].rstrip(",")
            raise KeypointError(
                f"{where}: keypoint {pair.split('-')[1]}: implausible {seg} length "
                f"{lengths[seg]:.3g} m between keypoints {pair} ({r:.2g} times de Leva's for "
                "the sheet's height_m); check the keypoint names or the file"
            )


def _ahead(kset: KeypointSet, segment: str) -> list[str]:
    """Keypoints of a segment that lie ahead of its origin: toe points, or offsets more than a
    fifth of the segment's length forward (a nose, a toe marker)."""
    return [
        k.name
        for k in kset.keypoints.values()
        if k.segment == segment
        and not k.calibrate
        and (k.point and k.point.endswith("_toe") or k.offset[0] > 0.2)
    ]


def _facing(track: KeypointTrack, kset: KeypointSet) -> tuple[np.ndarray | None, str]:
    """The body's forward direction per frame (F, 3), horizontal: from the ankles to the
    keypoints ahead of them on the feet, else from the neck to those ahead on the head."""
    idx, joints, pos = track.index(), kset.by_joint(), track.positions_m
    pairs = [(joints.get(f"{s}_ankle"), _ahead(kset, f"{s}_foot")) for s in cv.SIDES]
    basis = "direction the feet point"
    if not all(a and ahead for a, ahead in pairs):
        pairs = [(joints.get("neck"), _ahead(kset, "head"))]
        basis = "direction the face points"
        if not (pairs[0][0] and pairs[0][1]):
            return None, ""
    forward = sum(
        pos[:, [idx[n] for n in ahead]].mean(axis=1) - pos[:, idx[origin]]
        for origin, ahead in pairs
    )
    forward[:, 2] = 0.0
    return forward, basis


def check_sides(track: KeypointTrack, kset: KeypointSet, *, where: str) -> dict:
    """The left/right check of the module docstring; raises a KeypointError when the file's
    sides are swapped, else returns what was seen."""
    joints = kset.by_joint()
    idx = track.index()
    left = track.positions_m[:, idx[joints["left_hip"]]]
    right = track.positions_m[:, idx[joints["right_hip"]]]
    lateral = left - right
    forward, basis = _facing(track, kset)
    if forward is not None:
        valid = np.linalg.norm(forward, axis=1) > 1e-3
    else:
        mid = 0.5 * (left + right)
        forward = np.gradient(mid, track.time_s, axis=0)
        forward[:, 2] = 0.0
        valid = np.linalg.norm(forward, axis=1) > SIDE_SPEED_M_S
        basis = "direction of travel"
    if valid.sum() < 3:
        return {"checked": False, "reason": "no facing keypoints and no frames in motion"}
    side = np.cross(forward, lateral)[:, 2]
    wrong = float(np.mean(side[valid] < 0))
    if wrong > SIDE_SWAP_FRACTION:
        raise KeypointError(
            f"{where}: keypoint {joints['left_hip']}: the left hip lies to the right of the right "
            f"hip ({joints['right_hip']}) relative to the {basis} in {100 * wrong:.0f}% of "
            f"{int(valid.sum())} frames: the file's left and right are swapped (or the up axis "
            "points down)"
        )
    if wrong > 0.2:
        log.warning(
            "%s: the left hip lies right of the right hip (relative to the %s) in %.0f%% of "
            "the frames",
            where,
            basis,
            100 * wrong,
        )
    return {"checked": True, "basis": basis, "frames": int(valid.sum()), "swapped_fraction": wrong}
