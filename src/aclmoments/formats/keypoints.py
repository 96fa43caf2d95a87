"""3-D keypoint and marker files (OpenSim .trc, keypoint CSV, .npz) and the keypoint sets.

A :class:`KeypointTrack` holds keypoint positions over time in the project's world axes
(x forward, y left, z up; metres) with a confidence in [0, 1] per keypoint and frame; NaN marks a
missing sample. The files
    ``trc``
        OpenSim marker file: tab-separated, header line 3 holds ``DataRate``, ``Units`` (``mm``
        or ``m``, honoured; the sheet's ``metres_per_unit`` must agree when given), line 4 the
        marker names (each over three columns), the data from line 6; empty cells are missing.
    ``keypoints`` (.csv)
        ``time_s`` (or ``frame`` with the sheet's ``frame_rate_hz``) and, per keypoint,
        ``<name>_x``, ``<name>_y``, ``<name>_z`` in file units (``metres_per_unit``) and an
        optional ``<name>_conf`` in [0, 1].
    ``keypoints`` (.npz)
        ``positions`` (frames, keypoints, 3), ``joint_names`` (keypoints,), ``fps`` and an
        optional ``confidence`` (frames, keypoints).
File axes become world axes through the case's ``up_axis``: the up axis becomes z, and of the
two others the first in x, y, z order becomes x (a heading is free in the model: the root's yaw).

Keypoint sets (YAML files in ``aclmoments/keypoint_sets``, or in a ``preset_dirs`` directory)
say where each keypoint lies on the model (:class:`KeypointDef`); see config/README.md.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .. import conventions as cv
from ..errors import InputError

log = logging.getLogger(__name__)

KEYPOINT_SET_DIR = Path(__file__).resolve().parents[1] / "keypoint_sets"
AUTO_SET = "auto"
#: Model points a keypoint may name (``point:``), with the segment each lies on.
MODEL_POINTS = {
    "pelvis_origin": "pelvis",
    "head_vertex": "head",
    **{f"{s}_hand_tip": f"{s}_hand" for s in cv.SIDES},
    **{
        f"{s}_{p}": f"{s}_foot"
        for s in cv.SIDES
        for p in ("toe", "heel", "forefoot_medial", "forefoot_lateral")
    },
}
TRC_UNITS = {"mm": 0.001, "cm": 0.01, "m": 1.0}


class KeypointError(InputError):
    """A keypoint file or keypoint set that cannot be used; the message names case and file."""


# --------------------------------------------------------------------------------------------
# Keypoint sets
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class KeypointDef:
    """Where one keypoint lies on the model.

    ``segment``: the model segment it moves with. ``joint``: the joint centre it marks (on the
    joint's child segment), or ``point``: a model point (:data:`MODEL_POINTS`), or neither (the
    segment's origin). ``offset`` (3,): added in the segment's frame, in units of the segment's
    length. ``calibrate``: its place on the segment is measured from the motion (median over the
    frames after a first fit without it). ``mean``: it is the mean of these file keypoints rather
    than a column of its own. ``weight``: its weight in the fit (times the confidence)."""

    name: str
    segment: str
    joint: str | None = None
    point: str | None = None
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    calibrate: bool = False
    mean: tuple[str, ...] = ()
    weight: float = 1.0
    #: A hip centre by Harrington et al.'s (2007) regression: the file's markers of the
    #: ``left_asis``, ``right_asis``, ``left_psis`` and ``right_psis``.
    hip_regression: tuple[tuple[str, str], ...] = ()

    def sources(self) -> tuple[str, ...]:
        """The file keypoints it is made of (itself unless derived)."""
        if self.hip_regression:
            return tuple(n for _, n in self.hip_regression)
        return self.mean or (self.name,)


HIP_REGRESSION_KEYS = ("left_asis", "right_asis", "left_psis", "right_psis")


def harrington_hip(markers: dict[str, np.ndarray], side: str) -> np.ndarray:
    """Hip joint centre (F, 3), m, by Harrington et al. (2007, J Biomech 40:595-602): from the
    mid-ASIS point, ``-0.24 PD - 9.9 mm`` anterior, ``-0.30 PW - 10.9 mm`` superior and
    ``0.33 PW + 7.3 mm`` lateral in the pelvis frame of the ASIS and PSIS markers
    (``markers``: HIP_REGRESSION_KEYS -> (F, 3)); PW the inter-ASIS distance, PD the distance
    of the mid-ASIS and mid-PSIS points (per frame)."""
    la, ra, lp, rp = (markers[k] for k in HIP_REGRESSION_KEYS)
    mid_asis, mid_psis = 0.5 * (la + ra), 0.5 * (lp + rp)
    left = la - ra
    pw = np.linalg.norm(left, axis=1, keepdims=True)
    left = left / pw
    fwd = mid_asis - mid_psis
    pd_ = np.linalg.norm(fwd, axis=1, keepdims=True)
    fwd = fwd - np.sum(fwd * left, axis=1, keepdims=True) * left
    fwd /= np.linalg.norm(fwd, axis=1, keepdims=True)
    up = np.cross(fwd, left)
    lateral = (1.0 if side == "left" else -1.0) * (0.33 * pw + 0.0073)
    return mid_asis + (-0.24 * pd_ - 0.0099) * fwd + (-0.30 * pw - 0.0109) * up + lateral * left


@dataclass(frozen=True)
class KeypointSet:
    """A named set of keypoints and where they lie on the model; ``unobserved``: coordinates the
    set is known not to observe (regularised to neutral, besides those found by the rank test
    of :mod:`aclmoments.estimation.inverse_kinematics`)."""

    name: str
    description: str
    keypoints: dict[str, KeypointDef]
    unobserved: tuple[str, ...] = ()
    source: str = ""

    def file_keypoints(self) -> list[str]:
        """Names the file must hold (every keypoint not derived as a mean)."""
        names = []
        for kp in self.keypoints.values():
            for n in kp.sources():
                if n not in names:
                    names.append(n)
        return names

    def by_joint(self) -> dict[str, str]:
        """Model joint -> keypoint marking its centre."""
        return {kp.joint: kp.name for kp in self.keypoints.values() if kp.joint}


def available_keypoint_sets(extra_dirs: tuple = ()) -> dict[str, Path]:
    """Set name -> YAML file: the package's sets, then any of the extra directories (a file
    whose top level has ``keypoints``) overriding one of the same name."""
    found = {p.stem: p for p in sorted(KEYPOINT_SET_DIR.glob("*.yaml"))}
    for directory in map(Path, extra_dirs):
        for path in sorted(directory.glob("*.yaml")):
            with open(path) as fh:
                raw = yaml.safe_load(fh)
            if isinstance(raw, dict) and "keypoints" in raw:
                found[path.stem] = path
    return found


def _segment_of(name: str, raw: dict, path: Path) -> str:
    if "joint" in raw:
        if raw["joint"] not in cv.JOINTS:
            raise KeypointError(f"{path}: keypoint {name}: unknown joint {raw['joint']!r}")
        return cv.JOINTS[raw["joint"]][1]
    if "point" in raw:
        if raw["point"] not in MODEL_POINTS:
            raise KeypointError(
                f"{path}: keypoint {name}: unknown point {raw['point']!r}; use one of "
                f"{sorted(MODEL_POINTS)}"
            )
        return MODEL_POINTS[raw["point"]]
    if raw.get("segment") not in cv.SEGMENTS:
        raise KeypointError(
            f"{path}: keypoint {name} needs a joint, a point or a segment of {list(cv.SEGMENTS)}"
        )
    return raw["segment"]


def load_keypoint_set(name: str, extra_dirs: tuple = ()) -> KeypointSet:
    """Load and check a keypoint set by name; raises KeypointError naming the file and key."""
    sets = available_keypoint_sets(extra_dirs)
    if name not in sets:
        raise KeypointError(f"unknown keypoint set {name!r}; available: {', '.join(sorted(sets))}")
    path = sets[name]
    with open(path) as fh:
        raw = yaml.safe_load(fh) or {}
    unknown = set(raw) - {"name", "description", "source", "keypoints", "unobserved"}
    if unknown:
        raise KeypointError(f"{path}: unknown keys {sorted(unknown)}")
    keypoints = {}
    allowed = {
        "joint",
        "point",
        "segment",
        "offset",
        "calibrate",
        "mean",
        "weight",
        "hip_regression",
    }
    for kp, spec in (raw.get("keypoints") or {}).items():
        spec = spec or {}
        if set(spec) - allowed:
            raise KeypointError(
                f"{path}: keypoint {kp}: unknown keys {sorted(set(spec) - allowed)}"
            )
        segment = _segment_of(kp, spec, path)
        if "segment" in spec and spec["segment"] != segment:
            raise KeypointError(f"{path}: keypoint {kp}: segment {spec['segment']!r} disagrees")
        offset = tuple(float(v) for v in spec.get("offset", (0.0, 0.0, 0.0)))
        regression = spec.get("hip_regression") or {}
        if regression and (
            sorted(regression) != sorted(HIP_REGRESSION_KEYS)
            or not str(spec.get("joint", "")).endswith("_hip")
        ):
            raise KeypointError(
                f"{path}: keypoint {kp}: hip_regression marks a hip centre (joint: <side>_hip) "
                f"and names the markers {list(HIP_REGRESSION_KEYS)}"
            )
        if len(offset) != 3:
            raise KeypointError(f"{path}: keypoint {kp}: offset must have three values")
        keypoints[str(kp)] = KeypointDef(
            str(kp),
            segment,
            spec.get("joint"),
            spec.get("point"),
            offset,
            bool(spec.get("calibrate", False)),
            tuple(spec.get("mean") or ()),
            float(spec.get("weight", 1.0)),
            tuple((k, str(regression[k])) for k in HIP_REGRESSION_KEYS) if regression else (),
        )
    if not keypoints:
        raise KeypointError(f"{path}: no keypoints")
    unobserved = tuple(raw.get("unobserved") or ())
    bad = [c for c in unobserved if c not in cv.ANGLE_COORDINATES]
    if bad:
        raise KeypointError(f"{path}: 'unobserved' names unknown coordinates {bad}")
    for side in cv.SIDES:
        for joint in ("hip", "knee", "ankle"):
            if not any(k.joint == f"{side}_{joint}" for k in keypoints.values()):
                raise KeypointError(f"{path}: no keypoint marks the {side}_{joint} centre")
    return KeypointSet(
        str(raw.get("name", name)),
        str(raw.get("description", "")),
        keypoints,
        unobserved,
        str(path),
    )


def choose_keypoint_set(
    names: list[str], spec: str | None, extra_dirs: tuple = (), *, where: str = ""
) -> tuple[KeypointSet, dict]:
    """The set named by the case, or with ``auto`` (or empty) the set whose file keypoints all
    appear in ``names`` with the most keypoints (ties: a set of an extra directory, then the
    name). Returns the set and a JSON-able report of the choice."""
    if spec and str(spec).strip().lower() not in (AUTO_SET, "none", "nan", ""):
        chosen = load_keypoint_set(str(spec), extra_dirs)
        return chosen, {"method": "named", "chosen": chosen.name}
    present = set(names)
    report = {"method": "auto", "candidates": {}}
    complete = []
    for name in available_keypoint_sets(extra_dirs):
        kset = load_keypoint_set(name, extra_dirs)
        missing = [n for n in kset.file_keypoints() if n not in present]
        report["candidates"][name] = {"missing": missing[:10], "n_missing": len(missing)}
        if not missing:
            complete.append(kset)
    if not complete:
        closest = sorted(report["candidates"].items(), key=lambda kv: kv[1]["n_missing"])[:3]
        detail = "; ".join(f"{n} lacks {c['missing'][:4]}" for n, c in closest)
        raise KeypointError(
            f"{where}: no keypoint set fits the file's keypoint names (closest: {detail}); name "
            "one in skeleton_preset or write one (config/README.md, 'Keypoint sets')"
        )
    best = max(complete, key=lambda s: (len(s.file_keypoints()), s.name))
    report["chosen"] = best.name
    log.info("%s: keypoint set %r chosen automatically", where, best.name)
    return best, report


# --------------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------------


@dataclass
class KeypointTrack:
    """Keypoint positions over time: ``time_s`` (F,), ``names`` (K), ``positions_m`` (F, K, 3)
    world axes (NaN where missing), ``confidence`` (F, K) in [0, 1] (0 where missing),
    ``source`` the file, ``info`` what the reader learned (units, file rate)."""

    time_s: np.ndarray
    names: list[str]
    positions_m: np.ndarray
    confidence: np.ndarray
    source: str
    info: dict = field(default_factory=dict)

    def index(self) -> dict[str, int]:
        return {n: k for k, n in enumerate(self.names)}


def file_to_world_axes(up_axis: str | None) -> np.ndarray:
    """Rotation A (3, 3), ``p_world = A @ p_file``: the file's up axis becomes z and the first
    other file axis (x, y, z order) x; a proper rotation."""
    spec = (up_axis or "+z").strip().lower()
    sign = -1.0 if spec.startswith("-") else 1.0
    letter = spec.lstrip("+-")
    if letter not in ("x", "y", "z"):
        raise KeypointError(f"up axis {up_axis!r} is not one of +x, -x, +y, -y, +z, -z")
    up = sign * np.eye(3)["xyz".index(letter)]
    forward = np.eye(3)[[k for k in range(3) if k != "xyz".index(letter)][0]]
    return np.stack([forward, np.cross(up, forward), up])


def _uniform_time(time: np.ndarray, rate_hz: float | None, where: str) -> tuple[np.ndarray, float]:
    """The track's time (F,) and the file's own step (s): ``k / rate`` from the file's first
    time when the sheet gives a rate; refuses non-increasing or non-uniform time."""
    time = np.asarray(time, float)
    if len(time) < 4 or not np.all(np.isfinite(time)):
        raise KeypointError(f"{where}: fewer than 4 frames, or a time that is not a number")
    step = np.diff(time)
    if np.any(step <= 0):
        frame = int(np.argmax(step <= 0)) + 1
        raise KeypointError(f"{where}: time does not increase at frame {frame}")
    file_step = float(np.median(step))
    if rate_hz:
        return time[0] + np.arange(len(time)) / float(rate_hz), file_step
    if np.ptp(step) > 1e-3 * file_step + 1e-9:
        raise KeypointError(
            f"{where}: time is not uniformly spaced (steps {step.min():.6g} to {step.max():.6g} "
            "s); resample the file or give frame_rate_hz"
        )
    return time[0] + np.arange(len(time)) * file_step, file_step


def _to_world(raw: np.ndarray, scale: float, up_axis: str | None) -> np.ndarray:
    return scale * np.einsum("ij,fkj->fki", file_to_world_axes(up_axis), raw)


def read_trc(
    path: str | Path,
    *,
    up_axis: str | None = "+y",
    metres_per_unit: float | None = None,
    frame_rate_hz: float | None = None,
    case_id: str = "",
) -> KeypointTrack:
    """An OpenSim .trc marker file (see the module docstring); markers whose columns are all
    empty are dropped (logged)."""
    where = f"case {case_id}: {path}" if case_id else str(path)
    try:
        lines = Path(path).read_text(errors="replace").splitlines()
    except OSError as exc:
        raise KeypointError(f"{where}: cannot read ({exc})") from exc
    if len(lines) < 7 or not lines[0].startswith("PathFileType"):
        raise KeypointError(f"{where}: not a .trc file (no PathFileType header)")
    keys, values = lines[1].split("\t"), lines[2].split("\t")
    header = {k.strip(): v.strip() for k, v in zip(keys, values, strict=False)}
    units = header.get("Units", "").lower()
    if units not in TRC_UNITS:
        raise KeypointError(f"{where}: header Units {units!r} is not one of {list(TRC_UNITS)}")
    scale = TRC_UNITS[units]
    if metres_per_unit and abs(float(metres_per_unit) / scale - 1.0) > 1e-6:
        raise KeypointError(
            f"{where}: the header says Units {units} ({scale:g} m) but metres_per_unit is "
            f"{float(metres_per_unit):g}; leave metres_per_unit empty or correct it"
        )
    names = [n.strip() for n in lines[3].split("\t")[2:] if n.strip()]
    rows = [ln.split("\t") for ln in lines[5:] if ln.strip()]
    width = 2 + 3 * len(names)
    table = np.full((len(rows), width), np.nan)
    for i, row in enumerate(rows):
        cells = [c.strip() for c in row[:width]]
        table[i, : len(cells)] = [float(c) if c else np.nan for c in cells]
    raw = table[:, 2:].reshape(len(rows), len(names), 3)
    empty = [n for k, n in enumerate(names) if np.all(np.isnan(raw[:, k]))]
    if empty:
        log.info("%s: markers without any data dropped: %s", where, empty)
    keep = [k for k, n in enumerate(names) if n not in empty]
    try:
        header_rate = float(header.get("DataRate", "nan"))
    except ValueError:
        header_rate = float("nan")
    rate = frame_rate_hz or (header_rate if header_rate > 0 else None)
    time, file_step = _uniform_time(table[:, 1], rate, where)
    if not frame_rate_hz and rate:
        # The time column is often rounded (to 1 ms): it must agree with DataRate to a quarter
        # of a frame.
        worst = float(np.max(np.abs(table[:, 1] - time)))
        if worst > 0.25 / rate:
            raise KeypointError(
                f"{where}: the Time column departs from DataRate {rate:g} Hz by up to "
                f"{worst:.4g} s; give frame_rate_hz in the sheet"
            )
        file_step = 1.0 / rate
    pos = _to_world(raw[:, keep], scale, up_axis)
    conf = np.where(np.isnan(pos).any(axis=2), 0.0, 1.0)
    info = {
        "units": units,
        "metres_per_unit": scale,
        "header_rate_hz": header.get("DataRate"),
        "empty_markers": empty,
        "source_frame_time_s": file_step,
    }
    return KeypointTrack(time, [names[k] for k in keep], pos, conf, str(path), info)


def _confidence(conf: np.ndarray, names: list[str], where: str) -> np.ndarray:
    conf = np.asarray(conf, float)
    bad = ~((conf >= 0.0) & (conf <= 1.0)) & np.isfinite(conf)
    if bad.any():
        f, k = (int(i) for i in np.argwhere(bad)[0])
        raise KeypointError(
            f"{where}: keypoint {names[k]}: confidence {conf[f, k]:g} at frame {f} is outside "
            "[0, 1]"
        )
    return np.where(np.isfinite(conf), conf, 0.0)


def read_keypoint_csv(
    path: str | Path,
    *,
    up_axis: str | None = "+z",
    metres_per_unit: float | None = None,
    frame_rate_hz: float | None = None,
    case_id: str = "",
) -> KeypointTrack:
    """A keypoint CSV (see the module docstring)."""
    where = f"case {case_id}: {path}" if case_id else str(path)
    try:
        raw = pd.read_csv(path, comment="#")
    except (OSError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise KeypointError(f"{where}: cannot read as CSV ({exc})") from exc
    if "time_s" in raw:
        time = pd.to_numeric(raw["time_s"], errors="coerce").to_numpy(float)
    elif "frame" in raw:
        if not frame_rate_hz:
            raise KeypointError(f"{where}: a 'frame' column needs frame_rate_hz in the sheet")
        time = pd.to_numeric(raw["frame"], errors="coerce").to_numpy(float) / float(frame_rate_hz)
    else:
        raise KeypointError(f"{where}: missing column 'time_s' (or 'frame' with frame_rate_hz)")
    names = sorted(
        {c[:-2] for c in raw.columns if c.endswith(("_x", "_y", "_z"))},
        key=lambda n: list(raw.columns).index(f"{n}_x") if f"{n}_x" in raw else 0,
    )
    for n in names:
        lacking = [f"{n}_{a}" for a in "xyz" if f"{n}_{a}" not in raw]
        if lacking:
            raise KeypointError(f"{where}: keypoint {n}: missing columns {lacking}")
    if not names:
        raise KeypointError(f"{where}: no keypoint columns '<name>_x', '<name>_y', '<name>_z'")
    xyz = np.stack(
        [raw[[f"{n}_{a}" for a in "xyz"]].apply(pd.to_numeric, errors="coerce") for n in names],
        axis=1,
    ).astype(float)
    conf = np.stack(
        [
            pd.to_numeric(raw[f"{n}_conf"], errors="coerce").to_numpy(float)
            if f"{n}_conf" in raw
            else np.ones(len(raw))
            for n in names
        ],
        axis=1,
    )
    conf = _confidence(conf, names, where)
    time, file_step = _uniform_time(time, frame_rate_hz if "time_s" in raw else None, where)
    pos = _to_world(xyz, float(metres_per_unit or 1.0), up_axis)
    conf = np.where(np.isnan(pos).any(axis=2), 0.0, conf)
    info = {"metres_per_unit": float(metres_per_unit or 1.0), "source_frame_time_s": file_step}
    return KeypointTrack(time, names, pos, conf, str(path), info)


def read_keypoint_npz(
    path: str | Path,
    *,
    up_axis: str | None = "+z",
    metres_per_unit: float | None = None,
    frame_rate_hz: float | None = None,
    case_id: str = "",
) -> KeypointTrack:
    """A keypoint .npz (see the module docstring); the sheet's rate replaces ``fps``."""
    where = f"case {case_id}: {path}" if case_id else str(path)
    try:
        data = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise KeypointError(f"{where}: cannot read as .npz ({exc})") from exc
    missing = [k for k in ("positions", "joint_names") if k not in data]
    if missing or ("fps" not in data and not frame_rate_hz):
        missing += [] if "fps" in data or frame_rate_hz else ["fps"]
        raise KeypointError(f"{where}: missing arrays {missing}")
    pos = np.asarray(data["positions"], float)
    names = [str(n) for n in data["joint_names"]]
    if pos.ndim != 3 or pos.shape[1:] != (len(names), 3):
        raise KeypointError(
            f"{where}: positions has shape {pos.shape}, expected (frames, {len(names)}, 3)"
        )
    rate = float(frame_rate_hz or data["fps"])
    if not rate > 0:
        raise KeypointError(f"{where}: fps must be positive")
    conf = data["confidence"] if "confidence" in data else np.ones(pos.shape[:2])
    conf = _confidence(conf, names, where)
    time = np.arange(len(pos)) / rate
    file_rate = float(data["fps"]) if "fps" in data else rate
    pos = _to_world(pos, float(metres_per_unit or 1.0), up_axis)
    conf = np.where(np.isnan(pos).any(axis=2), 0.0, conf)
    info = {"metres_per_unit": float(metres_per_unit or 1.0), "source_frame_time_s": 1 / file_rate}
    return KeypointTrack(time, names, pos, conf, str(path), info)


