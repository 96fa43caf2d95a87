"""OpenSim input: a scaled model (.osim) with an inverse-kinematics motion (.mot) as a pose track.

The result is the same :class:`aclmoments.formats.pose.PoseTrack` a BVH import gives: the model's
coordinates over time in the world frame (z up), the rest-pose joint centres and landmarks in
the segment frames, segment lengths, and import diagnostics.

Method
    1. The motion's coordinates (degrees or radians, as its ``inDegrees`` header says; lengths
       in metres) are set on the OpenSim model frame by frame (the ``opensim`` package,
       unconstrained, locked coordinates keep their default) and the bodies' poses in ground
       are read. Vectors go from OpenSim's ground (y up) to the world by
       :data:`aclmoments.conventions.OPENSIM_TO_WORLD`.
    2. A map (``data/opensim_*.yaml``, or a file of the user's) names the OpenSim body that
       orients each of the 16 segments and the body whose parent joint's child frame is each
       joint centre. A segment's frame is its body's frame turned so that it is aligned with the
       world in the model's default pose (every coordinate zero: OpenSim's upright anatomical
       pose), so that pose gives zero angles. Joint angles are the Cardan angles of
       :mod:`aclmoments.conventions` of the relative segment rotations; the root translation is
       the mid-point of the hip centres.
    3. Segments the model lacks are handled explicitly and reported in the quality block: a
       segment that names its parent's body (the single torso of these models carries the
       middle and upper trunk and the head) rides rigidly on it, its joint angles are zero, and
       its joint centres are placed on the parent's long axis (the neck at the level of the
       shoulders when the model has arms, the thoracic joint at de Leva's middle-trunk share of
       the lumbar-to-neck distance); a segment mapped to no body (the arms of gait2392) hangs
       rigidly from its parent with de Leva's (1996) proportions. Head vertex, toe tips and hand
       tips are estimated with :func:`aclmoments.formats.pose.estimate_landmark` (flagged).
    4. A knee whose OpenSim joints between thigh and shank have one free coordinate (the knees
       of all these models) gives zero valgus and internal-rotation angles; its flexion is the
       geometric flexion of the shank relative to the thigh. This is logged and recorded in
       ``quality['one_dof_knees']`` with the largest valgus and rotation the model's coupled
       kinematics would have given. Joint centres that move within their segment (the sliding
       knee of the walker knee) are reported as ``quality['fold_displacement_m']``, as for BVH.
"""

from __future__ import annotations

import logging
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .. import conventions as cv
from ..defaults import configured
from .pose import (
    GIMBAL_WARN_RAD,
    LANDMARK_SEGMENT,
    REQUIRED_LANDMARKS,
    SEGMENT_DISTAL_POINT,
    PoseImportError,
    PoseTrack,
    coordinate_columns,
    de_leva_male_mm,
    estimate_landmark,
    segment_origin,
    stature_from_legs,
)

log = logging.getLogger(__name__)

MAP_DIR = Path(__file__).resolve().parents[1] / "data"
#: Packaged body maps, tried in this order when the map is chosen automatically.
PACKAGED_MAPS = ("opensim_fullbody", "opensim_gait2392")


# --------------------------------------------------------------------------------------------
# Storage files (.mot, .sto)
# --------------------------------------------------------------------------------------------


