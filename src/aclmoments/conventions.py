"""Frames, joints, coordinates and sign conventions: the one place that defines them.

World frame
    Right-handed, z up. Pose files with another up axis are rotated on import.

Segment frames
    In the rest pose (upright, arms hanging, feet flat) every segment frame is aligned with the
    world: x anterior, y left, z up. The origin of a segment is its proximal joint centre; the
    pelvis origin is the mid-point of the two hip joint centres.

Joint angles
    The rotation of the distal segment relative to the proximal one, ``R_rel = R_prox.T @ R_dist``,
    is decomposed as an intrinsic Cardan sequence: first about the proximal segment's
    medio-lateral axis (y, flexion), then about the floating antero-posterior axis (x,
    ab/adduction), then about the distal segment's longitudinal axis (z, axial rotation), the joint
    coordinate system of Grood and Suntay. Each hinge's axis direction is chosen per side so that a
    positive coordinate is the positive clinical angle on both sides:

    ======== ============================== =========================================
    joint    coordinates (positive)         hinge axes, left side / right side
    ======== ============================== =========================================
    hip      flexion, adduction, int_rot    (-y, -x, -z) / (-y, +x, +z)
    knee     flexion, valgus, int_rotation  (+y, +x, -z) / (+y, -x, +z)
    ankle    dorsiflexion, inversion, int   (-y, -x, -z) / (-y, +x, +z)
    shoulder flexion, adduction, int_rot    (-y, -x, -z) / (-y, +x, +z)
    elbow    flexion, adduction, int_rot    (-y, -x, -z) / (-y, +x, +z)
    wrist    flexion, adduction, int_rot    (-y, -x, -z) / (-y, +x, +z)
    lumbar   flexion, lateral_bending (to   (+y, -x, +z)
    thoracic the left), axial_rotation (to
    neck     the left)
    ======== ============================== =========================================

    Moments are those of the proximal segment on the distal one; a positive moment acts to
    increase the coordinate of the same name.

Root
    Three slides ``pelvis_x``, ``pelvis_y``, ``pelvis_z`` (world axes, metres, position of the
    pelvis origin), then three hinges with yaw first: ``pelvis_rotation`` (about world z, turning
    to the left +), ``pelvis_tilt`` (about the rotated y axis, anterior tilt +),
    ``pelvis_list`` (about the twice-rotated x axis, right side down +). So the pelvis orientation
    is ``Rz(rotation) @ Ry(tilt) @ Rx(list)``.

OpenSim's ground frame
    x forward, y up, z to the right. A vector in it maps to the world by the proper rotation
    :data:`OPENSIM_TO_WORLD`: x_world = x_OpenSim, y_world = -z_OpenSim, z_world = y_OpenSim
    (and back by its transpose). OpenSim body frames in the model's default pose (every
    coordinate zero: upright, arms hanging) are aligned with ground for the models in use.

Heading frame (for reporting ground reaction forces)
    Vertical is world z; anterior is the horizontal direction of travel at initial contact;
    medial points from the injured foot toward the body's midline.
"""

from __future__ import annotations

import math

import numpy as np

SIDES = ("left", "right")
#: Standard gravity (m/s^2): body weight is M G_M_S2, the ground truth's and the
#: models' gravity is (0, 0, -G_M_S2).
G_M_S2 = 9.81
#: The gravity vector (m/s^2, world frame, z up).
GRAVITY_M_S2 = np.array([0.0, 0.0, -G_M_S2])

#: Model segments in topological order (every parent before its children).
SEGMENTS = (
    "pelvis",
    "middle_trunk",
    "upper_trunk",
    "head",
    "left_thigh",
    "left_shank",
    "left_foot",
    "right_thigh",
    "right_shank",
    "right_foot",
    "left_upper_arm",
    "left_forearm",
    "left_hand",
    "right_upper_arm",
    "right_forearm",
    "right_hand",
)

