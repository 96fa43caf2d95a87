"""Hand-written BVH skeletons for tests: a Poser-style figure, y up, facing +z, left = +x.

Offsets are in centimetres. Arms stand in a T-pose (shoulder adduction -90 degrees, the Cardan
gimbal lock of the shoulders) and the legs straight, so every other model coordinate is zero in
the rest pose. ``make_bvh`` writes any channel values per frame.
"""

from __future__ import annotations

from functools import partial

import numpy as np

# name, parent, offset (x, y, z) in file axes
POSER_JOINTS = [
    ("hip", None, (0.0, 95.0, 0.0)),
    ("abdomen", "hip", (0.0, 10.0, -1.0)),
    ("chest", "abdomen", (0.0, 20.0, 0.0)),
    ("neck", "chest", (0.0, 18.0, 0.0)),
    ("head", "neck", (0.0, 8.0, 0.0)),
    ("lCollar", "chest", (3.0, 15.0, 0.0)),
    ("lShldr", "lCollar", (14.0, 0.0, 0.0)),
    ("lForeArm", "lShldr", (29.0, 0.0, 0.0)),
    ("lHand", "lForeArm", (25.0, 0.0, 0.0)),
    ("rCollar", "chest", (-3.0, 15.0, 0.0)),
    ("rShldr", "rCollar", (-14.0, 0.0, 0.0)),
    ("rForeArm", "rShldr", (-29.0, 0.0, 0.0)),
    ("rHand", "rForeArm", (-25.0, 0.0, 0.0)),
    ("lThigh", "hip", (9.0, -5.0, 0.0)),
    ("lShin", "lThigh", (0.0, -43.0, 0.0)),
    ("lFoot", "lShin", (0.0, -42.0, 0.0)),
    ("lToe", "lFoot", (0.0, -6.0, 14.0)),
    ("rThigh", "hip", (-9.0, -5.0, 0.0)),
    ("rShin", "rThigh", (0.0, -43.0, 0.0)),
    ("rFoot", "rShin", (0.0, -42.0, 0.0)),
    ("rToe", "rFoot", (0.0, -6.0, 14.0)),
]
END_SITES = {
    "head": (0.0, 20.0, 0.0),
    "lHand": (18.0, 0.0, 0.0),
    "rHand": (-18.0, 0.0, 0.0),
    "lToe": (0.0, 0.0, 7.0),
    "rToe": (0.0, 0.0, 7.0),
}
ROOT_POSITION = ("Xposition", "Yposition", "Zposition")


def joint_channels(order: str = "ZXY", joints=None) -> dict[str, tuple[str, ...]]:
    """Channels of every joint: the root has positions plus rotations in ``order``."""
    rot = tuple(f"{a}rotation" for a in order)
    return {
        name: (ROOT_POSITION + rot if parent is None else rot)
        for name, parent, _ in (joints or POSER_JOINTS)
    }


def make_bvh(
    frames: list[dict[str, dict[str, float]]],
    *,
    order: str = "ZXY",
    frame_time: float = 0.01,
    newline: str = "\n",
    indent: str = "\t",
    joints=None,
    end_sites=None,
) -> str:
    """BVH text with one motion line per frame; a frame maps joint -> {channel: value}.

    ``joints`` (name, parent, offset) and ``end_sites`` (joint -> offset) default to the
    Poser-style figure; :data:`DIALECTS` holds others.
    """
    joints = joints or POSER_JOINTS
    end_sites = END_SITES if end_sites is None else end_sites
    channels = joint_channels(order, joints)
    children: dict[str | None, list[str]] = {}
    for name, parent, _ in joints:
        children.setdefault(parent, []).append(name)
    offsets = {name: off for name, _, off in joints}
    lines = ["HIERARCHY"]
    order_in_file = []

    def emit(name, depth, root=False):
        order_in_file.append(name)
        pad = indent * depth
        lines.append(f"{pad}{'ROOT' if root else 'JOINT'} {name}")
        lines.append(f"{pad}{{")
        off = (0.0, 0.0, 0.0) if root else offsets[name]
        lines.append(f"{pad}{indent}OFFSET {off[0]:.5f} {off[1]:.5f} {off[2]:.5f}")
        lines.append(f"{pad}{indent}CHANNELS {len(channels[name])} {' '.join(channels[name])}")
        for child in children.get(name, []):
            emit(child, depth + 1)
        if name in end_sites:
            e = end_sites[name]
            lines.extend(
                [
                    f"{pad}{indent}End Site",
                    f"{pad}{indent}{{",
                    f"{pad}{indent * 2}OFFSET {e[0]:.5f} {e[1]:.5f} {e[2]:.5f}",
                    f"{pad}{indent}}}",
                ]
            )
        lines.append(f"{pad}}}")

    emit(joints[0][0], 0, root=True)
    lines += ["MOTION", f"Frames: {len(frames)}", f"Frame Time: {frame_time:.6f}"]
    for frame in frames:
        values = []
        for name in order_in_file:
            off = offsets[name]
            for ch in channels[name]:
                default = off[ROOT_POSITION.index(ch)] if ch in ROOT_POSITION else 0.0
                values.append(frame.get(name, {}).get(ch, default))
        lines.append(" ".join(f"{v:.8f}" for v in values))
    return newline.join(lines) + newline


