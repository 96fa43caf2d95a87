"""Pose-track import: BVH (through a skeleton preset) or a CSV of model coordinates.

The result is a :class:`PoseTrack`: the model's generalised coordinates over time (root
translation in metres, every angle in radians with the conventions of
:mod:`aclmoments.conventions`), plus, for skeleton files, the joint centres and end points of
the skeleton's rest pose expressed in the model's segment frames, for the body model to use.

How a BVH skeleton becomes the model
    1. File axes become model axes (x anterior, y left, z up) through the case's up axis and
       the preset's forward axis; lengths are scaled by the case's metres per file unit.
    2. Every model segment gets an anatomical frame in the skeleton's rest pose (all channels
       zero): the pelvis is taken as aligned with the model axes; trunk parts and head get the
       smallest rotation that takes +z onto the direction from their proximal joint centre to
       their distal one (thoracic, neck, head vertex); limb segments the smallest rotation that
       takes -z onto the direction from proximal to distal centre (knee, ankle, elbow, wrist,
       hand tip); the foot the shank's rest frame turned about the shank's long axis so that
       +x lies along the ankle-to-toe direction (the ankle is neutral in the rest pose). So a
       skeleton whose rest pose is a T-pose or has splayed legs still yields anatomical angles
       near zero in upright standing.
    3. Over time, a segment's frame is the world rotation of the BVH joint that drives it (by
       default the one at its proximal joint centre) times its rest frame. Joint coordinates
       are the Cardan angles of the relative rotations; the root translation is the mid-point
       of the hip centres.
    4. BVH joints the model does not have (collars, zero-length hip joints, extra spine and neck
       joints, fingers, toes) fold into the segment that contains them. Because the model's
       segments are rigid, a folded joint that rotates moves the child joint centres relative
       to the segment: the largest such displacement over the trial is reported per point
       (``quality['fold_displacement_m']``) and logged when above a threshold.

Dialects
    A preset names each model joint by one or more candidate BVH names (namespace prefixes
    such as ``mixamorig:`` are ignored). ``auto`` picks the preset that resolves every joint
    and the most landmarks (:func:`detect_preset`), logs it and keeps the report in
    ``quality['preset_choice']``. A head vertex, toe tip or hand tip that the file lacks is
    estimated from de Leva's proportions of the skeleton's legs (:func:`estimate_landmark`),
    with a warning, ``quality['estimated_landmarks']`` and ``estimated: true`` in the skeleton.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .. import conventions as cv
from ..conventions import SEGMENT_DISTAL_POINT  # noqa: F401  (re-exported)
from ..defaults import configured
from ..errors import InputError
from .bvh import BvhMotion, forward_kinematics

log = logging.getLogger(__name__)

PRESET_DIR = Path(__file__).resolve().parents[1] / "presets"

#: Landmark -> segment it belongs to (required landmarks first).
LANDMARK_SEGMENT = {
    "head_vertex": "head",
    **{f"{s}_toe_tip": f"{s}_foot" for s in cv.SIDES},
    **{f"{s}_hand_tip": f"{s}_hand" for s in cv.SIDES},
    **{f"{s}_toe_base": f"{s}_foot" for s in cv.SIDES},
}
REQUIRED_LANDMARKS = (
    "head_vertex",
    "left_toe_tip",
    "right_toe_tip",
    "left_hand_tip",
    "right_hand_tip",
)

GIMBAL_WARN_RAD = np.deg2rad(80.0)


class PoseImportError(InputError):
    """A pose file or preset that cannot be turned into model coordinates."""


# --------------------------------------------------------------------------------------------
# Skeleton presets
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SkeletonPreset:
    """Map from a BVH skeleton's joint names onto the model (see the preset YAML files)."""

    name: str
    description: str
    forward_axis: str
    joints: dict[str, str]
    landmarks: dict[str, tuple[str, ...]]
    segment_frames: dict[str, str] = field(default_factory=dict)
    source: str = ""
    #: Joint -> candidate BVH names, the first present in a file is used (``joints`` holds the
    #: first candidate); empty: ``joints`` alone.
    joint_candidates: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def candidates(self, joint: str) -> tuple[str, ...]:
        """The BVH names that may stand for a model joint, in order of preference."""
        return self.joint_candidates.get(joint) or (self.joints[joint],)