#: Model joints: name -> (parent segment, child segment). The child's origin is the joint centre.
JOINTS = {
    "lumbar": ("pelvis", "middle_trunk"),
    "thoracic": ("middle_trunk", "upper_trunk"),
    "neck": ("upper_trunk", "head"),
    **{
        f"{side}_{joint}": (
            parent if parent in ("pelvis", "upper_trunk") else f"{side}_{parent}",
            f"{side}_{child}",
        )
        for side in SIDES
        for joint, parent, child in (
            ("hip", "pelvis", "thigh"),
            ("knee", "thigh", "shank"),
            ("ankle", "shank", "foot"),
            ("shoulder", "upper_trunk", "upper_arm"),
            ("elbow", "upper_arm", "forearm"),
            ("wrist", "forearm", "hand"),
        )
    },
}

#: Segment -> point that, with the segment's origin, gives its longitudinal direction at rest.
SEGMENT_DISTAL_POINT = {
    "middle_trunk": "thoracic",
    "upper_trunk": "neck",
    "head": "head_vertex",
    **{
        f"{side}_{seg}": f"{side}_{point}"
        for side in SIDES
        for seg, point in (
            ("thigh", "knee"),
            ("shank", "ankle"),
            ("foot", "toe_tip"),
            ("upper_arm", "elbow"),
            ("forearm", "wrist"),
            ("hand", "hand_tip"),
        )
    },
}

#: Parent segment of every segment ("world" for the pelvis).
SEGMENT_PARENT = {"pelvis": "world", **{child: parent for parent, child in JOINTS.values()}}

#: Joint whose centre is each segment's origin (None for the pelvis: the mid-hip point).
SEGMENT_PROXIMAL_JOINT = {"pelvis": None, **{child: j for j, (_, child) in JOINTS.items()}}

_MIDLINE_AXES = (
    ("flexion", (0, 1, 0)),
    ("lateral_bending", (-1, 0, 0)),
    ("axial_rotation", (0, 0, 1)),
)

_LIMB_AXES_LEFT = {
    "hip": (("flexion", (0, -1, 0)), ("adduction", (-1, 0, 0)), ("int_rotation", (0, 0, -1))),
    "knee": (("flexion", (0, 1, 0)), ("valgus", (1, 0, 0)), ("int_rotation", (0, 0, -1))),
    "ankle": (
        ("dorsiflexion", (0, -1, 0)),
        ("inversion", (-1, 0, 0)),
        ("int_rotation", (0, 0, -1)),
    ),
    "shoulder": (("flexion", (0, -1, 0)), ("adduction", (-1, 0, 0)), ("int_rotation", (0, 0, -1))),
    "elbow": (("flexion", (0, -1, 0)), ("adduction", (-1, 0, 0)), ("int_rotation", (0, 0, -1))),
    "wrist": (("flexion", (0, -1, 0)), ("adduction", (-1, 0, 0)), ("int_rotation", (0, 0, -1))),
}


def _mirror(axis: tuple[int, int, int]) -> tuple[int, int, int]:
    """Axis of the right side from the left one: mirror in the sagittal plane (y -> -y) and,
    since a rotation axis is a pseudo-vector, negate: x and z flip, y stays."""
    return (-axis[0], axis[1], -axis[2])


def _joint_axes() -> dict[str, tuple[tuple[str, np.ndarray], ...]]:
    axes = {}
    for joint in ("lumbar", "thoracic", "neck"):
        axes[joint] = tuple((f"{joint}_{name}", np.array(a, float)) for name, a in _MIDLINE_AXES)
    for side in SIDES:
        for joint, hinges in _LIMB_AXES_LEFT.items():
            axes[f"{side}_{joint}"] = tuple(
                (f"{side}_{joint}_{name}", np.array(a if side == "left" else _mirror(a), float))
                for name, a in hinges
            )
    return axes