def read_storage_file(path: str | Path) -> tuple[dict[str, str], pd.DataFrame]:
    """Read an OpenSim Storage or TimeSeriesTable text file (.mot, .sto).

    Accepts the current header (``key=value`` lines) and the old one (``name``,
    ``datacolumns 19``, ``datarows``, ``range``), blank lines before the column labels, and
    tabs or runs of spaces between values. Returns the header (keys lower-cased, the first
    line as ``name``) and a float64 table whose columns are the file's labels.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise PoseImportError(f"{path}: cannot read the file ({exc.strerror})") from exc
    end = next((i for i, line in enumerate(lines) if line.strip().lower() == "endheader"), None)
    if end is None:
        raise PoseImportError(f"{path}: no 'endheader' line; not an OpenSim Storage file")
    header = {"name": lines[0].strip() if end > 0 else ""}
    for line in lines[1:end]:
        text = line.strip()
        if "=" in text:
            key, value = text.split("=", 1)
            header[key.strip().lower()] = value.strip()
        elif re.match(r"^(datacolumns|datarows|range)\s", text, flags=re.I):
            key, value = text.split(None, 1)
            header[key.lower()] = value.strip()
    i = end + 1
    while i < len(lines) and not lines[i].strip():
        i += 1
    if i >= len(lines):
        raise PoseImportError(f"{path}: no column labels after 'endheader'")
    labels = [t.strip() for t in re.split(r"\t+|\s{2,}", lines[i].strip()) if t.strip()]
    if len(labels) == 1:
        labels = lines[i].split()
    rows = []
    for lineno in range(i + 1, len(lines)):
        parts = lines[lineno].split()
        if not parts:
            continue
        if len(parts) != len(labels):
            raise PoseImportError(
                f"{path}: line {lineno + 1} has {len(parts)} values for {len(labels)} columns"
            )
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            raise PoseImportError(f"{path}: line {lineno + 1} holds a non-numeric value") from None
    table = pd.DataFrame(np.asarray(rows, float).reshape(len(rows), len(labels)), columns=labels)
    return header, table


def coordinate_name(label: str) -> str:
    """Coordinate name of a motion column: ``/jointset/hip_r/hip_flexion_r/value`` (the
    newer OpenSim labels) -> ``hip_flexion_r``; a plain name stays as it is."""
    if label.endswith("/value"):
        return label.rsplit("/", 2)[-2]
    return label


# --------------------------------------------------------------------------------------------
# Body maps
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BodyMap:
    """Which OpenSim body orients each segment and carries each joint centre."""

    name: str
    description: str
    segments: dict[str, str | None]
    joint_centres: dict[str, str]
    landmarks: dict[str, str]
    source: str = ""

    def bodies(self) -> set[str]:
        return {
            b
            for b in (
                *self.segments.values(),
                *self.joint_centres.values(),
                *self.landmarks.values(),
            )
            if b
        }


def _expand(raw: dict | None) -> dict:
    out = {}
    for key, value in (raw or {}).items():
        if "{side}" in key:
            for side in cv.SIDES:
                v = None if value is None else str(value).format(s=side[0], side=side)
                out[key.format(side=side)] = v
        else:
            out[key] = value
    return out


def load_body_map(name_or_path: str | Path) -> BodyMap:
    """A packaged map by name (``opensim_fullbody``, ``opensim_gait2392``) or a YAML file of
    the same form. Raises PoseImportError naming the problem."""
    path = Path(name_or_path)
    if not path.suffix:
        path = MAP_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        raise PoseImportError(
            f"no OpenSim body map {str(name_or_path)!r}; packaged: {', '.join(PACKAGED_MAPS)}, "
            "or give a YAML file"
        )
    raw = yaml.safe_load(path.read_text()) or {}
    unknown = set(raw) - {"name", "description", "segments", "joint_centres", "landmarks"}
    if unknown:
        raise PoseImportError(f"{path}: unknown keys {sorted(unknown)}")
    segments = _expand(raw.get("segments"))
    centres = _expand(raw.get("joint_centres"))
    landmarks = _expand(raw.get("landmarks"))
    missing = [s for s in cv.SEGMENTS if s not in segments]
    bad = [s for s in segments if s not in cv.SEGMENTS]
    if missing or bad:
        raise PoseImportError(
            f"{path}: 'segments' must name every model segment; missing {missing}, unknown {bad}"
        )
    if not segments["pelvis"]:
        raise PoseImportError(f"{path}: the pelvis must map to a body")
    bad = [j for j in centres if j not in cv.JOINTS] + [
        lm for lm in landmarks if lm not in LANDMARK_SEGMENT
    ]
    if bad:
        raise PoseImportError(f"{path}: unknown joints or landmarks {bad}")
    for joint, (parent, child) in cv.JOINTS.items():
        own = segments[child] and segments[child] != segments[parent]
        if own and joint not in centres:
            raise PoseImportError(
                f"{path}: segment {child} has a body of its own ({segments[child]}) but "
                f"'joint_centres' gives no body for joint {joint}"
            )
    return BodyMap(
        name=str(raw.get("name", path.stem)),
        description=str(raw.get("description", "")),
        segments=segments,
        joint_centres=centres,
        landmarks=landmarks,
        source=str(path),
    )


def choose_body_map(body_names: set[str]) -> BodyMap:
    """The first packaged map whose bodies the model has."""
    for name in PACKAGED_MAPS:
        body_map = load_body_map(name)
        if body_map.bodies() <= body_names:
            return body_map
    raise PoseImportError(
        f"no packaged OpenSim body map fits the model's bodies {sorted(body_names)}; give a map "
        "file (see data/opensim_fullbody.yaml for the form)"
    )


# --------------------------------------------------------------------------------------------
# Model poses through the opensim package
# --------------------------------------------------------------------------------------------


def _opensim():
    try:
        import opensim
    except ImportError as exc:  # pragma: no cover - the package is pinned in requirements.txt
        raise PoseImportError(
            "reading OpenSim models needs the 'opensim' package (pip install opensim)"
        ) from exc
    # OpenSim writes its messages to opensim.log in the working directory unless told not to;
    # they go to the console (and so to the rule's log) only.
    opensim.Logger.removeFileSink()
    return opensim


def _mat(rotation) -> np.ndarray:
    m = rotation.asMat33()
    return np.array([[m.get(i, j) for j in range(3)] for i in range(3)])


def _vec(v) -> np.ndarray:
    return np.array([v.get(0), v.get(1), v.get(2)])


def _coupled_dof(model, state, child: str, parent: str) -> list[str]:
    """Free (unlocked) coordinates of the joints from body ``child`` up to body ``parent``."""
    joints = {}
    for joint in model.getJointSet():
        joints[joint.getChildFrame().findBaseFrame().getName()] = joint
    out = []
    body = child
    while body != parent and body in joints:
        joint = joints[body]
        for k in range(joint.numCoordinates()):
            coord = joint.get_coordinates(k)
            if not coord.getLocked(state):
                out.append(coord.getName())
        body = joint.getParentFrame().findBaseFrame().getName()
    return out if body == parent else []


@dataclass
class _Poses:
    rot: dict[str, np.ndarray]  # body -> (F, 3, 3) world rotation (project axes)
    centre: dict[str, np.ndarray]  # body -> (F, 3) position of its parent joint's child frame


def _model_poses(model, state, values: np.ndarray, coords: list, bodies: set[str]) -> _Poses:
    joint_of = {}
    for joint in model.getJointSet():
        joint_of[joint.getChildFrame().findBaseFrame().getName()] = joint
    body_set = model.getBodySet()
    c = cv.OPENSIM_TO_WORLD
    n = values.shape[0]
    rot = {b: np.empty((n, 3, 3)) for b in bodies}
    centre = {b: np.empty((n, 3)) for b in bodies}
    for f in range(n):
        for coord, v in zip(coords, values[f], strict=True):
            coord.setValue(state, float(v), False)
        model.realizePosition(state)
        for b in bodies:
            r = _mat(body_set.get(b).getTransformInGround(state).R())
            rot[b][f] = c @ r @ c.T
            centre[b][f] = c @ _vec(joint_of[b].getChildFrame().getPositionInGround(state))
    return _Poses(rot, centre)


# --------------------------------------------------------------------------------------------
# The import
# --------------------------------------------------------------------------------------------


def _uniform_time(time: np.ndarray, values: np.ndarray, source: str, rate_hz: float | None):
    """Drop repeated time stamps, check a uniform step (to 0.1 %) and return the exact
    uniform grid from the first to the last time."""
    keep = np.concatenate([[True], np.diff(time) > 0])
    dropped = int((~keep).sum())
    if dropped:
        log.warning(
            "%s: %d rows repeat the time of the row before and are dropped", source, dropped
        )
    time, values = time[keep], values[keep]
    if rate_hz:
        time = time[0] + np.arange(len(time)) / rate_hz
    step = np.diff(time)
    if len(time) < 4 or np.any(step <= 0):
        raise PoseImportError(f"{source}: time must increase over at least 4 rows")
    if np.ptp(step) > 1e-3 * np.median(step):
        raise PoseImportError(
            f"{source}: time is not uniformly spaced (steps from {step.min():.6g} to "
            f"{step.max():.6g} s); resample the motion or give a frame rate"
        )
    # Time stamps written with few decimals (0.00666667): the exact uniform grid.
    time = time[0] + np.arange(len(time)) * (time[-1] - time[0]) / (len(time) - 1)
    return time, values, dropped


def import_opensim(
    model_path: str | Path,
    motion_path: str | Path,
    *,
    body_map: str | Path | None = None,
    height_m: float | None = None,
    frame_rate_hz: float | None = None,
    fold_warn_m: float | None = None,
) -> PoseTrack:
    """An OpenSim model and its IK motion as a pose track (see the module docstring).

    Parameters
    ----------
    model_path, motion_path
        The scaled ``.osim`` model and the ``.mot`` (or ``.sto``) of its coordinates.
    body_map
        A packaged map name or a YAML file; None picks the first packaged map whose bodies the
        model has (``opensim_fullbody`` for Rajagopal 2015, LaiUhlrich 2022 and Hamner 2010;
        ``opensim_gait2392`` for gait2392 and gait2354).
    height_m
        Body height for the proportions of estimated points; None estimates the stature from
        the model's legs.
    frame_rate_hz
        Replaces the motion's time stamps by ``t0 + k / rate``.

    ``quality['model_mass_kg']`` holds the model's total mass (see :func:`body_mass_kg`).
    """
    if fold_warn_m is None:
        fold_warn_m = configured("import", "fold_warn_m")
    osim = _opensim()
    model_path, motion_path = Path(model_path), Path(motion_path)
    source = f"{model_path.name} + {motion_path.name}"
    if not model_path.is_file():
        raise PoseImportError(f"{model_path}: no such model file")
    header, table = read_storage_file(motion_path)
    # OpenSim logs every missing geometry file (.vtp, not needed here) as a warning: keep
    # its log to errors while the model loads.
    level = osim.Logger.getLevelString()
    osim.Logger.setLevelString("Error")
    try:
        model = osim.Model(str(model_path))
        state = model.initSystem()
    except Exception as exc:  # opensim raises its own exception types
        raise PoseImportError(f"{model_path}: OpenSim cannot load the model ({exc})") from exc
    finally:
        osim.Logger.setLevelString(level)
    body_names = {b.getName() for b in model.getBodySet()}
    bmap = choose_body_map(body_names) if body_map is None else load_body_map(body_map)
    lacking = sorted(bmap.bodies() - body_names)
    if lacking:
        raise PoseImportError(f"{model_path}: the model has no bodies {lacking} (map {bmap.name})")

    # Coordinates from the motion, in the model's units.
    in_degrees = header.get("indegrees", "").lower()
    if in_degrees not in ("yes", "no"):
        raise PoseImportError(
            f"{motion_path}: the header does not say inDegrees=yes or inDegrees=no"
        )
    labels = {coordinate_name(c): c for c in table.columns if c != "time"}
    if "time" not in table:
        raise PoseImportError(f"{motion_path}: no 'time' column")
    coords, columns, missing_coords = [], [], []
    for coord in model.getCoordinateSet():
        name = coord.getName()
        if name not in labels:
            missing_coords.append(name)
            continue
        if coord.getLocked(state):
            continue
        values = table[labels[name]].to_numpy(float)
        if in_degrees == "yes" and coord.getMotionType() != 2:  # 2: translational
            values = np.deg2rad(values)
        coords.append(coord)
        columns.append(values)
    unused = sorted(set(labels) - {c.getName() for c in model.getCoordinateSet()})
    if not coords:
        raise PoseImportError(f"{motion_path}: no column names a coordinate of {model_path.name}")
    values = np.stack(columns, axis=1)
    time, values, dropped = _uniform_time(
        table["time"].to_numpy(float), values, str(motion_path), frame_rate_hz
    )
    if missing_coords:
        log.info(
            "%s: coordinates not in the motion keep their defaults: %s", source, missing_coords
        )

    needed = bmap.bodies()
    poses = _model_poses(model, state, values, coords, needed)
    rest_poses = _model_poses(model, state, np.zeros((1, len(coords))), coords, needed)
    mass = float(model.getTotalMass(state))

    return _track_from_poses(
        time,
        poses,
        rest_poses,
        bmap,
        source=source,
        height_m=height_m,
        fold_warn_m=fold_warn_m,
        extra_quality={
            "format": "opensim",
            "model_file": str(model_path),
            "motion_file": str(motion_path),
            "model_name": model.getName(),
            "model_mass_kg": mass,
            "in_degrees": in_degrees == "yes",
            "body_map": bmap.name,
            "repeated_time_rows_dropped": dropped,
            "coordinates": {c.getName(): values[:, k] for k, c in enumerate(coords)},
            "coordinates_not_in_motion": missing_coords,
            "motion_columns_not_in_model": unused,
            "opensim_dof": {
                joint: _coupled_dof(model, state, bmap.segments[child], bmap.segments[parent])
                for joint, (parent, child) in cv.JOINTS.items()
                if bmap.segments[child]
                and bmap.segments[parent]
                and bmap.segments[child] != bmap.segments[parent]
            },
        },
    )


def _joint_points(
    poses: _Poses, rest_poses: _Poses, bmap: BodyMap, source: str
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The joint centres and landmarks the map names, over time (F, 3) and in the default
    pose (3,), m, world frame (project axes), with the pelvis origin (the mid-point of the
    hip centres); every hip, knee and ankle centre must be named."""
    points = {j: poses.centre[b] for j, b in bmap.joint_centres.items()}
    rest = {j: rest_poses.centre[b][0] for j, b in bmap.joint_centres.items()}
    for lm, b in bmap.landmarks.items():
        points[lm] = poses.centre[b]
        rest[lm] = rest_poses.centre[b][0]
    for side in cv.SIDES:
        for j in ("hip", "knee", "ankle"):
            if f"{side}_{j}" not in rest:
                raise PoseImportError(f"{source}: the map gives no {side} {j} centre")
    rest["pelvis_origin"] = 0.5 * (rest["left_hip"] + rest["right_hip"])
    points["pelvis_origin"] = 0.5 * (points["left_hip"] + points["right_hip"])
    return points, rest


