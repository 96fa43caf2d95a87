"""One function per workflow stage: read the stage's inputs, compute, write its outputs.

The Snakemake scripts in ``workflow/scripts`` only call these; a user can call them directly to
run a stage outside the workflow. ``case`` is one row of the cases sheet as a dict (see
config/README.md for the columns).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

from .bvh import read_bvh
from .io import read_table, write_table
from .kinematics import SmoothingSettings, compute_kinematics
from .pose import import_bvh, load_preset, read_angle_csv

log = logging.getLogger(__name__)

WORLD_FRAME = (
    "world: x = the skeleton's rest-pose forward direction, y = its left, z = up; origin of "
    "the pose file; SI units; angles per aclmoments.conventions"
)


def _optional(case: dict, key: str) -> float | None:
    value = case.get(key)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    return float(value)


def case_summary(case: dict) -> dict:
    """The subject and event fields of a case, for the metadata of its outputs."""
    return {
        "body_mass_kg": float(case["body_mass_kg"]),
        "height_m": float(case["height_m"]),
        "sex": case["sex"],
        "injured_side": case["injured_side"],
        "ic_time_s": _optional(case, "ic_time_s"),
        "source": case.get("source", ""),
    }


def import_case(
    case: dict,
    out_path: str | Path,
    *,
    preset_dirs: tuple = (),
    fold_warn_m: float = 0.02,
    base_dir: str | Path = ".",
) -> None:
    """Import the case's pose file into ``pose.parquet``."""
    pose_file = Path(base_dir) / case["pose_file"]
    rate = _optional(case, "frame_rate_hz")
    log.info("case %s: importing %s (%s)", case["case_id"], pose_file, case["format"])
    if case["format"] == "bvh":
        motion = read_bvh(pose_file)
        preset = load_preset(case["skeleton_preset"], tuple(preset_dirs))
        track = import_bvh(
            motion,
            preset,
            metres_per_unit=float(case["metres_per_unit"]),
            up_axis=case["up_axis"],
            frame_rate_hz=rate,
            drop_first_frame=bool(case["drop_first_frame"]),
            fold_warn_m=fold_warn_m,
        )
    else:
        track = read_angle_csv(pose_file, frame_rate_hz=rate)
    params = {
        k: case.get(k)
        for k in (
            "pose_file",
            "format",
            "skeleton_preset",
            "metres_per_unit",
            "up_axis",
            "drop_first_frame",
        )
    }
    params["frame_rate_hz"] = rate
    write_table(
        track.data,
        out_path,
        case_id=case["case_id"],
        stage="import",
        frame=WORLD_FRAME,
        params=params,
        extra={"skeleton": track.skeleton, "quality": track.quality, "case": case_summary(case)},
    )
    log.info("case %s: %d frames written to %s", case["case_id"], len(track.data), out_path)


def kinematics_case(
    pose_path: str | Path,
    out_path: str | Path,
    *,
    case: dict,
    analysis_rate_hz: float,
    smoothing: dict,
) -> None:
    """Smooth and differentiate ``pose.parquet`` into ``kinematics.parquet``."""
    pose, pose_meta = read_table(pose_path)
    settings = SmoothingSettings.from_config(smoothing)
    start, end = _optional(case, "window_start_s"), _optional(case, "window_end_s")
    window = None
    if start is not None or end is not None:
        t = pose["time_s"]
        window = (
            start if start is not None else float(t.iloc[0]),
            end if end is not None else float(t.iloc[-1]),
        )
    kin, info = compute_kinematics(
        pose, analysis_rate_hz=analysis_rate_hz, settings=settings, window_s=window
    )
    log.info("case %s: %s", case["case_id"], info)
    write_table(
        kin,
        out_path,
        case_id=case["case_id"],
        stage="kinematics",
        frame=pose_meta.get("frame", WORLD_FRAME),
        params={
            "analysis_rate_hz": analysis_rate_hz,
            "smoothing": smoothing,
            "window_s": list(window) if window else None,
        },
        extra={
            "smoothing_info": info,
            "skeleton": pose_meta.get("skeleton", {}),
            "case": case_summary(case),
        },
    )