#: For every joint, its three hinges in Cardan order: (coordinate name, unit axis in the
#: proximal frame for the first hinge, in the floating frames for the others).
JOINT_HINGES = _joint_axes()

ROOT_TRANSLATIONS = ("pelvis_x", "pelvis_y", "pelvis_z")
ROOT_ROTATIONS = (
    ("pelvis_rotation", np.array([0.0, 0.0, 1.0])),
    ("pelvis_tilt", np.array([0.0, 1.0, 0.0])),
    ("pelvis_list", np.array([1.0, 0.0, 0.0])),
)

#: Every rotational coordinate of the model, in the order of the generalised coordinates.
ANGLE_COORDINATES = tuple(name for name, _ in ROOT_ROTATIONS) + tuple(
    name for joint in JOINTS for name, _ in JOINT_HINGES[joint]
)

#: Every generalised coordinate (root translations first).
COORDINATES = ROOT_TRANSLATIONS + ANGLE_COORDINATES


#: ``v_world = OPENSIM_TO_WORLD @ v_opensim`` (OpenSim ground: x forward, y up, z right).
OPENSIM_TO_WORLD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def opensim_to_world(vectors: np.ndarray) -> np.ndarray:
    """Vectors (..., 3) in OpenSim's ground axes -> the world's (z up)."""
    return np.asarray(vectors, float) @ OPENSIM_TO_WORLD.T


def world_to_opensim(vectors: np.ndarray) -> np.ndarray:
    """Vectors (..., 3) in the world's axes (z up) -> OpenSim's ground axes (y up)."""
    return np.asarray(vectors, float) @ OPENSIM_TO_WORLD


def coordinate_unit(coord: str) -> str:
    """'m' for the root translations, 'rad' for every other coordinate."""
    return "m" if coord in ROOT_TRANSLATIONS else "rad"


