"""Writing model coordinates as a BVH file, with a skeleton made from the model's geometry.

The written skeleton has one BVH joint per model joint, named after it (root ``pelvis`` at the
mid-hip point), with end sites at the head vertex, the hand tips and the toes. Its rest pose is
the model's q = 0 pose, so every local BVH rotation is the joint's relative rotation expressed
in the file's axes (y up, facing +z, x to the left) and the preset ``aclmoments`` reads the file
back to the same coordinates. Lengths are written in centimetres.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .. import conventions as cv
from ..physics.bodymodel import BodyGeometry
from .io import write_text_atomic
from .pose import file_to_model_axes

UNIT_M = 0.01  # one file unit
CHANNEL_ORDER = "ZXY"
#: Segment -> its end-site offset (in the segment frame, model axes) taken from the geometry.
_END_SITES = ("head", "left_hand", "right_hand", "left_foot", "right_foot")


def _end_offset(seg: str, geometry: BodyGeometry) -> np.ndarray:
    if seg.endswith("_foot"):
        toe = geometry.foot_points[f"{seg.removesuffix('_foot')}_toe"].copy()
        toe[1] = 0.0  # the toe lies straight ahead of the ankle in the foot frame
        return toe
    return geometry.segment_axes[seg]


def bvh_text(
    time_step_s: float, q: np.ndarray, geometry: BodyGeometry, *, decimals: int = 6
) -> str:
    """BVH text for the coordinates ``q`` (N, n) in :data:`cv.COORDINATES` order."""
    a = file_to_model_axes("+y", "+z")  # p_model = a @ p_file
    q = np.asarray(q, float)
    names = list(cv.COORDINATES)
    children: dict[str, list[str]] = {}
    for joint, (parent, _) in cv.JOINTS.items():
        children.setdefault(parent, []).append(joint)
    lines = ["HIERARCHY"]
    order: list[str] = []

    def vec(v):
        v = (a.T @ np.asarray(v, float)) / UNIT_M
        return " ".join(f"{x:.{decimals}f}" for x in v)

    rot_channels = " ".join(f"{c}rotation" for c in CHANNEL_ORDER)

    def emit(joint: str | None, depth: int) -> None:
        pad = "\t" * depth
        seg = "pelvis" if joint is None else cv.JOINTS[joint][1]
        name = "pelvis" if joint is None else joint
        order.append(name)
        if joint is None:
            lines.extend(
                [
                    f"ROOT {name}",
                    "{",
                    "\tOFFSET 0 0 0",
                    f"\tCHANNELS 6 Xposition Yposition Zposition {rot_channels}",
                ]
            )
        else:
            lines.extend(
                [
                    f"{pad}JOINT {name}",
                    f"{pad}{{",
                    f"{pad}\tOFFSET {vec(geometry.joint_centres[joint])}",
                    f"{pad}\tCHANNELS 3 {rot_channels}",
                ]
            )
        for child in children.get(seg, []):
            emit(child, depth + 1)
        if seg in _END_SITES:
            lines.extend(
                [
                    f"{pad}\tEnd Site",
                    f"{pad}\t{{",
                    f"{pad}\t\tOFFSET {vec(_end_offset(seg, geometry))}",
                    f"{pad}\t}}",
                ]
            )
        lines.append(f"{pad}}}")

    emit(None, 0)
    columns = []
    pelvis = q[:, [names.index(c) for c in cv.ROOT_TRANSLATIONS]]
    columns.append((pelvis @ a) / UNIT_M)  # a.T @ p for each row
    for name in order:
        if name == "pelvis":
            idx = [names.index(c) for c, _ in cv.ROOT_ROTATIONS]
            rel = cv.root_rotation(q[:, idx])
        else:
            idx = [names.index(c) for c, _ in cv.JOINT_HINGES[name]]
            rel = cv.joint_rotation(name, q[:, idx])
        file_rot = a.T @ rel @ a
        columns.append(Rotation.from_matrix(file_rot).as_euler(CHANNEL_ORDER, degrees=True))
    motion = np.concatenate(columns, axis=1)
    lines += ["MOTION", f"Frames: {len(q)}", f"Frame Time: {time_step_s:.9f}"]
    lines += [" ".join(f"{x:.{decimals}f}" for x in row) for row in motion]
    return "\n".join(lines) + "\n"


def write_bvh(
    path: str | Path,
    time_step_s: float,
    q: np.ndarray,
    geometry: BodyGeometry,
    *,
    decimals: int = 6,
) -> None:
    """Write :func:`bvh_text` to ``path`` atomically."""
    write_text_atomic(bvh_text(time_step_s, q, geometry, decimals=decimals), path)