def _segment_rotations(
    poses: _Poses, rest_poses: _Poses, seg_body: dict
) -> tuple[dict[str, np.ndarray], dict[str, str], list[str]]:
    """Each segment's rotation (F, 3, 3) over time: its body's, aligned with the world in the
    default pose (a segment mapped to no body takes its parent's). Returns the rotations, the
    segments that ride rigidly on their parent's body (segment -> body) and the segments
    mapped to no body."""
    seg_rot: dict[str, np.ndarray] = {}
    rigid, absent = {}, []
    for seg in cv.SEGMENTS:
        body = seg_body[seg]
        parent = cv.SEGMENT_PARENT[seg]
        if body is None:
            seg_rot[seg] = seg_rot[parent]
            absent.append(seg)
            continue
        r0 = rest_poses.rot[body][0]
        seg_rot[seg] = poses.rot[body] @ r0.T
        if parent != "world" and body == seg_body[parent]:
            rigid[seg] = body
    return seg_rot, rigid, absent


def _estimate_trunk_joints(
    rest: dict[str, np.ndarray], stature: float, estimated: dict[str, str]
) -> None:
    """Place a missing neck and thoracic joint (3,), m, in the default pose on the torso's
    long axis (+z at rest) above the lumbar joint: the neck at the level of the shoulder
    centres (else de Leva's OMPH-CERV length for ``stature``, m, above the lumbar joint), the
    thoracic joint at de Leva's middle-trunk share of the lumbar-to-neck distance. Adds them
    to ``rest`` and how they were placed to ``estimated``."""
    up = np.array([0.0, 0.0, 1.0])
    if "thoracic" not in rest or "neck" not in rest:
        lumbar = rest["lumbar"]
        shoulders = [rest[f"{s}_shoulder"] for s in cv.SIDES if f"{s}_shoulder" in rest]
        if "neck" not in rest:
            if shoulders:
                rest["neck"] = lumbar + float(np.mean(shoulders, axis=0)[2] - lumbar[2]) * up
                estimated["neck"] = "on the torso axis at the level of the shoulder centres"
            else:
                length = (
                    stature
                    * (
                        de_leva_male_mm("middle_trunk", "XYPH", "OMPH")
                        + de_leva_male_mm("upper_trunk", "CERV", "XYPH")
                    )
                    / 1741.0
                )
                rest["neck"] = lumbar + length * up
                estimated["neck"] = f"{length:.3f} m above the lumbar joint (de Leva OMPH-CERV)"
        if "thoracic" not in rest:
            middle = de_leva_male_mm("middle_trunk", "XYPH", "OMPH")
            upper = de_leva_male_mm("upper_trunk", "CERV", "XYPH")
            rest["thoracic"] = lumbar + middle / (middle + upper) * (rest["neck"] - lumbar)
            estimated["thoracic"] = (
                "on the lumbar-to-neck line at de Leva's middle-trunk share "
                "(XYPH-OMPH of OMPH-CERV)"
            )