# --------------------------------------------------------------------------------------------
# Rotations
# --------------------------------------------------------------------------------------------


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` over the last axis of (..., 3) arrays: the arithmetic of ``numpy.cross``
    (each component ``a_i b_j - a_j b_i``, rounded the same) without its axis handling, which
    costs tens of microseconds per call on single vectors (the truth solver's inner loop)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.ndim == 1 and b.ndim == 1:
        return np.array(
            [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        )
    return np.stack(
        [
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ],
        axis=-1,
    )


def axis_rotation(axis: np.ndarray, angle_rad: np.ndarray) -> np.ndarray:
    """Rotation matrices about a fixed unit ``axis`` (3,) by ``angle_rad`` (...,): (..., 3, 3)."""
    axis = np.asarray(axis, float)
    angle = np.asarray(angle_rad, float)
    c, s = np.cos(angle)[..., None, None], np.sin(angle)[..., None, None]
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def elementary_rotation(axis: str, angle_rad: np.ndarray) -> np.ndarray:
    """Rotation about the coordinate axis 'x', 'y' or 'z': (..., 3, 3). A single angle takes
    :func:`_elementary_rotation_scalar` (the same arithmetic, without NumPy's per-call cost
    on a 3 x 3 result: a ground-truth solve builds tens of thousands of them)."""
    if np.ndim(angle_rad) == 0:
        return _elementary_rotation_scalar(axis, float(angle_rad))
    return axis_rotation(np.eye(3)["xyz".index(axis)], angle_rad)


def _elementary_rotation_scalar(axis: str, angle_rad: float) -> np.ndarray:
    """:func:`axis_rotation` of a coordinate axis by one angle, term by term as it computes
    ``I + sin K + (1 - cos) K K``: the diagonal entries in the plane of rotation are
    ``1 - (1 - cos)``, the others ``+-sin``, 0 and 1, so the result is the same to the bit."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    d = 1.0 - (1.0 - c)
    if axis == "z":
        rows = ((d, -s, 0.0), (s, d, 0.0), (0.0, 0.0, 1.0))
    elif axis == "y":
        rows = ((d, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, d))
    elif axis == "x":
        rows = ((1.0, 0.0, 0.0), (0.0, d, -s), (0.0, s, d))
    else:
        raise ValueError(f"unknown axis {axis!r} (x, y or z)")
    return np.array(rows)


def cardan_yxz(rotation: np.ndarray) -> np.ndarray:
    """Intrinsic y-x-z angles (a, b, c) with ``R = Ry(a) @ Rx(b) @ Rz(c)``.

    ``rotation`` (..., 3, 3) -> (..., 3) radians; b in [-pi/2, pi/2], a and c in (-pi, pi].
    Gimbal lock is at |b| = pi/2; callers flag |b| close to it.
    """
    r = np.asarray(rotation, float)
    b = np.arcsin(np.clip(-r[..., 1, 2], -1.0, 1.0))
    a = np.arctan2(r[..., 0, 2], r[..., 2, 2])
    c = np.arctan2(r[..., 1, 0], r[..., 1, 1])
    return np.stack([a, b, c], axis=-1)


def cardan_zyx(rotation: np.ndarray) -> np.ndarray:
    """Intrinsic z-y-x angles (a, b, c) with ``R = Rz(a) @ Ry(b) @ Rx(c)``: (..., 3) radians."""
    r = np.asarray(rotation, float)
    b = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    a = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    c = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    return np.stack([a, b, c], axis=-1)


def joint_rotation(joint: str, angles_rad: np.ndarray) -> np.ndarray:
    """Relative rotation ``R_prox.T @ R_dist`` of ``joint`` from its three coordinates.

    ``angles_rad`` (..., 3) in the joint's Cardan order -> (..., 3, 3).
    """
    angles = np.asarray(angles_rad, float)
    out = None
    for i, (_, axis) in enumerate(JOINT_HINGES[joint]):
        r = axis_rotation(axis, angles[..., i])
        out = r if out is None else out @ r
    return out


def joint_angles(joint: str, rotation: np.ndarray) -> np.ndarray:
    """Inverse of :func:`joint_rotation`: the joint's three coordinates (..., 3), radians.

    Every hinge axis is a signed coordinate axis (y, x, z in that order), so the signed Cardan
    y-x-z angles of the relative rotation are the coordinates times the axis signs.
    """
    signs = np.array([axis[k] for k, (_, axis) in zip((1, 0, 2), JOINT_HINGES[joint], strict=True)])
    return cardan_yxz(rotation) * signs


def root_rotation(angles_rad: np.ndarray) -> np.ndarray:
    """Pelvis orientation in the world from (rotation, tilt, list) (..., 3): (..., 3, 3)."""
    angles = np.asarray(angles_rad, float)
    return (
        elementary_rotation("z", angles[..., 0])
        @ elementary_rotation("y", angles[..., 1])
        @ elementary_rotation("x", angles[..., 2])
    )


def root_angles(rotation: np.ndarray) -> np.ndarray:
    """Inverse of :func:`root_rotation`: (rotation, tilt, list) (..., 3), radians."""
    return cardan_zyx(rotation)


def minimal_rotation(from_dir: np.ndarray, to_dir: np.ndarray) -> np.ndarray:
    """The smallest rotation taking unit direction ``from_dir`` onto ``to_dir`` (3, 3).

    Raises ValueError when the directions are opposite (the rotation is not unique).
    """
    a = np.asarray(from_dir, float) / np.linalg.norm(from_dir)
    b = np.asarray(to_dir, float) / np.linalg.norm(to_dir)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    if c < -1.0 + 1e-9:
        raise ValueError(f"directions {a} and {b} are opposite: no unique minimal rotation")
    k = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return np.eye(3) + k + (k @ k) / (1.0 + c)


# --------------------------------------------------------------------------------------------
# Published joint moments: convention, projection frame, normalisation
# --------------------------------------------------------------------------------------------

#: Moment conventions: column tag and description.
MOMENT_CONVENTIONS = {
    "external": (
        "ext",
        "external moment (the load of the environment on the joint): positive loads the joint "
        "toward the positive angle, e.g. external knee abduction moment + = valgus loading, "
        "external knee internal-rotation moment + = internal-rotation loading, external ankle "
        "inversion moment + = inversion loading, external knee flexion moment + = flexion "
        "loading, external ankle dorsiflexion moment + = dorsiflexion loading",
    ),
    "internal": (
        "int",
        "internal (net muscle) moment of the proximal segment on the distal one: positive acts "
        "to increase the angle of the same name",
    ),
}

#: Projection frames of the joint moment vector.
MOMENT_FRAMES = {
    "jcs": "joint coordinate system (Grood and Suntay): the moment vector projected on the "
    "proximal segment's medio-lateral axis, the floating axis and the distal segment's long "
    "axis (the hinges' generalised forces)",
    "distal": "the distal segment's frame: the moment vector's components on its medio-lateral, "
    "antero-posterior and long axes, signed as the angles",
}

#: Display names of the knee and ankle moment axes in the external convention.
EXTERNAL_AXIS_NAMES = {
    "knee_flexion": "knee flexion",
    "knee_valgus": "knee abduction (valgus)",
    "knee_int_rotation": "knee internal rotation",
    "ankle_dorsiflexion": "ankle dorsiflexion",
    "ankle_inversion": "ankle inversion",
    "ankle_int_rotation": "ankle internal rotation",
}


def moment_tag(convention: str) -> str:
    """'ext' or 'int': the tag of a convention in column names (``..._ext_Nm``)."""
    if convention not in MOMENT_CONVENTIONS:
        raise ValueError(
            f"unknown moment convention {convention!r}; use one of {sorted(MOMENT_CONVENTIONS)}"
        )
    return MOMENT_CONVENTIONS[convention][0]


def moment_columns(coord: str, convention: str) -> dict[str, str]:
    """Column names of one published moment: unit -> column (N m, N m/kg, % BW x height)."""
    tag = moment_tag(convention)
    return {
        "Nm": f"{coord}_{tag}_Nm",
        "Nm_kg": f"{coord}_{tag}_Nm_kg",
        "pct_BWh": f"{coord}_{tag}_pct_BWh",
    }


_MOMENT_UNITS = ("_Nm_kg", "_pct_BWh", "_Nm")


def band_columns(column: str) -> tuple[str, str]:
    """The COP-sensitivity band of a published moment column: ``{coord}_ext_Nm`` ->
    (``{coord}_ext_cop_lo_Nm``, ``{coord}_ext_cop_hi_Nm``) (the unit stays last)."""
    unit = next(u for u in _MOMENT_UNITS if column.endswith(u))
    stem = column.removesuffix(unit)
    return f"{stem}_cop_lo{unit}", f"{stem}_cop_hi{unit}"


def calibrated_column(column: str, pct: int) -> str:
    """The calibrated band's percentile ``pct`` of a published moment column in N m:
    ``right_knee_valgus_ext_Nm`` -> ``right_knee_valgus_ext_cal_p05_Nm``."""
    if not column.endswith("_Nm"):
        raise ValueError(f"not a moment column in N m: {column!r}")
    return f"{column.removesuffix('_Nm')}_cal_p{pct:02d}_Nm"


def moment_label(coord: str, convention: str, frame: str, unit: str = "N m") -> str:
    """Axis label of a published moment, e.g. 'external knee abduction (valgus) moment
    (+ valgus loading, JCS), N m'."""
    tag = moment_tag(convention)
    key = next((k for k in EXTERNAL_AXIS_NAMES if coord.endswith(k)), None)
    name = EXTERNAL_AXIS_NAMES.get(key, coord.replace("_", " "))
    kind = "external" if tag == "ext" else "internal"
    frame_name = {"jcs": "JCS", "distal": "distal frame"}.get(frame, frame)
    return f"{kind} {name} moment ({frame_name}), {unit}"


def _frame_projection(joint: str, angles_rad: np.ndarray) -> np.ndarray:
    """(N, 3, 3) matrices P with ``m_distal = P @ tau_jcs`` for one joint.

    ``tau_jcs``: the hinges' generalised forces ``tau_i = m . a_i`` with the hinge axes
    ``a_i`` (proximal frame: a1, R1 a2, R1 R2 a3); the moment vector is ``m = A^-T tau``
    (A's columns the axes) and its component on the distal frame's axis signed as hinge i is
    ``m . (R_rel a_i)`` (each hinge axis is a signed coordinate axis).
    """
    (_, a1), (_, a2), (_, a3) = JOINT_HINGES[joint]
    angles = np.atleast_2d(np.asarray(angles_rad, float))
    r1 = axis_rotation(a1, angles[:, 0])
    r2 = axis_rotation(a2, angles[:, 1])
    r3 = axis_rotation(a3, angles[:, 2])
    axes = np.stack([np.broadcast_to(a1, r1.shape[:-1]), r1 @ a2, r1 @ r2 @ a3], axis=-1)
    rel = r1 @ r2 @ r3
    distal = np.stack([rel @ a1, rel @ a2, rel @ a3], axis=-2)  # rows: signed distal axes
    return distal @ np.linalg.inv(np.swapaxes(axes, -1, -2))


def publish_moments(
    table,
    joints: tuple[str, ...],
    *,
    convention: str,
    frame: str,
    angles,
    body_mass_kg: float,
    height_m: float,
    source_suffix: str = "_Nm",
    infix: str = "",
):
    """Published moments of ``joints`` from the hinges' generalised forces.

    ``table`` holds ``{coord}{source_suffix}`` (generalised forces: internal, JCS) of every
    coordinate of the joints; ``angles`` holds ``{coord}_rad`` on the same rows (needed for the
    distal frame). Returns a DataFrame with, per coordinate, ``{coord}_{tag}_Nm``,
    ``{coord}_{tag}_Nm_kg`` (per body mass) and ``{coord}_{tag}_pct_BWh`` (percent of body
    weight times height); tag ``ext`` (external: the internal moment's negative) or ``int``.
    ``infix`` goes between the coordinate and the tag (``_smoothed``: ``{coord}_smoothed_ext_Nm``).
    """
    import pandas as pd

    tag = moment_tag(convention)
    if frame not in MOMENT_FRAMES:
        raise ValueError(f"unknown moment frame {frame!r}; use one of {sorted(MOMENT_FRAMES)}")
    sign = -1.0 if tag == "ext" else 1.0
    bwh = body_mass_kg * G_M_S2 * height_m
    out = {}
    for joint in joints:
        coords = [c for c, _ in JOINT_HINGES[joint]]
        tau = np.column_stack([np.asarray(table[f"{c}{source_suffix}"], float) for c in coords])
        if frame == "distal":
            q = np.column_stack([np.asarray(angles[f"{c}_rad"], float) for c in coords])
            tau = np.einsum("nij,nj->ni", _frame_projection(joint, q), tau)
        for k, c in enumerate(coords):
            names = moment_columns(f"{c}{infix}", convention)
            value = sign * tau[:, k]
            out[names["Nm"]] = value
            out[names["Nm_kg"]] = value / body_mass_kg
            out[names["pct_BWh"]] = 100.0 * value / bwh
    return pd.DataFrame(out, index=getattr(table, "index", None))


def moment_metadata(convention: str, frame: str) -> dict:
    """What the published moment columns of a file mean (for its metadata)."""
    moment_tag(convention)
    return {
        "moment_convention": convention,
        "moment_convention_description": MOMENT_CONVENTIONS[convention][1],
        "moment_frame": frame,
        "moment_frame_description": MOMENT_FRAMES[frame],
        "moment_units": "N m; N m/kg (per body mass); % BW x height (pct_BWh)",
    }