def available_presets(extra_dirs: tuple[str | Path, ...] = ()) -> dict[str, Path]:
    """Preset name -> YAML file, from the package's presets and any extra directories.

    A preset in an extra directory overrides a packaged one of the same name.
    """
    found = {}
    for directory in (PRESET_DIR, *map(Path, extra_dirs)):
        for path in sorted(Path(directory).glob("*.yaml")):
            found[path.stem] = path
    return found


def load_preset(name: str, extra_dirs: tuple[str | Path, ...] = ()) -> SkeletonPreset:
    """Load and check a skeleton preset by name. Raises PoseImportError naming the problem."""
    presets = available_presets(extra_dirs)
    if name not in presets:
        raise PoseImportError(
            f"unknown skeleton preset {name!r}; available: {', '.join(sorted(presets))}"
        )
    path = presets[name]
    with open(path) as fh:
        raw = yaml.safe_load(fh) or {}
    unknown = set(raw) - {
        "name",
        "description",
        "forward_axis",
        "joints",
        "landmarks",
        "segment_frames",
    }
    if unknown:
        raise PoseImportError(f"{path}: unknown keys {sorted(unknown)}")
    candidates = {
        k: tuple(v) if isinstance(v, list) else (v,) for k, v in (raw.get("joints") or {}).items()
    }
    joints = {k: v[0] for k, v in candidates.items()}
    missing = [j for j in cv.JOINTS if j not in joints]
    extra = [j for j in joints if j not in cv.JOINTS]
    if missing or extra:
        raise PoseImportError(
            f"{path}: 'joints' must map exactly the model joints {list(cv.JOINTS)}; "
            f"missing {missing}, unknown {extra}"
        )
    landmarks = {
        k: tuple(v) if isinstance(v, list) else (v,)
        for k, v in (raw.get("landmarks") or {}).items()
    }
    extra = [lm for lm in landmarks if lm not in LANDMARK_SEGMENT]
    if extra:
        raise PoseImportError(
            f"{path}: 'landmarks' has unknown {extra}; allowed: {list(LANDMARK_SEGMENT)}"
        )
    frames = dict(raw.get("segment_frames") or {})
    bad = [s for s in frames if s not in cv.SEGMENTS]
    if bad:
        raise PoseImportError(f"{path}: 'segment_frames' names unknown segments {bad}")
    forward = str(raw.get("forward_axis", "+z"))
    _axis_vector(forward, f"{path}: forward_axis")
    return SkeletonPreset(
        name=str(raw.get("name", name)),
        description=str(raw.get("description", "")),
        forward_axis=forward,
        joints=joints,
        landmarks=landmarks,
        segment_frames=frames,
        source=str(path),
        joint_candidates=candidates,
    )


def _axis_vector(spec: str, what: str) -> np.ndarray:
    spec = spec.strip().lower()
    sign = -1.0 if spec.startswith("-") else 1.0
    letter = spec.lstrip("+-")
    if letter not in ("x", "y", "z"):
        raise PoseImportError(f"{what}: {spec!r} is not one of +x, -x, +y, -y, +z, -z")
    return sign * np.eye(3)["xyz".index(letter)]


def file_to_model_axes(up_axis: str, forward_axis: str) -> np.ndarray:
    """Rotation A (3, 3) with ``p_model = A @ p_file``: rows are the file's forward, left, up."""
    up = _axis_vector(up_axis, "up axis")
    forward = _axis_vector(forward_axis, "forward axis")
    if abs(np.dot(up, forward)) > 0.5:
        raise PoseImportError(f"up axis {up_axis!r} and forward axis {forward_axis!r} coincide")
    left = np.cross(up, forward)
    return np.stack([forward, left, up])


# --------------------------------------------------------------------------------------------
# The pose track
# --------------------------------------------------------------------------------------------


@dataclass
class PoseTrack:
    """Model coordinates over time and what the import learned about the skeleton.

    ``data``: DataFrame with ``time_s`` then ``pelvis_{x,y,z}_m`` and ``{coord}_rad`` for
    every angle coordinate, float64. ``skeleton``: JSON-able dict with the rest-pose joint
    centres and landmarks in their segment frames (metres) and the segment lengths, or an empty
    dict when the input has no skeleton (CSV). ``quality``: JSON-able diagnostics.
    """

    data: pd.DataFrame
    skeleton: dict
    quality: dict


def coordinate_columns() -> list[str]:
    """Column names of the coordinates in pose.parquet, in model order."""
    return [f"{c}_{cv.coordinate_unit(c)}" for c in cv.COORDINATES]