def read_keypoint_file(path: str | Path, fmt: str, **kwargs) -> KeypointTrack:
    """A ``trc`` or ``keypoints`` (.csv / .npz) file by the sheet's format."""
    suffix = Path(path).suffix.lower()
    if fmt == "trc":
        return read_trc(path, **kwargs)
    if suffix == ".npz":
        return read_keypoint_npz(path, **kwargs)
    return read_keypoint_csv(path, **kwargs)


# --------------------------------------------------------------------------------------------
# Gaps
# --------------------------------------------------------------------------------------------


def nan_runs(missing: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) frame of every run of True in ``missing`` (F,)."""
    padded = np.concatenate([[False], np.asarray(missing, bool), [False]])
    edges = np.flatnonzero(np.diff(padded.astype(int)))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def fill_gaps(
    track: KeypointTrack, used: list[str], max_gap_frames: int, *, where: str
) -> dict[str, list[list[int]]]:
    """Fill the missing runs of the ``used`` keypoints in place: runs of at most
    ``max_gap_frames`` inside the record by a cubic spline through the valid frames (linear when
    fewer than 4), with the confidence of the frames on either side times 0.5. A longer run, or
    a run at the start or end of the record, raises a KeypointError naming the keypoint and the
    frames. Returns keypoint -> [[first, last], ...] of the filled runs."""
    from scipy.interpolate import CubicSpline

    filled: dict[str, list[list[int]]] = {}
    idx = track.index()
    n = len(track.time_s)
    for name in used:
        if name not in idx:
            continue  # derive_means names a keypoint the file lacks
        k = idx[name]
        missing = np.isnan(track.positions_m[:, k]).any(axis=1)
        runs = nan_runs(missing)
        if not runs:
            continue
        for a, b in runs:
            length = b - a + 1
            if length > max_gap_frames or a == 0 or b == n - 1:
                why = (
                    f"longer than the {max_gap_frames} frames that may be filled"
                    if length > max_gap_frames
                    else "at the end of the record, where it cannot be interpolated"
                )
                raise KeypointError(
                    f"{where}: keypoint {name}: missing in frames {a}-{b} "
                    f"({length} frames, {track.time_s[a]:.4g}-{track.time_s[b]:.4g} s), {why}"
                )
        good = np.flatnonzero(~missing)
        t = track.time_s
        for axis in range(3):
            y = track.positions_m[good, k, axis]
            if len(good) >= 4:
                track.positions_m[missing, k, axis] = CubicSpline(t[good], y)(t[missing])
            else:
                track.positions_m[missing, k, axis] = np.interp(t[missing], t[good], y)
        for a, b in runs:
            track.confidence[a : b + 1, k] = 0.5 * min(
                track.confidence[a - 1, k], track.confidence[b + 1, k]
            )
        filled[name] = [[a, b] for a, b in runs]
        log.warning("%s: keypoint %s: gaps filled in frames %s", where, name, filled[name])
    return filled


#: Label swaps: keypoints nearer than this to each other (m, at the predicted positions) may
#: have swapped labels; a swap is undone when it leaves them at most this fraction of the
#: distance from their predicted places, which must be at least SWAP_MIN_JUMP_M.
SWAP_NEAR_M = 0.15
SWAP_GAIN = 0.3
SWAP_MIN_JUMP_M = 0.02


def unswap_labels(track: KeypointTrack, used: list[str], *, where: str) -> dict[str, list[int]]:
    """Undo label swaps of nearby keypoints (a marker labelled as its neighbour in some
    frames), in place: frame by frame, each keypoint's place predicted from the two frames
    before (constant velocity); two keypoints nearer than ``SWAP_NEAR_M`` whose labels,
    exchanged, bring both much nearer their predicted places (``SWAP_GAIN``) are exchanged in
    that frame. Where the exchanged labelling holds in most frames the first frames were the
    swapped ones and the exchange is reversed. Returns keypoint -> frames changed (logged)."""
    idx = [track.index()[n] for n in used if n in track.index()]
    used = [n for n in used if n in track.index()]
    pos = track.positions_m[:, idx].copy()
    conf = track.confidence[:, idx].copy()
    n, k = pos.shape[:2]
    state = np.tile(np.arange(k), (n, 1))  # state[f, i]: the file column that is keypoint i
    for f in range(1, n):
        pred = pos[f - 1] if f == 1 else 2.0 * pos[f - 1] - pos[f - 2]
        cur = pos[f]
        if np.isnan(cur).any() or np.isnan(pred).any():
            continue
        jump = np.linalg.norm(cur - pred, axis=1)
        cross = np.linalg.norm(cur[None, :, :] - pred[:, None, :], axis=2)  # [i, j]: j at i
        near = np.linalg.norm(pred[:, None] - pred[None, :], axis=2) < SWAP_NEAR_M
        keep = jump[:, None] + jump[None, :]
        swap = cross + cross.T
        good = near & (swap < SWAP_GAIN * keep) & (keep > 2 * SWAP_MIN_JUMP_M)
        np.fill_diagonal(good, False)
        done = set()
        for i, j in zip(*np.nonzero(np.triu(good)), strict=True):
            if i in done or j in done:
                continue
            done |= {i, j}
            pos[f, [i, j]] = pos[f, [j, i]]
            conf[f, [i, j]] = conf[f, [j, i]]
            state[f, [i, j]] = state[f, [j, i]]
    changed = state != np.arange(k)[None]
    for i in np.flatnonzero(changed.mean(axis=0) > 0.5):
        # The first frames were the swapped ones: the majority labelling is the file's own.
        partner = np.bincount(state[changed[:, i], i]).argmax()
        state[:, i] = np.where(state[:, i] != i, i, partner)
    if (changed.mean(axis=0) > 0.5).any():
        rows = np.arange(n)[:, None]
        pos = track.positions_m[:, idx][rows, state]
        conf = track.confidence[:, idx][rows, state]
        changed = state != np.arange(k)[None]
    track.positions_m[:, idx] = pos
    track.confidence[:, idx] = conf
    out = {used[i]: np.flatnonzero(changed[:, i]).tolist() for i in range(k) if changed[:, i].any()}
    if out:
        log.warning("%s: swapped labels undone (keypoint: frames): %s", where, out)
    return out


def derive_means(track: KeypointTrack, kset: KeypointSet, *, where: str) -> KeypointTrack:
    """The track with the keypoints the set derives as means of others, and only the set's
    keypoints (in the set's order); a keypoint of the set missing from the file raises."""
    idx = track.index()
    lacking = [n for n in kset.file_keypoints() if n not in idx]
    if lacking:
        raise KeypointError(
            f"{where}: keypoint {lacking[0]}: not in the file (keypoint set {kset.name}; also "
            f"missing: {lacking[1:6]})"
            if len(lacking) > 1
            else f"{where}: keypoint {lacking[0]}: not in the file (keypoint set {kset.name})"
        )
    pos, conf = [], []
    for kp in kset.keypoints.values():
        members = [idx[n] for n in kp.sources()]
        if kp.hip_regression:
            markers = {k: track.positions_m[:, idx[n]] for k, n in kp.hip_regression}
            pos.append(harrington_hip(markers, kp.joint.split("_")[0]))
        else:
            pos.append(track.positions_m[:, members].mean(axis=1))
        conf.append(track.confidence[:, members].min(axis=1))
    out = KeypointTrack(
        track.time_s,
        list(kset.keypoints),
        np.stack(pos, axis=1),
        np.stack(conf, axis=1),
        track.source,
        dict(track.info),
    )
    return out