def _estimate_arm_joints(
    rest: dict[str, np.ndarray], stature: float, estimated: dict[str, str]
) -> None:
    """Place missing shoulder, elbow and wrist centres (3,), m, in the default pose: absent
    arms hang from the upper trunk, the shoulder beside the neck joint (the body model's
    shoulder half-width for ``stature``, m), elbow and wrist below it at de Leva's upper-arm
    and forearm lengths. Adds them to ``rest`` and how they were placed to ``estimated``."""
    from ..physics.bodymodel import SHOULDER_HALF_WIDTH_PER_HEIGHT

    up = np.array([0.0, 0.0, 1.0])
    for side in cv.SIDES:
        sy = 1.0 if side == "left" else -1.0
        chain = (
            ("shoulder", None, 0.0),
            ("elbow", ("upper_arm", "SJC", "EJC"), 0.0),
            ("wrist", ("forearm", "EJC", "WJC"), 0.0),
        )
        for joint, seg_len, _ in chain:
            name = f"{side}_{joint}"
            if name in rest:
                continue
            if joint == "shoulder":
                rest[name] = rest["neck"] + np.array(
                    [0.0, sy * SHOULDER_HALF_WIDTH_PER_HEIGHT * stature, 0.0]
                )
                estimated[name] = "beside the neck joint (shoulder half-width of the body model)"
            else:
                above = rest[f"{side}_{'shoulder' if joint == 'elbow' else 'elbow'}"]
                length = stature * de_leva_male_mm(*seg_len) / 1741.0
                rest[name] = above - length * up
                estimated[name] = f"{length:.3f} m below (de Leva {seg_len[1]}-{seg_len[2]})"