def euler_for_order(rotation: np.ndarray, order: str) -> dict[str, float]:
    """Intrinsic Euler angles (degrees) in the BVH channel ``order`` for a rotation (3, 3)."""
    from scipy.spatial.transform import Rotation

    angles = Rotation.from_matrix(rotation).as_euler(order.upper(), degrees=True)
    return {f"{axis}rotation": float(a) for axis, a in zip(order.upper(), angles, strict=True)}


# --------------------------------------------------------------------------------------------
# Other BVH dialects, on the same geometry as the Poser figure (cm, y up, facing +z, left +x)
# --------------------------------------------------------------------------------------------


def _legs(hip, knee, ankle, toe, parent, prefix="", hip_joint=None):
    """Both legs: optional zero-length hip joint, then hip, knee, ankle, toe (toe may be None)."""
    out = []
    for side, sx in (("Left", 1.0), ("Right", -1.0)):
        up = parent
        if hip_joint:
            out.append((prefix + hip_joint.format(s=side[0]), parent, (0.0, 0.0, 0.0)))
            up = prefix + hip_joint.format(s=side[0])
        names = [prefix + n.format(side=side) for n in (hip, knee, ankle)]
        out += [
            (names[0], up, (sx * 9.0, -5.0, 0.0)),
            (names[1], names[0], (0.0, -43.0, 0.0)),
            (names[2], names[1], (0.0, -42.0, 0.0)),
        ]
        if toe:
            out.append((prefix + toe.format(side=side), names[2], (0.0, -6.0, 14.0)))
    return out


def _step(d, sx, hanging):
    """Offset of a limb bone of length d: down when the arms hang, sideways in a T-pose."""
    return (0.0, -d, 0.0) if hanging else (sx * d, 0.0, 0.0)


def _arms(collar, shoulder, elbow, wrist, parent, hanging=False, prefix=""):
    out = []
    for side, sx in (("Left", 1.0), ("Right", -1.0)):
        n = [prefix + x.format(side=side, s=side[0]) for x in (collar, shoulder, elbow, wrist)]
        step = partial(_step, sx=sx, hanging=hanging)
        out += [
            (n[0], parent, (sx * 3.0, 15.0, 0.0)),
            (n[1], n[0], (sx * 14.0, 0.0, 0.0)),
            (n[2], n[1], step(29.0)),
            (n[3], n[2], step(25.0)),
        ]
    return out


def _fingers(wrist, chain, parent_of_thumb=True, hanging=False, prefix="", thumb="{s}Thumb"):
    """Finger joints below each wrist: ``chain`` of names (8 cm, then 2 cm each) and a thumb."""
    out = []
    for side, sx in (("Left", 1.0), ("Right", -1.0)):
        step = partial(_step, sx=sx, hanging=hanging)
        up = prefix + wrist.format(side=side)
        for k, name in enumerate(chain):
            full = prefix + name.format(side=side, s=side[0])
            out.append((full, up, step(8.0 if k == 0 else 2.0)))
            up = full
        if parent_of_thumb:
            out.append(
                (
                    prefix + thumb.format(s=side[0], side=side),
                    prefix + wrist.format(side=side),
                    (sx * 3.0, 0.0, 3.0),
                )
            )
    return out