def _name_index(motion: BvhMotion) -> dict[str, int]:
    """Joint name -> index, also under the name without a namespace prefix ("rig:LeftLeg" is
    found as "LeftLeg") when that short name is unique in the file."""
    index = {name: i for i, name in enumerate(motion.joint_names)}
    short: dict[str, list[int]] = {}
    for name, i in index.items():
        if ":" in name:
            short.setdefault(name.rsplit(":", 1)[1], []).append(i)
    for name, hits in short.items():
        if name not in index and len(hits) == 1:
            index[name] = hits[0]
    return index


def _find(index: dict[str, int], names: tuple[str, ...]) -> int | None:
    return next((index[n] for n in names if n in index), None)


def _resolve(motion: BvhMotion, names: tuple[str, ...], what: str) -> int:
    found = _find(_name_index(motion), names)
    if found is None:
        raise PoseImportError(
            f"{motion.source}: none of {list(names)} (for {what}) is in the file's hierarchy; "
            "is the skeleton preset right?"
        )
    return found


@dataclass(frozen=True)
class PresetMatch:
    """How a preset's names resolve in one file: BVH index of every joint and landmark found,
    and what is missing."""

    preset: SkeletonPreset
    joints: dict[str, int]
    landmarks: dict[str, int]
    missing_joints: tuple[str, ...]
    missing_landmarks: tuple[str, ...]

    @property
    def complete(self) -> bool:
        return not self.missing_joints


def match_preset(motion: BvhMotion, preset: SkeletonPreset) -> PresetMatch:
    """Resolve a preset's joint and landmark names in a file (first candidate present wins)."""
    index = _name_index(motion)
    joints, landmarks, missing_j, missing_lm = {}, {}, [], []
    for joint in preset.joints:
        hit = _find(index, preset.candidates(joint))
        if hit is None:
            missing_j.append(joint)
        else:
            joints[joint] = hit
    for lm in LANDMARK_SEGMENT:
        hit = _find(index, preset.landmarks.get(lm, ()))
        if hit is not None:
            landmarks[lm] = hit
        elif lm in REQUIRED_LANDMARKS:
            missing_lm.append(lm)
    return PresetMatch(preset, joints, landmarks, tuple(missing_j), tuple(missing_lm))


#: Name of the automatic choice of preset (cases sheet ``skeleton_preset``).
AUTO_PRESET = "auto"


def detect_preset(
    motion: BvhMotion, extra_dirs: tuple[str | Path, ...] = ()
) -> tuple[SkeletonPreset, dict]:
    """Pick the preset whose names fit the file's hierarchy, and say why.

    A preset qualifies when every one of the model's 15 joints resolves; among those the one
    that resolves the most landmarks wins, then the one that names the most of the file's joints
    (a more specific preset), then the preset from the extra directories, then the name. Returns
    the preset and a JSON-able report (the choice and every preset's missing joints and
    landmarks). Raises PoseImportError when no preset qualifies, naming the closest ones.
    """
    extra = {Path(p).resolve() for d in extra_dirs for p in Path(d).glob("*.yaml")}
    index = _name_index(motion)
    matches = []
    for name, path in available_presets(extra_dirs).items():
        match = match_preset(motion, load_preset(name, extra_dirs))
        named = {
            index[n] for j in match.preset.joints for n in match.preset.candidates(j) if n in index
        }
        matches.append((match, len(named), Path(path).resolve() in extra))
    report = {
        "method": "auto",
        "candidates": {
            m.preset.name: {
                "missing_joints": list(m.missing_joints),
                "missing_landmarks": list(m.missing_landmarks),
            }
            for m, _, _ in matches
        },
    }
    complete = [t for t in matches if t[0].complete]
    if not complete:
        closest = sorted(matches, key=lambda t: len(t[0].missing_joints))[:3]
        detail = "; ".join(
            f"{m.preset.name} lacks {[m.preset.joints[j] for j in m.missing_joints][:6]}"
            for m, _, _ in closest
        )
        raise PoseImportError(
            f"{motion.source}: no skeleton preset fits the file's hierarchy (closest: {detail}); "
            "name a preset or write one (config/README.md, 'Skeleton presets')"
        )
    best = sorted(
        complete,
        key=lambda t: (-len(t[0].landmarks), -t[1], not t[2], t[0].preset.name),
    )[0][0]
    report["chosen"] = best.preset.name
    report["also_complete"] = sorted(
        m.preset.name for m, _, _ in complete if m.preset.name != best.preset.name
    )
    log.info(
        "%s: skeleton preset %r chosen automatically (complete presets: %s)",
        motion.source,
        best.preset.name,
        ", ".join(sorted(m.preset.name for m, _, _ in complete)),
    )
    return best.preset, report