def _rigid_skeleton(
    rest: dict[str, np.ndarray],
    points: dict[str, np.ndarray],
    seg_rot: dict[str, np.ndarray],
    estimated: dict[str, str],
    source: str,
    fold_warn_m: float,
) -> tuple[dict, dict[str, float]]:
    """The skeleton of the track: every joint centre and landmark in its segment's frame
    (the world's axes at rest; m, from the segment origin), the segment lengths (m) and the
    rest frames; and, per point not estimated, the largest distance (m) between its rigid
    prediction from its segment (rotations ``seg_rot`` (F, 3, 3)) and where the model puts it
    (``points`` (F, 3)), logged above ``fold_warn_m``."""
    skeleton = {"joint_centres": {}, "landmarks": {}, "segment_lengths_m": {}}
    fold = {}
    placed = [(j, parent, "joint_centres") for j, (parent, _) in cv.JOINTS.items()]
    placed += [(lm, seg, "landmarks") for lm, seg in LANDMARK_SEGMENT.items() if lm in rest]
    for name, seg, kind in placed:
        local = rest[name] - segment_origin(seg, rest)  # rest frames are the world's axes
        skeleton[kind][name] = {"segment": seg, "position_m": local.tolist()}
        if name in estimated:
            skeleton[kind][name]["estimated"] = True
            continue
        predicted = segment_origin(seg, points) + np.einsum("fij,j->fi", seg_rot[seg], local)
        fold[name] = float(np.max(np.linalg.norm(predicted - points[name], axis=1)))
        if fold[name] > fold_warn_m:
            log.warning(
                "%s: %s moves by up to %.3f m relative to its rigid segment %s",
                source,
                name,
                fold[name],
                seg,
            )
    for seg in cv.SEGMENTS[1:]:
        skeleton["segment_lengths_m"][seg] = float(
            np.linalg.norm(rest[SEGMENT_DISTAL_POINT[seg]] - segment_origin(seg, rest))
        )
    skeleton["segment_lengths_m"]["pelvis"] = float(
        np.linalg.norm(rest["lumbar"] - rest["pelvis_origin"])
    )
    skeleton["rest_frames"] = {s: np.eye(3).tolist() for s in cv.SEGMENTS}
    return skeleton, fold