def _cmu(hands="index", toes="ToeBase"):
    """CMU, name set LeftUpLeg/LeftLeg/LeftFoot, LowerBack/Spine/Spine1/Neck/Neck1/Head."""
    joints = [("Hips", None, (0.0, 95.0, 0.0))]
    joints += _legs(
        "{side}UpLeg",
        "{side}Leg",
        "{side}Foot",
        toes and "{side}" + toes,
        "Hips",
        hip_joint="{s}HipJoint",
    )
    joints += [
        ("LowerBack", "Hips", (0.0, 10.0, -1.0)),
        ("Spine", "LowerBack", (0.0, 10.0, 0.0)),
        ("Spine1", "Spine", (0.0, 10.0, 0.0)),
        ("Neck", "Spine1", (0.0, 9.0, 0.0)),
        ("Neck1", "Neck", (0.0, 9.0, 0.0)),
        ("Head", "Neck1", (0.0, 8.0, 0.0)),
    ]
    joints += _arms("{side}Shoulder", "{side}Arm", "{side}ForeArm", "{side}Hand", "Spine1")
    ends = {"Head": (0.0, 20.0, 0.0)}
    if toes:
        ends.update({f"Left{toes}": (0.0, 0.0, 7.0), f"Right{toes}": (0.0, 0.0, 7.0)})
    if hands == "index":
        joints += _fingers("{side}Hand", ["{side}FingerBase", "{side}HandIndex1"], thumb="{s}Thumb")
        ends.update({"LeftHandIndex1": (4.0, 0.0, 0.0), "RightHandIndex1": (-4.0, 0.0, 0.0)})
    elif hands == "lfingers":
        joints += _fingers("{side}Hand", ["{s}Fingers"], thumb="{s}Thumb")
        ends.update({"LFingers": (10.0, 0.0, 0.0), "RFingers": (-10.0, 0.0, 0.0)})
    elif hands == "thumb_only":
        joints += _fingers("{side}Hand", [], thumb="{s}Thumb")
    for side in ("L", "R"):
        if hands in ("index", "lfingers", "thumb_only"):
            ends[f"{side}Thumb"] = ((3.0 if side == "L" else -3.0), 0.0, 0.0)
    return joints, ends


def _hipknee(chest2=True, hands="LFingers", lowerneck=True):
    """CMU, name set LeftHip/LeftKnee/LeftAnkle/LeftToe, lowerback/Chest(/Chest2), arms hanging."""
    joints = [("Hips", None, (0.0, 95.0, 0.0))]
    joints += _legs("{side}Hip", "{side}Knee", "{side}Ankle", "{side}Toe", "Hips")
    joints += [("lowerback", "Hips", (0.0, 10.0, -1.0))]
    if chest2:
        joints += [("Chest", "lowerback", (0.0, 10.0, 0.0)), ("Chest2", "Chest", (0.0, 10.0, 0.0))]
        top = "Chest2"
    else:
        joints += [("Chest", "lowerback", (0.0, 20.0, 0.0))]
        top = "Chest"
    if lowerneck:
        joints += [("lowerneck", top, (0.0, 9.0, 0.0)), ("Neck", "lowerneck", (0.0, 9.0, 0.0))]
    else:
        joints += [("Neck", top, (0.0, 18.0, 0.0))]
    joints += [("Head", "Neck", (0.0, 8.0, 0.0))]
    joints += _arms(
        "{side}Collar", "{side}Shoulder", "{side}Elbow", "{side}Wrist", top, hanging=True
    )
    ends = {"Head": (0.0, 20.0, 0.0), "LeftToe": (0.0, 0.0, 7.0), "RightToe": (0.0, 0.0, 7.0)}
    if hands == "LFingers":
        joints += _fingers("{side}Wrist", ["{s}Fingers"], hanging=True, thumb="{s}Thumb")
        ends.update({"LFingers": (0.0, -10.0, 0.0), "RFingers": (0.0, -10.0, 0.0)})
        ends.update({"LThumb": (0.0, -3.0, 0.0), "RThumb": (0.0, -3.0, 0.0)})
    elif hands == "lhand":
        for side in ("l", "r"):
            wrist = "LeftWrist" if side == "l" else "RightWrist"
            joints.append((f"{side}hand", wrist, (0.0, -8.0, 0.0)))
            ends[f"{side}hand"] = (0.0, -10.0, 0.0)
    return joints, ends


