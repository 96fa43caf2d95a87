"""A case's input files read by the columns of its cases-sheet row: the pose track (BVH, CSV or
an OpenSim model with its IK motion) and, where the case has one, the measured force.

These are the calls the import and grf stages make; ``case`` is one row of the cases sheet as a
dict (config/README.md), paths relative to ``base_dir``.
"""

from __future__ import annotations

import math
from pathlib import Path

from .bvh import read_bvh
from .forceplate import ForceDataError, read_c3d_force_plates
from .forceplate import read_external_loads as _read_external_loads
from .pose import AUTO_PRESET, PoseTrack, import_bvh, read_angle_csv


def _given(case: dict, key: str):
    value = case.get(key)
    if value is None or (isinstance(value, float) and math.isnan(value)) or value == "":
        return None
    return value


def read_case_pose(
    case: dict,
    *,
    base_dir: str | Path = ".",
    preset_dirs: tuple = (),
    fold_warn_m: float,
    keypoints: dict | None = None,
) -> PoseTrack:
    """The case's pose track by its ``format``: ``bvh`` (``skeleton_preset``, ``auto`` by
    default; ``metres_per_unit``, ``up_axis``, ``frame_rate_hz``, ``drop_first_frame``),
    ``csv`` (``frame_rate_hz``), ``opensim`` (``model_file``, ``body_map``, ``height_m``,
    ``frame_rate_hz``), or ``trc`` and ``keypoints`` (``skeleton_preset`` naming the keypoint
    set, ``metres_per_unit`` (keypoints), ``up_axis``, ``frame_rate_hz``, ``height_m``,
    ``sex``; fitted by inverse kinematics with the ``import.keypoints`` section
    ``keypoints``)."""
    base = Path(base_dir)
    pose_file = base / case["pose_file"]
    rate = _given(case, "frame_rate_hz")
    rate = float(rate) if rate is not None else None
    fmt = case["format"]
    if fmt == "bvh":
        return import_bvh(
            read_bvh(pose_file),
            _given(case, "skeleton_preset") or AUTO_PRESET,
            metres_per_unit=float(_given(case, "metres_per_unit") or 1.0),
            up_axis=_given(case, "up_axis") or "+y",
            frame_rate_hz=rate,
            drop_first_frame=bool(_given(case, "drop_first_frame") or False),
            fold_warn_m=fold_warn_m,
            preset_dirs=tuple(preset_dirs),
        )
    if fmt == "csv":
        return read_angle_csv(pose_file, frame_rate_hz=rate)
    if fmt == "opensim":
        from .opensim_io import import_opensim

        body_map = _given(case, "body_map")
        if body_map is not None and Path(str(body_map)).suffix:
            body_map = base / str(body_map)
        height = _given(case, "height_m")
        return import_opensim(
            base / case["model_file"],
            pose_file,
            body_map=body_map,
            height_m=float(height) if height is not None else None,
            frame_rate_hz=rate,
            fold_warn_m=fold_warn_m,
        )
    if fmt in ("trc", "keypoints"):
        from ..estimation.keypoint_import import KeypointSettings, import_keypoints

        fields = {k: _given(case, k) for k in case}
        return import_keypoints(
            fields,
            pose_file,
            settings=KeypointSettings.from_config(keypoints or {}),
            preset_dirs=tuple(preset_dirs),
        )
    raise ValueError(f"case {case.get('case_id')!r}: unknown format {fmt!r}")


def parse_plate_feet(text: str | None) -> dict[int, str] | None:
    """``"1:right,2:left"`` -> ``{1: "right", 2: "left"}``; None for an empty cell."""
    if not text:
        return None
    out = {}
    for item in str(text).split(","):
        plate, side = item.split(":")
        out[int(plate)] = side.strip()
    return out


def read_case_force(
    case: dict,
    *,
    base_dir: str | Path = ".",
    foot_points: dict | None = None,
    threshold_N: float,
) -> tuple[object, dict] | None:
    """The case's measured force as a load table (world frame) and its info, or None when the
    case has no ``force_file``. A ``.mot``/``.sto`` needs ``external_loads_file``; a ``.c3d``
    takes ``force_plate_feet`` or else ``foot_points`` (side -> (time_s, (N, 3)) world
    positions, e.g. the ankles from the kinematics) to assign its platforms."""
    force_file = _given(case, "force_file")
    if force_file is None:
        return None
    base = Path(base_dir)
    path = base / str(force_file)
    suffix = path.suffix.lower()
    if suffix in (".mot", ".sto"):
        xml = _given(case, "external_loads_file")
        if xml is None:
            raise ForceDataError(
                f"case {case.get('case_id')!r}: force_file {force_file!r} is an OpenSim "
                "storage file; the column 'external_loads_file' must name its ExternalLoads .xml"
            )
        return _read_external_loads(base / str(xml), path, threshold_N=threshold_N)
    if suffix == ".c3d":
        return read_c3d_force_plates(
            path,
            foot_of_plate=parse_plate_feet(_given(case, "force_plate_feet")),
            foot_points=foot_points,
            threshold_N=threshold_N,
        )
    raise ForceDataError(
        f"case {case.get('case_id')!r}: force_file {force_file!r} is neither an OpenSim .mot "
        "nor a .c3d"
    )
