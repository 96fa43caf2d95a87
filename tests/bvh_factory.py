"""Hand-written BVH skeletons for tests: a Poser-style figure, y up, facing +z, left = +x.

Offsets are in centimetres. Arms stand in a T-pose (shoulder adduction -90 degrees, the Cardan
gimbal lock of the shoulders) and the legs straight, so every other model coordinate is zero in
the rest pose. ``make_bvh`` writes any channel values per frame.
"""

from __future__ import annotations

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


def joint_channels(order: str = "ZXY") -> dict[str, tuple[str, ...]]:
    """Channels of every joint: the root has positions plus rotations in ``order``."""
    rot = tuple(f"{a}rotation" for a in order)
    return {
        name: (ROOT_POSITION + rot if parent is None else rot) for name, parent, _ in POSER_JOINTS
    }


def make_bvh(
    frames: list[dict[str, dict[str, float]]],
    *,
    order: str = "ZXY",
    frame_time: float = 0.01,
    newline: str = "\n",
    indent: str = "\t",
) -> str:
    """BVH text with one motion line per frame; a frame maps joint -> {channel: value}."""
    channels = joint_channels(order)
    children: dict[str | None, list[str]] = {}
    for name, parent, _ in POSER_JOINTS:
        children.setdefault(parent, []).append(name)
    offsets = {name: off for name, _, off in POSER_JOINTS}
    lines = ["HIERARCHY"]

    def emit(name, depth, root=False):
        pad = indent * depth
        lines.append(f"{pad}{'ROOT' if root else 'JOINT'} {name}")
        lines.append(f"{pad}{{")
        off = (0.0, 0.0, 0.0) if root else offsets[name]
        lines.append(f"{pad}{indent}OFFSET {off[0]:.5f} {off[1]:.5f} {off[2]:.5f}")
        lines.append(f"{pad}{indent}CHANNELS {len(channels[name])} {' '.join(channels[name])}")
        for child in children.get(name, []):
            emit(child, depth + 1)
        if name in END_SITES:
            e = END_SITES[name]
            lines.extend(
                [
                    f"{pad}{indent}End Site",
                    f"{pad}{indent}{{",
                    f"{pad}{indent * 2}OFFSET {e[0]:.5f} {e[1]:.5f} {e[2]:.5f}",
                    f"{pad}{indent}}}",
                ]
            )
        lines.append(f"{pad}}}")

    emit("hip", 0, root=True)
    lines += ["MOTION", f"Frames: {len(frames)}", f"Frame Time: {frame_time:.6f}"]
    for frame in frames:
        values = []
        for name, _, off in POSER_JOINTS:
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