def _coordinate_values(
    n: int,
    points: dict[str, np.ndarray],
    seg_rot: dict[str, np.ndarray],
    rigid: dict[str, str],
    absent: list[str],
    dof: dict,
    source: str,
) -> tuple[dict[str, np.ndarray], dict[str, int], dict[str, dict]]:
    """The model coordinates over the ``n`` frames: the root translation (m) and rotation
    (rad) from the pelvis, and the Cardan joint angles (rad) of the relative segment
    rotations (zero for a segment riding rigidly on its parent's body or mapped to none; a
    knee whose OpenSim chain ``dof`` has one free coordinate keeps its flexion alone).
    Returns the columns by name (n,), the frames near gimbal lock per joint and the
    one-degree-of-freedom knees with the largest valgus and rotation they dropped (deg)."""
    columns = {}
    root = cv.root_angles(seg_rot["pelvis"])
    for k, axis in enumerate(cv.ROOT_TRANSLATIONS):
        columns[f"{axis}_m"] = points["pelvis_origin"][:, k]
    for k, (name, _) in enumerate(cv.ROOT_ROTATIONS):
        columns[f"{name}_rad"] = root[:, k]
    gimbal, one_dof = {}, {}
    for joint, (parent, child) in cv.JOINTS.items():
        if child in rigid or child in absent:
            ang = np.zeros((n, 3))
        else:
            rel = np.swapaxes(seg_rot[parent], -1, -2) @ seg_rot[child]
            ang = cv.joint_angles(joint, rel)
            if joint.endswith("_knee") and len(dof.get(joint, [])) == 1:
                one_dof[joint] = {
                    "coordinate": dof[joint][0],
                    "geometric_valgus_max_deg": float(np.rad2deg(np.max(np.abs(ang[:, 1])))),
                    "geometric_int_rotation_max_deg": float(np.rad2deg(np.max(np.abs(ang[:, 2])))),
                }
                ang[:, 1:] = 0.0
                log.info(
                    "%s: %s has one degree of freedom (%s) in the OpenSim model: valgus and "
                    "internal rotation are set to zero (the model's coupled kinematics would "
                    "give up to %.2f and %.2f deg)",
                    source,
                    joint,
                    dof[joint][0],
                    one_dof[joint]["geometric_valgus_max_deg"],
                    one_dof[joint]["geometric_int_rotation_max_deg"],
                )
        near = int(np.sum(np.abs(ang[:, 1]) > GIMBAL_WARN_RAD))
        if near:
            gimbal[joint] = near
        for k, (name, _) in enumerate(cv.JOINT_HINGES[joint]):
            columns[f"{name}_rad"] = ang[:, k]
    return columns, gimbal, one_dof