def resolve_preset(
    motion: BvhMotion, name: str | SkeletonPreset, extra_dirs: tuple[str | Path, ...] = ()
) -> tuple[SkeletonPreset, dict]:
    """The preset named by a case (``auto`` detects it) and how it was chosen."""
    if isinstance(name, SkeletonPreset):
        return name, {"method": "given", "chosen": name.name}
    if name is None or str(name).strip().lower() in ("", AUTO_PRESET, "none", "nan"):
        return detect_preset(motion, extra_dirs)
    preset = load_preset(str(name), extra_dirs)
    return preset, {"method": "named", "chosen": preset.name}


# --------------------------------------------------------------------------------------------
# Landmarks a file lacks: estimated from anthropometry
# --------------------------------------------------------------------------------------------


def de_leva_male_mm(segment: str, origin: str, other: str) -> float:
    """Mean length (mm) of a segment between two landmarks in de Leva's (1996) male sample."""
    from ..physics.anthropometry import load_de_leva_table

    table = load_de_leva_table()
    row = table[
        (table["sex"] == "male")
        & (table["de_leva_segment"] == segment)
        & (table["origin_landmark"] == origin)
        & (table["other_landmark"] == other)
    ]
    return float(row["length_mm"].iloc[0])


def stature_from_legs(rest: dict[str, np.ndarray]) -> float:
    """Stature (m) from the mean hip-knee-ankle length of the legs, by de Leva's (1996) male
    mean proportions (thigh HJC-KJC 422.2 plus shank KJC-AJC 440.3 of 1741 mm)."""
    from ..physics.anthropometry import DE_LEVA_STATURE_MM

    leg_ref = de_leva_male_mm("thigh", "HJC", "KJC") + de_leva_male_mm("shank", "KJC", "AJC")
    leg = np.mean(
        [
            np.linalg.norm(rest[f"{s}_knee"] - rest[f"{s}_hip"])
            + np.linalg.norm(rest[f"{s}_ankle"] - rest[f"{s}_knee"])
            for s in cv.SIDES
        ]
    )
    return float(leg * DE_LEVA_STATURE_MM["male"] / leg_ref)


def estimate_landmark(name: str, rest: dict[str, np.ndarray]) -> tuple[np.ndarray, str]:
    """Rest-pose position (model axes, metres) of a landmark the file lacks, and the method.

    The stature is estimated from the skeleton's legs (hip to knee to ankle) with de Leva's
    (1996) male mean proportions (thigh HJC-KJC plus shank KJC-AJC = 862.5 of 1741 mm); then
    head vertex: the head length VERT-CERV (242.9 / 1741 of stature) above the neck joint along
    the thoracic-to-neck direction; hand tip: the hand length WJC-MET3 (86.2 / 1741) beyond the
    wrist along the elbow-to-wrist direction; toe tip: 0.8 of the foot length HEEL-TTIP
    (258.1 / 1741) ahead of the ankle (along the toe base's horizontal direction when the file
    has one, else straight ahead) and the ankle height (0.039 of stature) below it, where the
    body model puts a toe tip.
    """
    from ..physics.anthropometry import DE_LEVA_STATURE_MM, HEEL_OFFSET_FRACTION
    from ..physics.bodymodel import ANKLE_HEIGHT_PER_HEIGHT

    reference = DE_LEVA_STATURE_MM["male"]
    stature = stature_from_legs(rest)

    def unit(v):
        return v / np.linalg.norm(v)

    if name == "head_vertex":
        length = stature * de_leva_male_mm("head", "VERT", "CERV") / reference
        point = rest["neck"] + length * unit(rest["neck"] - rest["thoracic"])
        return point, f"neck + {length:.3f} m along the upper trunk (de Leva head VERT-CERV)"
    side, kind = name.split("_", 1)
    if kind == "hand_tip":
        length = stature * de_leva_male_mm("hand", "WJC", "MET3") / reference
        wrist = rest[f"{side}_wrist"]
        point = wrist + length * unit(wrist - rest[f"{side}_elbow"])
        return point, f"wrist + {length:.3f} m along the forearm (de Leva hand WJC-MET3)"
    if kind == "toe_tip":
        foot = stature * de_leva_male_mm("foot", "HEEL", "TTIP") / reference
        ankle = rest[f"{side}_ankle"]
        forward = np.array([1.0, 0.0, 0.0])
        base = rest.get(f"{side}_toe_base")
        if base is not None and np.linalg.norm((base - ankle)[:2]) > 1e-6:
            forward = np.array([*(unit((base - ankle)[:2])), 0.0])
        point = (
            ankle
            + (1.0 - HEEL_OFFSET_FRACTION) * foot * forward
            - np.array([0.0, 0.0, ANKLE_HEIGHT_PER_HEIGHT * stature])
        )
        return point, (
            f"ankle + {(1.0 - HEEL_OFFSET_FRACTION) * foot:.3f} m ahead, "
            f"{ANKLE_HEIGHT_PER_HEIGHT * stature:.3f} m down (de Leva foot HEEL-TTIP)"
        )
    raise PoseImportError(f"no estimate for landmark {name!r}")


