"""Stages 1-2 of a case: the pose import and the kinematics (smoothed, differentiated, on the
analysis grid)."""

from __future__ import annotations

import logging

import numpy as np

from ..formats import io
from .settings import ImportSettings, KinematicsSettings
from .tables import StageTable

log = logging.getLogger(__name__)


def import_pose(
    case: dict, files: dict, settings: ImportSettings, *, base_dir: str = "."
) -> StageTable:
    """The case's pose file (BVH through a skeleton preset, CSV, or an OpenSim model and its
    motion) in model coordinates, with the import gates run (a failed one raises before any
    output). ``case``: the import's columns of the row (:func:`~aclmoments.pipeline.settings.
    import_params`); ``files``: ``pose_file`` (and ``model_file`` of an OpenSim case)."""
    from ..formats.bvh import read_bvh
    from ..formats.inputs import read_case_pose
    from ..outputs.qc import check_bvh_values, check_import
    from .settings import KINEMATICS_FIELDS

    source = str(files["pose_file"])
    gates, motion = [], None
    if case["format"] == "bvh":
        motion = read_bvh(source)
        gates = check_bvh_values(case, motion, source=source)
    track = read_case_pose(
        {**case, **files},
        base_dir=base_dir,
        preset_dirs=settings.preset_dirs,
        fold_warn_m=settings.fold_warn_m,
        keypoints=settings.keypoints,
    )
    gates = repair_track(case, track, settings, gates, motion)
    track.quality["gates"] = check_import(case, track, source=source, before=gates)
    import_fields = [k for k in case if k not in ("case_id", *KINEMATICS_FIELDS)]
    return StageTable(
        track.data,
        "import",
        io.WORLD_FRAME,
        params={
            **{k: case[k] for k in import_fields},
            "fold_warn_m": settings.fold_warn_m,
            **({"keypoints": settings.keypoints} if settings.keypoints else {}),
        },
        extra={"skeleton": track.skeleton, "quality": track.quality},
    )


def repair_track(case: dict, track, settings: ImportSettings, gates: list, motion) -> list:
    """Interpolate the glitches of light segments in ``track`` (in place;
    :mod:`aclmoments.estimation.glitch_repair`), recording them in its quality
    (``repaired_glitches``); the gate rows ``gates`` with the ``glitch_repair`` row first and,
    for a BVH ``motion``, the point speeds recomputed over the repaired joints."""
    from ..estimation.glitch_repair import glitch_gate, repair_glitches
    from ..outputs.qc import MAX_ANGULAR_VELOCITY_RAD_S

    quality = track.quality
    dt = float(quality.get("frame_time_s") or np.median(np.diff(track.data["time_s"])))
    data, repaired, left = repair_glitches(
        case["case_id"], track.data, dt, case.get("height_m"), track.skeleton, settings.glitch,
        MAX_ANGULAR_VELOCITY_RAD_S,
    )  # fmt: skip
    track.data = data
    quality["repaired_glitches"] = repaired
    if repaired and motion is not None:
        from ..estimation.glitch_repair import bvh_speed_gate

        speed = bvh_speed_gate(case, motion, quality, repaired)
        gates = [speed if r["gate"] == "point_speed" else r for r in gates]
    row = glitch_gate(case["case_id"], repaired, left, settings.glitch["glitch_max_effect_pct_bwh"])
    return [row, *gates]


def kinematics(pose: StageTable, case: dict, settings: KinematicsSettings) -> StageTable:
    """Smoothed coordinates with their first and second derivatives on the analysis grid
    (:func:`aclmoments.estimation.kinematics.case_kinematics`), over the case's window."""
    from ..estimation.kinematics import case_kinematics

    kin, info, window = case_kinematics(
        pose.data,
        analysis_rate_hz=settings.analysis_rate_hz,
        smoothing=settings.smoothing,
        cutoff_hz=case["smoothing_cutoff_hz"],
        window_start_s=case["window_start_s"],
        window_end_s=case["window_end_s"],
    )
    log.info("case %s: %s", case["case_id"], info)
    return StageTable(
        kin,
        "kinematics",
        io.WORLD_FRAME,
        params={
            "analysis_rate_hz": settings.analysis_rate_hz,
            "smoothing": settings.smoothing,
            "case_cutoff_hz": case["smoothing_cutoff_hz"],
            "window_s": list(window) if window else None,
        },
        extra={
            "smoothing_info": info,
            "skeleton": pose.extra["skeleton"],
            # A keypoint case: what its keypoints cannot give (the axes of its moments).
            **_limits(pose),
        },
    )


def _limits(pose: StageTable) -> dict:
    """``observation_limits`` of a keypoint case's pose metadata, when it has any."""
    limits = (pose.extra.get("quality") or {}).get("observation_limits")
    return {"observation_limits": limits} if limits else {}