def _track_from_poses(
    time: np.ndarray,
    poses: _Poses,
    rest_poses: _Poses,
    bmap: BodyMap,
    *,
    source: str,
    height_m: float | None,
    fold_warn_m: float,
    extra_quality: dict,
) -> PoseTrack:
    """The pose track of the bodies' poses over the frames at ``time`` (F,), s, and in the
    default pose (``rest_poses``, one frame) under the body map ``bmap``: joint centres and
    landmarks (:func:`_joint_points`; the missing ones estimated), segment rotations
    (:func:`_segment_rotations`), the rigid skeleton (:func:`_rigid_skeleton`) and the model
    coordinates (:func:`_coordinate_values`), with the import's quality block
    (``extra_quality`` first)."""
    n = len(time)
    # Joint centres over time and in the default pose (world, project axes).
    points, rest = _joint_points(poses, rest_poses, bmap, source)
    stature = float(height_m) if height_m else stature_from_legs(rest)

    # Segment rotations: the body's, aligned with the world in the default pose.
    seg_rot, rigid, absent = _segment_rotations(poses, rest_poses, bmap.segments)

    estimated = {}
    # Joint centres of segments riding on their parent's body: on its long axis (+z at rest).
    _estimate_trunk_joints(rest, stature, estimated)
    # Absent arms hang from the upper trunk.
    _estimate_arm_joints(rest, stature, estimated)
    for lm in REQUIRED_LANDMARKS:
        if lm not in rest:
            rest[lm], estimated[lm] = estimate_landmark(lm, rest)

    # Points without their own body follow their segment rigidly (joints in topological order,
    # so a thoracic joint comes before the neck and a shoulder before its elbow).
    for name in (*cv.JOINTS, *LANDMARK_SEGMENT):
        if name in points or name not in rest:
            continue
        seg = LANDMARK_SEGMENT.get(name) or cv.JOINTS[name][0]
        local = rest[name] - segment_origin(seg, rest)
        points[name] = segment_origin(seg, points) + np.einsum("fij,j->fi", seg_rot[seg], local)

    skeleton, fold = _rigid_skeleton(rest, points, seg_rot, estimated, source, fold_warn_m)
    dof = extra_quality.get("opensim_dof", {})
    columns, gimbal, one_dof = _coordinate_values(n, points, seg_rot, rigid, absent, dof, source)
    correspondence = _corresponding_coordinates(columns, dof, extra_quality.get("coordinates"))
    data = pd.DataFrame({"time_s": np.asarray(time, float)})
    for col in coordinate_columns():
        values = columns[col]
        data[col] = np.unwrap(values) if col.endswith("_rad") else values
    for seg, body in rigid.items():
        log.info("%s: segment %s rides rigidly on OpenSim body %s", source, seg, body)
    if absent:
        log.warning("%s: the model has no bodies for %s: they follow their parents", source, absent)
    for name, how in estimated.items():
        log.info("%s: %s estimated: %s", source, name, how)
    extra_quality = {k: v for k, v in extra_quality.items() if k != "coordinates"}
    quality = {
        **extra_quality,
        "frame_time_s": float(np.median(np.diff(time))),
        "n_frames": int(n),
        "stature_for_estimates_m": stature,
        "rigid_segments": rigid,
        "absent_segments": absent,
        "estimated_points": estimated,
        "estimated_landmarks": {k: v for k, v in estimated.items() if k in LANDMARK_SEGMENT},
        "landmarks_estimated": any(k in LANDMARK_SEGMENT for k in estimated),
        "one_dof_knees": one_dof,
        "opensim_coordinates": correspondence,
        "fold_displacement_m": fold,
        "fold_warn_m": fold_warn_m,
        "gimbal_frames": gimbal,
    }
    return PoseTrack(data=data, skeleton=skeleton, quality=quality)