def _rest_frames(rest: dict[str, np.ndarray], source: str) -> dict[str, np.ndarray]:
    """Anatomical frame (3, 3) of each segment in the rest pose (see the module docstring)."""
    frames = {"pelvis": np.eye(3)}
    for seg in cv.SEGMENTS[1:]:
        origin = rest[cv.SEGMENT_PROXIMAL_JOINT[seg]]
        direction = rest[SEGMENT_DISTAL_POINT[seg]] - origin
        if np.linalg.norm(direction) < 1e-6:
            raise PoseImportError(
                f"{source}: segment {seg} has zero length in the rest pose "
                f"({cv.SEGMENT_PROXIMAL_JOINT[seg]} and {SEGMENT_DISTAL_POINT[seg]} coincide)"
            )
        if seg.endswith("_foot"):
            # Neutral ankle in the rest pose: the foot takes the shank's rest frame, turned
            # about the shank's long axis so that its x points along the foot.
            shank = frames[seg.replace("_foot", "_shank")]
            local = shank.T @ direction
            frames[seg] = shank @ cv.elementary_rotation("z", np.arctan2(local[1], local[0]))
            continue
        model_dir = np.array(
            [0.0, 0.0, 1.0 if seg in ("middle_trunk", "upper_trunk", "head") else -1.0]
        )
        try:
            frames[seg] = cv.minimal_rotation(model_dir, direction)
        except ValueError:
            raise PoseImportError(
                f"{source}: segment {seg} points opposite to its upright direction in the rest "
                "pose; check the up axis"
            ) from None
    return frames


def segment_origin(seg: str, source_points: dict[str, np.ndarray]) -> np.ndarray:
    """The origin of segment ``seg`` among ``source_points`` (name -> (3,) or (F, 3), m): its
    proximal joint centre, the pelvis origin for the pelvis."""
    j = cv.SEGMENT_PROXIMAL_JOINT[seg]
    return source_points["pelvis_origin" if j is None else j]


def _bvh_points(
    motion: BvhMotion,
    preset: SkeletonPreset,
    match: PresetMatch,
    a: np.ndarray,
    scale: float,
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], dict[str, str], np.ndarray]:
    """The joint centres and landmarks the preset finds in the file, in the rest pose (3,)
    and over the frames (F, 3), m, in model axes (``a`` (3, 3): file to model axes;
    ``scale``: metres per file unit), with the pelvis origin (the mid-point of the hip
    centres) and the landmarks the file lacks estimated from anthropometry (logged). Returns
    the rest points, the points over time, how each missing landmark was estimated and the
    joint rotations (F, J, 3, 3) of the file's hierarchy."""
    source = motion.source
    idx = {**match.joints, **match.landmarks}
    rest_pos, _ = forward_kinematics(motion, rest=True)
    pos, rot = forward_kinematics(motion)
    rest = {k: scale * (a @ rest_pos[0, i]) for k, i in idx.items()}
    points = {k: scale * np.einsum("ij,fj->fi", a, pos[:, i]) for k, i in idx.items()}
    rest["pelvis_origin"] = 0.5 * (rest["left_hip"] + rest["right_hip"])
    points["pelvis_origin"] = 0.5 * (points["left_hip"] + points["right_hip"])
    estimated = {}
    for lm in match.missing_landmarks:
        rest[lm], how = estimate_landmark(lm, rest)
        estimated[lm] = how
        log.warning(
            "%s: the file has none of %s for landmark %s; estimated from anthropometry: %s",
            source,
            list(preset.landmarks.get(lm, ())),
            lm,
            how,
        )
    return rest, points, estimated, rot