def _mixamo(prefix="mixamorig:"):
    p = prefix
    joints = [(p + "Hips", None, (0.0, 95.0, 0.0))]
    joints += _legs("{side}UpLeg", "{side}Leg", "{side}Foot", "{side}ToeBase", p + "Hips", prefix=p)
    for side in ("Left", "Right"):
        joints.append((f"{p}{side}Toe_End", f"{p}{side}ToeBase", (0.0, 0.0, 7.0)))
    joints += [
        (p + "Spine", p + "Hips", (0.0, 10.0, -1.0)),
        (p + "Spine1", p + "Spine", (0.0, 10.0, 0.0)),
        (p + "Spine2", p + "Spine1", (0.0, 10.0, 0.0)),
        (p + "Neck", p + "Spine2", (0.0, 18.0, 0.0)),
        (p + "Head", p + "Neck", (0.0, 8.0, 0.0)),
        (p + "HeadTop_End", p + "Head", (0.0, 20.0, 0.0)),
    ]
    joints += _arms(
        "{side}Shoulder", "{side}Arm", "{side}ForeArm", "{side}Hand", p + "Spine2", prefix=p
    )
    joints += _fingers(
        "{side}Hand",
        [f"{{side}}HandMiddle{k}" for k in (1, 2, 3, 4)],
        prefix=p,
        thumb="{side}HandThumb1",
    )
    ends = {p + "HeadTop_End": (0.0, 1.0, 0.0)}
    for side, sx in (("Left", 1.0), ("Right", -1.0)):
        ends[f"{p}{side}Toe_End"] = (0.0, 0.0, 1.0)
        ends[f"{p}{side}HandMiddle4"] = (sx * 1.0, 0.0, 0.0)
        ends[f"{p}{side}HandThumb1"] = (sx * 3.0, 0.0, 0.0)
    return joints, ends


def _poser():
    return POSER_JOINTS, END_SITES


#: Dialect -> (joints, end sites, preset that reads it, knee joints {side: name}, landmarks
#: the file lacks, arms hanging in the rest pose).
DIALECTS = {
    "poser": (*_poser(), "poser", {"left": "lShin", "right": "rShin"}, (), False),
    "cmu_index_thumb": (*_cmu("index"), "cmu", {"left": "LeftLeg", "right": "RightLeg"}, (), False),
    "cmu_lfingers_lthumb": (
        *_cmu("lfingers"),
        "cmu",
        {"left": "LeftLeg", "right": "RightLeg"},
        (),
        False,
    ),
    "cmu_toe": (
        *_cmu("index", toes="Toe"),
        "cmu",
        {"left": "LeftLeg", "right": "RightLeg"},
        (),
        False,
    ),
    "cmu_thumb_only_no_toes": (
        *_cmu("thumb_only", toes=None),
        "cmu",
        {"left": "LeftLeg", "right": "RightLeg"},
        ("left_hand_tip", "right_hand_tip", "left_toe_tip", "right_toe_tip"),
        False,
    ),
    "cmu_hipknee_chest2": (
        *_hipknee(),
        "cmu_hipknee",
        {"left": "LeftKnee", "right": "RightKnee"},
        (),
        True,
    ),
    "cmu_hipknee_chest_lhand": (
        *_hipknee(chest2=False, hands="lhand", lowerneck=False),
        "cmu_hipknee",
        {"left": "LeftKnee", "right": "RightKnee"},
        (),
        True,
    ),
    "cmu_hipknee_no_hands": (
        *_hipknee(hands="none"),
        "cmu_hipknee",
        {"left": "LeftKnee", "right": "RightKnee"},
        ("left_hand_tip", "right_hand_tip"),  # wrists without end sites
        True,
    ),
    "mixamo": (
        *_mixamo(),
        "mixamo",
        {"left": "mixamorig:LeftLeg", "right": "mixamorig:RightLeg"},
        (),
        False,
    ),
    "mixamo_no_prefix": (
        *_mixamo(""),
        "mixamo",
        {"left": "LeftLeg", "right": "RightLeg"},
        (),
        False,
    ),
}