def _corresponding_coordinates(columns: dict, dof: dict, coordinates: dict | None) -> dict:
    """The OpenSim coordinate behind each knee, ankle and hip flexion and its sign: for a
    joint whose OpenSim chain has one free coordinate nearest the proximal body (the knee, the
    talocrural joint), the sign of its correlation with the project's angle, and the largest
    difference after the sign. OpenSim's inverse-dynamics moment of that coordinate times the
    sign is comparable to the project's internal moment of the hinge."""
    out = {}
    if not coordinates:
        return out
    for side in cv.SIDES:
        for joint, axis in (("knee", "flexion"), ("ankle", "dorsiflexion"), ("hip", "flexion")):
            chain = dof.get(f"{side}_{joint}", [])
            if not chain:
                continue
            name = chain[-1] if joint != "hip" else chain[0]
            ours = np.rad2deg(columns[f"{side}_{joint}_{axis}_rad"])
            theirs = np.rad2deg(coordinates[name])
            if np.ptp(theirs) < 1e-9:
                continue
            sign = 1.0 if np.dot(ours - ours.mean(), theirs - theirs.mean()) >= 0 else -1.0
            out[f"{side}_{joint}_{axis}"] = {
                "coordinate": name,
                "sign": sign,
                "max_abs_difference_deg": float(np.max(np.abs(ours - sign * theirs))),
            }
    return out


def body_mass_kg(sheet_value: float | None, quality: dict) -> float:
    """The case's body mass: the sheet's when it gives one, else the OpenSim model's."""
    if sheet_value is not None and not (isinstance(sheet_value, float) and math.isnan(sheet_value)):
        return float(sheet_value)
    if "model_mass_kg" not in quality:
        raise PoseImportError("no body mass in the sheet and none from a model")
    return float(quality["model_mass_kg"])