def _bvh_segment_rotations(
    motion: BvhMotion,
    preset: SkeletonPreset,
    match: PresetMatch,
    rot: np.ndarray,
    a: np.ndarray,
    rest_frames: dict[str, np.ndarray],
) -> dict[str, np.ndarray]:
    """Each segment's orientation (F, 3, 3) over time, ``A @ B(t) @ A.T @ R0``: ``B`` the
    rotation (of ``rot`` (F, J, 3, 3)) of the file joint that drives the segment (the
    preset's segment frame, else the segment's proximal joint; the root for the pelvis),
    ``A`` (3, 3) the file-to-model axes and ``R0`` the segment's rest frame."""
    seg_rot = {}
    for seg in cv.SEGMENTS:
        driver = preset.segment_frames.get(seg, motion.joints[0].name)
        if seg == "pelvis" or seg in preset.segment_frames:
            b = rot[:, _resolve(motion, (driver,), f"the frame of segment {seg}")]
        else:
            b = rot[:, match.joints[cv.SEGMENT_PROXIMAL_JOINT[seg]]]
        seg_rot[seg] = a @ b @ a.T @ rest_frames[seg]
    return seg_rot


def _bvh_skeleton(
    rest: dict[str, np.ndarray],
    points: dict[str, np.ndarray],
    rest_frames: dict[str, np.ndarray],
    seg_rot: dict[str, np.ndarray],
    estimated: dict[str, str],
    keep: np.ndarray,
    source: str,
    fold_warn_m: float,
) -> tuple[dict, dict[str, float]]:
    """Rest-pose points in their segment frames, and how far folded joints move them: the
    skeleton (every joint centre and landmark in its segment's rest frame, m from the
    segment origin; the segment lengths, m; the rest frames (3, 3)) and, per point not
    estimated, the largest distance (m) over the kept frames (``keep`` (F,) bool) between its
    rigid prediction from its segment and the file's point, logged above ``fold_warn_m``."""
    skeleton = {"joint_centres": {}, "landmarks": {}, "segment_lengths_m": {}}
    fold = {}
    placed = [(j, parent, "joint_centres") for j, (parent, _) in cv.JOINTS.items()]
    placed += [(lm, seg, "landmarks") for lm, seg in LANDMARK_SEGMENT.items() if lm in rest]
    for name, seg, kind in placed:
        local = rest_frames[seg].T @ (rest[name] - segment_origin(seg, rest))
        skeleton[kind][name] = {"segment": seg, "position_m": local.tolist()}
        if name in estimated:
            skeleton[kind][name]["estimated"] = True
            continue
        predicted = segment_origin(seg, points) + np.einsum("fij,j->fi", seg_rot[seg], local)
        fold[name] = float(np.max(np.linalg.norm(predicted - points[name], axis=1)[keep]))
    for seg in cv.SEGMENTS[1:]:
        skeleton["segment_lengths_m"][seg] = float(
            np.linalg.norm(rest[SEGMENT_DISTAL_POINT[seg]] - segment_origin(seg, rest))
        )
    skeleton["segment_lengths_m"]["pelvis"] = float(
        np.linalg.norm(rest["lumbar"] - rest["pelvis_origin"])
    )
    skeleton["rest_frames"] = {s: r.tolist() for s, r in rest_frames.items()}
    for name, d in fold.items():
        if d > fold_warn_m:
            log.warning(
                "%s: folded BVH joints move %s by up to %.3f m relative to its rigid segment",
                source,
                name,
                d,
            )
    return skeleton, fold


def _bvh_coordinate_values(
    seg_rot: dict[str, np.ndarray], points: dict[str, np.ndarray], keep: np.ndarray
) -> tuple[dict[str, np.ndarray], dict[str, int]]:
    """The model coordinates over all frames (F,): the root translation (m, the pelvis
    origin) and rotation (rad), and the Cardan joint angles (rad) of the relative segment
    rotations ``seg_rot`` (F, 3, 3); and per joint (and ``root``) the number of kept frames
    (``keep`` (F,) bool) near gimbal lock."""
    columns = {}
    root = cv.root_angles(seg_rot["pelvis"])
    for k, axis in enumerate(cv.ROOT_TRANSLATIONS):
        columns[f"{axis}_m"] = points["pelvis_origin"][:, k]
    for k, (name, _) in enumerate(cv.ROOT_ROTATIONS):
        columns[f"{name}_rad"] = root[:, k]
    gimbal = {}
    for joint, (parent, child) in cv.JOINTS.items():
        rel = np.swapaxes(seg_rot[parent], -1, -2) @ seg_rot[child]
        ang = cv.joint_angles(joint, rel)
        near = int(np.sum(np.abs(ang[keep, 1]) > GIMBAL_WARN_RAD))
        if near:
            gimbal[joint] = near
        for k, (name, _) in enumerate(cv.JOINT_HINGES[joint]):
            columns[f"{name}_rad"] = ang[:, k]
    near_root = int(np.sum(np.abs(root[keep, 1]) > GIMBAL_WARN_RAD))
    if near_root:
        gimbal["root"] = near_root
    return columns, gimbal


def import_bvh(
    motion: BvhMotion,
    preset: SkeletonPreset | str = AUTO_PRESET,
    *,
    metres_per_unit: float,
    up_axis: str,
    frame_rate_hz: float | None = None,
    drop_first_frame: bool = False,
    fold_warn_m: float | None = None,
    preset_dirs: tuple[str | Path, ...] = (),
) -> PoseTrack:
    """Turn a parsed BVH into model coordinates (see the module docstring for the method).

    Parameters
    ----------
    motion, preset
        The parsed file and the preset naming its joints: a SkeletonPreset, a preset's name,
        or ``"auto"`` to pick it from the hierarchy (:func:`detect_preset`, logged, and kept
        in ``quality['preset_choice']``).
    metres_per_unit
        Length of one file unit in metres (CMU: 0.0254 / 0.45 = 0.056444).
    up_axis
        The file's vertical, e.g. '+y'.
    frame_rate_hz
        Overrides the file's frame time when given.
    drop_first_frame
        Drop frame 0 (an artificial T-pose in many converted files). Time keeps the file's
        frame numbering: frame k is at ``k / rate`` seconds.
    fold_warn_m
        Log a warning when a folded joint moves a joint centre or end point by more than this.
    preset_dirs
        Extra preset directories for a preset given by name or detected.

    A head vertex, toe tip or hand tip that none of the preset's candidate names finds in the
    file is estimated from anthropometry (:func:`estimate_landmark`), logged as a warning,
    flagged in ``quality['estimated_landmarks']`` and marked ``estimated`` in the skeleton.
    Missing joints are an error.
    """
    if fold_warn_m is None:
        fold_warn_m = configured("import", "fold_warn_m")
    source = motion.source
    if not metres_per_unit > 0:
        raise PoseImportError(f"{source}: metres per file unit must be positive")
    preset, choice = resolve_preset(motion, preset, tuple(preset_dirs))
    a = file_to_model_axes(up_axis, preset.forward_axis)
    match = match_preset(motion, preset)
    if match.missing_joints:
        j = match.missing_joints[0]
        raise PoseImportError(
            f"{source}: none of {list(preset.candidates(j))} (for joint {j}) is in the file's "
            f"hierarchy; is the skeleton preset right (preset {preset.name!r})?"
        )
    idx = {**match.joints, **match.landmarks}
    rest, points, estimated, rot = _bvh_points(motion, preset, match, a, float(metres_per_unit))

    dt = 1.0 / frame_rate_hz if frame_rate_hz else motion.frame_time_s
    frame_index = np.arange(motion.frames.shape[0])
    keep = frame_index >= (1 if drop_first_frame else 0)
    if keep.sum() < 4:
        raise PoseImportError(f"{source}: fewer than 4 frames remain after import")
    _check_rest_pose(rest, source)
    rest_frames = _rest_frames({**rest, None: rest["pelvis_origin"]}, source)

    # Segment orientations over time: A @ B(t) @ A.T @ R0.
    seg_rot = _bvh_segment_rotations(motion, preset, match, rot, a, rest_frames)
    # Rest-pose points in their segment frames, and how far folded joints move them.
    skeleton, fold = _bvh_skeleton(
        rest, points, rest_frames, seg_rot, estimated, keep, source, fold_warn_m
    )
    columns, gimbal = _bvh_coordinate_values(seg_rot, points, keep)

    data = pd.DataFrame({"time_s": frame_index[keep] * dt})
    for col in coordinate_columns():
        values = columns[col][keep]
        data[col] = np.unwrap(values) if col.endswith("_rad") else values
    for joint, n in gimbal.items():
        log.warning("%s: %s is within 10 degrees of gimbal lock in %d frames", source, joint, n)
    quality = {
        "source_frame_time_s": motion.frame_time_s,
        "frame_time_s": dt,
        "dropped_first_frame": bool(drop_first_frame),
        "n_frames": int(keep.sum()),
        "fold_displacement_m": fold,
        "fold_warn_m": fold_warn_m,
        "gimbal_frames": gimbal,
        "preset": preset.name,
        "preset_choice": choice,
        "bvh_names": {k: motion.joint_names[i] for k, i in idx.items()},
        "estimated_landmarks": estimated,
        "landmarks_estimated": bool(estimated),
    }
    return PoseTrack(data=data, skeleton=skeleton, quality=quality)


def _check_rest_pose(rest: dict[str, np.ndarray], source: str) -> None:
    """Refuse a rest pose whose axes are evidently wrong (left on the right, not upright)."""
    lateral = rest["left_hip"] - rest["right_hip"]
    if lateral[1] <= 0:
        raise PoseImportError(
            f"{source}: in the rest pose the left hip lies to the right of the right hip; the "
            "up axis or the preset's forward axis is wrong, or the preset swaps the sides"
        )
    trunk = rest["neck"] - rest["pelvis_origin"]
    if trunk[2] < 0.7 * np.linalg.norm(trunk):
        raise PoseImportError(
            f"{source}: the trunk is not upright in the rest pose (pelvis to neck direction "
            f"{np.round(trunk / np.linalg.norm(trunk), 2).tolist()}); check the up axis"
        )


def read_angle_csv(path: str | Path, frame_rate_hz: float | None = None) -> PoseTrack:
    """Read a CSV of model coordinates: ``time_s``, ``pelvis_{x,y,z}_m`` and every angle as
    ``{coord}_rad`` or ``{coord}_deg``. With ``frame_rate_hz`` the time column is replaced by
    ``k / rate``. Raises PoseImportError naming the file and the missing or bad columns."""
    path = Path(path)
    try:
        raw = pd.read_csv(path, comment="#")
    except (OSError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise PoseImportError(f"{path}: cannot read as CSV ({exc})") from exc
    data = {}
    missing = []
    if "time_s" not in raw:
        missing.append("time_s")
    for coord in cv.COORDINATES:
        if coord in cv.ROOT_TRANSLATIONS:
            name = f"{coord}_m"
            if name in raw:
                data[name] = raw[name]
            else:
                missing.append(name)
        elif f"{coord}_rad" in raw:
            data[f"{coord}_rad"] = raw[f"{coord}_rad"]
        elif f"{coord}_deg" in raw:
            data[f"{coord}_rad"] = np.deg2rad(raw[f"{coord}_deg"])
        else:
            missing.append(f"{coord}_rad (or _deg)")
    if missing:
        raise PoseImportError(f"{path}: missing columns {missing}")
    frame = pd.DataFrame(data).apply(pd.to_numeric, errors="coerce").astype(float)
    time = pd.to_numeric(raw["time_s"], errors="coerce").to_numpy(float)
    bad_rows = np.flatnonzero(~np.isfinite(frame.to_numpy()).all(axis=1) | ~np.isfinite(time))
    if bad_rows.size:
        raise PoseImportError(
            f"{path}: rows {(bad_rows + 2).tolist()[:10]} (file lines) hold empty or "
            "non-numeric values"
        )
    file_steps = np.diff(time)
    file_step = float(np.median(file_steps)) if len(time) > 1 and np.all(file_steps > 0) else None
    if frame_rate_hz:
        time = np.arange(len(time)) / frame_rate_hz
    step = np.diff(time)
    if len(time) < 4 or np.any(step <= 0):
        raise PoseImportError(f"{path}: time_s must increase strictly over at least 4 rows")
    if np.ptp(step) > 1e-6 * np.median(step) + 1e-9:
        raise PoseImportError(
            f"{path}: time_s is not uniformly spaced (steps from {step.min():.6g} to "
            f"{step.max():.6g} s); resample the file or give a frame rate"
        )
    out = pd.DataFrame({"time_s": time})
    for col in coordinate_columns():
        values = frame[col].to_numpy()
        out[col] = np.unwrap(values) if col.endswith("_rad") else values
    quality = {
        "frame_time_s": float(np.median(step)),
        "source_frame_time_s": file_step,  # the file's own time step, for the frame-rate gate
        "n_frames": len(time),
    }
    return PoseTrack(data=out, skeleton={}, quality=quality)
