"""A keypoint or marker file as a pose track: read, checked, gaps filled, the model scaled and
fitted by inverse kinematics.

Steps (:func:`import_keypoints`)
    1. Read the file (:mod:`aclmoments.formats.keypoints`) and choose its keypoint set (the
       sheet's ``skeleton_preset``, ``auto`` by the names).
    2. Fill missing runs of at most ``max_gap_s`` (flagged per keypoint and frame); a longer
       run stops the case naming the keypoint and the frames. Undo label swaps of nearby
       keypoints (:func:`aclmoments.formats.keypoints.unswap_labels`, flagged). Derive the
       keypoints the set computes from others (mid-points, regression hip centres).
    3. Check the sides (:func:`aclmoments.estimation.keypoint_scaling.check_sides`), scale the
       model (:func:`~aclmoments.estimation.keypoint_scaling.scale_skeleton`, which also checks
       the units) and build the body model of the later stages from the same skeleton.
    4. Find the coordinates the keypoints cannot observe (regularised to neutral, logged).
    5. Fit every frame (:func:`aclmoments.estimation.inverse_kinematics.solve_ik`); when the
       set has keypoints to place from the motion (``calibrate``), a first pass without them
       gives the segment poses, their place on the segment is the median over the frames, and a
       second pass fits all keypoints, started from the first.
    6. Outliers: a keypoint whose residual in a frame exceeds ``outlier_factor`` times its
       median over the frames and ``outlier_min_mm`` (a mislabelled marker, a keypoint on the
       wrong body part) is left out of that frame, which is fitted again from the nearest
       clean frame's solution (logged, listed in the metadata and counted per frame in
       ``ik_outlier_keypoints_count``).
    7. Residual distance of every keypoint and frame (mm) as columns of the track (an
       outlier's too), and the summary in the quality block (the QC gate ``ik_residual``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..formats.keypoints import (
    KeypointError,
    KeypointSet,
    KeypointTrack,
    choose_keypoint_set,
    derive_means,
    fill_gaps,
    read_keypoint_file,
    unswap_labels,
)
from ..formats.pose import GIMBAL_WARN_RAD, PoseTrack, coordinate_columns
from .inverse_kinematics import (
    IkSettings,
    KeypointModel,
    initial_pose,
    solve_ik,
    unobservable_coordinates,
)
from .keypoint_scaling import check_sides, scale_skeleton

log = logging.getLogger(__name__)

#: Body mass of the IK model (kg): inertia plays no part in the fit.
_IK_MASS_KG = 70.0


@dataclass(frozen=True)
class KeypointSettings:
    """The ``import.keypoints`` config section: longest gap filled (s), the fit's settings and
    the residual gate's thresholds (mm, RMS over the frames of the worst keypoint)."""

    max_gap_s: float
    ik: IkSettings
    residual_warn_mm: float
    residual_fail_mm: float
    observability_tolerance: float
    outlier_factor: float
    outlier_min_mm: float

    @classmethod
    def from_config(cls, section: dict) -> KeypointSettings:
        return cls(
            float(section["max_gap_s"]),
            IkSettings(
                int(section["ik_max_iterations"]),
                float(section["ik_tolerance"]),
                float(section["regularisation_m_per_rad"]),
            ),
            float(section["residual_warn_mm"]),
            float(section["residual_fail_mm"]),
            float(section["observability_tolerance"]),
            float(section["outlier_factor"]),
            float(section["outlier_min_mm"]),
        )


def keypoint_locals(geometry, kset: KeypointSet) -> tuple[list[str], np.ndarray]:
    """Each keypoint's segment and its place (K, 3) in the segment's frame (m) on the model
    ``geometry`` (:class:`aclmoments.physics.bodymodel.BodyGeometry`); a keypoint to calibrate
    starts at its segment's origin plus its offset."""
    segments, places = [], []
    for kp in kset.keypoints.values():
        base = np.zeros(3)
        if kp.point == "pelvis_origin":
            # The mid-hip point (the pelvis origin of the model; a truth body may differ).
            base = 0.5 * (geometry.joint_centres["left_hip"] + geometry.joint_centres["right_hip"])
        elif kp.point == "head_vertex":
            base = geometry.segment_axes["head"]
        elif kp.point and kp.point.endswith("_hand_tip"):
            base = geometry.segment_axes[kp.segment]
        elif kp.point and kp.point in geometry.foot_points:
            base = geometry.foot_points[kp.point]
        length = float(geometry.lengths_m[kp.segment])
        segments.append(kp.segment)
        places.append(np.asarray(base, float) + length * np.asarray(kp.offset))
    return segments, np.array(places)


def keypoint_model(geometry, kset: KeypointSet, *, sex: str, height_m: float) -> KeypointModel:
    """The IK model: the MJCF of the body model on ``geometry`` in Pinocchio, with the set's
    keypoints (:func:`keypoint_locals`)."""
    from ..physics import bodymodel, engines

    table = bodymodel.anthropometry_table(_IK_MASS_KG, float(height_m), sex, geometry)
    xml = bodymodel.build_mjcf(table, geometry, model_name="ik")
    mj, pm, cmap = engines.load_model_text(xml)
    segments, places = keypoint_locals(geometry, kset)
    return KeypointModel(pm, cmap, engines.pinocchio_body_joints(mj, pm), segments, places)


def calibrate_places(
    model: KeypointModel, q: np.ndarray, track: KeypointTrack, which: list[int]
) -> np.ndarray:
    """The places (K, 3) with those of keypoints ``which`` measured: the median over the frames
    (with confidence) of the keypoint in its segment's frame at the fitted coordinates ``q``
    (F, n)."""
    places = model.locals_m.copy()
    local = np.full((len(q), len(which), 3), np.nan)
    for f in range(len(q)):
        rot, pos = model.segment_poses(q[f])
        for i, k in enumerate(which):
            s = model.kp_slot[k]
            if track.confidence[f, k] > 0:
                local[f, i] = rot[s].T @ (track.positions_m[f, k] - pos[s])
    places[which] = np.nanmedian(local, axis=0)
    return places


def _regularised(model, weights, kset, where, tolerance) -> dict:
    declared, detected = unobservable_coordinates(
        model, weights, kset.unobserved, relative_tolerance=tolerance
    )
    every = declared + detected
    if every:
        log.warning(
            "%s: the keypoints of set %s do not observe %s: regularised to neutral",
            where,
            kset.name,
            ", ".join(every),
        )
    return {"declared": declared, "detected": detected, "all": every}


#: Off the hip axis (m) for a pelvis keypoint to fix the pelvis' tilt.
_PELVIS_OFF_AXIS_M = 0.02


def observation_limits(kset: KeypointSet, geometry, regularised: list[str]) -> dict:
    """What the keypoints of a set cannot give the moments (inherent to the set, not to the
    fit): per knee and ankle whose secondary angles are regularised, the axes its moments are
    resolved in; and the pelvis tilt when no keypoint fixes it. Empty for a set that sees
    all of these.

    - Knee (valgus and axial rotation regularised: no epicondyles): the thigh's axial rotation
      comes from the hip-knee-ankle plane, so the knee's flexion axis is that plane's normal,
      not the epicondylar axis; it is tilted by about the knee's true valgus (the exact
      ``halpe26`` keypoints of the L1 truth, whose valgus reaches 10 deg: the flexion axis
      10 deg off the truth's, the truth's own moments resolved on the fitted axes move by
      7 (flexion) and 13 N m RMS (valgus)).
    - Ankle (angles regularised): its moments are resolved on the shank's axes.
    - Pelvis: without a pelvis keypoint off the hip axis (ASIS, PSIS, a lumbar keypoint) the
      pelvis tilt is observed only through the trunk, fitted as a chain of the lengths
      scaled from the mid-hip-neck distance: the spine's flexion falls on the pelvis tilt
      and the hip flexion (L1: 14 deg). Knee and ankle moments see it only through the COM
      in the estimated loads."""
    limits = {}
    for side in cv.SIDES:
        for joint in ("knee", "ankle"):
            name = f"{side}_{joint}"
            coords = [c for c, _ in cv.JOINT_HINGES[name]]
            hidden = [c for c in coords if c in regularised]
            if joint == "knee":
                hidden = [c for c in hidden if c != coords[0]]
            if not hidden:
                continue
            limits[name] = {
                "regularised": hidden,
                "moment_axes": (
                    "the knee's flexion axis is the normal of the hip-knee-ankle plane "
                    "(no epicondyles): a valgus or axial rotation the keypoints do not see "
                    "tilts the axes of the knee moments by about that angle, moving flexion "
                    "moment into valgus and rotation"
                    if joint == "knee"
                    else "the ankle's angles are not seen: its moments are resolved on axes "
                    "held at neutral from the shank"
                ),
            }
    _, places = keypoint_locals(geometry, kset)
    fixes_pelvis = any(
        (kp.segment == "pelvis" and max(abs(p[0]), abs(p[2])) > _PELVIS_OFF_AXIS_M)
        or kp.joint == "lumbar"
        or kp.hip_regression
        for kp, p in zip(kset.keypoints.values(), places, strict=True)
    )
    if not fixes_pelvis:
        limits["pelvis_tilt"] = {
            "moment_axes": "no keypoint fixes the pelvis off the hip axis: its tilt comes from "
            "a trunk fitted as a chain scaled to the mid-hip-neck distance, so the spine's "
            "flexion falls on the pelvis tilt and the hip flexion (hip moments' axes; knee "
            "and ankle moments only through the COM of the estimated loads)"
        }
    return limits


def fit_track(
    track: KeypointTrack,
    kset: KeypointSet,
    model: KeypointModel,
    ik: IkSettings,
    *,
    where: str,
    observability_tolerance: float,
    outlier: tuple[float, float],
) -> tuple[np.ndarray, np.ndarray, dict]:
    """The coordinates (F, n), residual distances (F, K) m and the fit's report of a track
    (steps 4-5 of the module docstring; ``observability_tolerance``: see
    :func:`~aclmoments.estimation.inverse_kinematics.unobservable_coordinates`; ``outlier``:
    (factor, metres) of :func:`_outliers`)."""
    names = list(kset.keypoints)
    defs = list(kset.keypoints.values())
    weights = track.confidence * np.array([kp.weight for kp in defs])[None]
    pos = np.nan_to_num(track.positions_m)
    joints = kset.by_joint()
    hips = (pos[0, names.index(joints["left_hip"])], pos[0, names.index(joints["right_hip"])])
    first = initial_pose(hips)
    calib = [k for k, kp in enumerate(defs) if kp.calibrate]
    report = {"passes": 1}
    q_start = None
    if calib:
        w1 = weights.copy()
        w1[:, calib] = 0.0
        seen1 = (w1.max(axis=0) > 0).astype(float)
        reg1 = _regularised(model, seen1, kset, where + " (pass 1)", observability_tolerance)
        q1, _, stats1 = solve_ik(model, pos, w1, reg1["all"], ik, first=first)
        places = calibrate_places(model, q1, track, calib)
        model = model.with_locals(places)
        report.update(
            passes=2,
            pass1={"regularised": reg1, "stats": stats1},
            calibrated_places_m={names[k]: places[k].tolist() for k in calib},
        )
        q_start = q1
    seen = (weights.max(axis=0) > 0).astype(float)
    reg = _regularised(model, seen, kset, where, observability_tolerance)
    q, resid, stats = solve_ik(model, pos, weights, reg["all"], ik, q_start=q_start, first=first)
    outliers = _outliers(resid, weights, outlier)
    if outliers.any():
        # Refit the frames with outliers without them (a mislabelled or swapped marker, a
        # keypoint of the wrong body part in a frame).
        frames = np.flatnonzero(outliers.any(axis=1))
        clean = np.flatnonzero(~outliers.any(axis=1))
        # Each from the solution of the nearest frame without outliers.
        near = (
            clean[np.abs(clean[None, :] - frames[:, None]).argmin(axis=1)] if len(clean) else frames
        )
        w2 = np.where(outliers, 0.0, weights)
        q2, r2, _ = solve_ik(model, pos[frames], w2[frames], reg["all"], ik, q_start=q[near])
        q[frames] = q2
        resid[frames] = r2
        flagged = {
            names[k]: np.flatnonzero(outliers[:, k]).tolist()
            for k in np.flatnonzero(outliers.any(axis=0))
        }
        log.warning(
            "%s: keypoints left out of the fit in frames where they lie far from the rest "
            "(residual above %g times their median and %g mm): %s",
            where,
            outlier[0],
            1000 * outlier[1],
            flagged,
        )
        report["outlier_frames"] = flagged
    report.update(regularised=reg, stats=stats, outlier_mask=outliers)
    log.info(
        "%s: IK of %d frames, %.1f iterations per frame",
        where,
        stats["frames"],
        stats["iterations_mean"],
    )
    return q, resid, report


def _outliers(resid: np.ndarray, weights: np.ndarray, outlier: tuple[float, float]) -> np.ndarray:
    """(F, K) True where a keypoint's residual exceeds both ``outlier[0]`` times its median
    over the frames and ``outlier[1]`` metres (a keypoint already without weight is not one)."""
    factor, floor = outlier
    typical = np.median(resid, axis=0)
    return (resid > np.maximum(factor * typical, floor)[None]) & (weights > 0)


def _gimbal(q: np.ndarray) -> dict[str, int]:
    index = {c: k for k, c in enumerate(cv.COORDINATES)}
    out = {}
    for joint in cv.JOINTS:
        middle = cv.JOINT_HINGES[joint][1][0]
        n = int(np.sum(np.abs(q[:, index[middle]]) > GIMBAL_WARN_RAD))
        if n:
            out[joint] = n
    return out


def _table(track, q, resid_mm, filled, outliers) -> pd.DataFrame:
    """pose.parquet's table: time, coordinates, and the fit's residual columns (mm)."""
    columns = {"time_s": track.time_s}
    for col, values in zip(coordinate_columns(), q.T, strict=True):
        columns[col] = np.unwrap(values) if col.endswith("_rad") else values
    columns["ik_rms_residual_mm"] = np.sqrt(np.mean(resid_mm**2, axis=1))
    columns["ik_max_residual_mm"] = resid_mm.max(axis=1)
    for k, name in enumerate(track.names):
        columns[f"ik_residual_{name}_mm"] = resid_mm[:, k]
    count = np.zeros(len(track.time_s))
    for runs in filled.values():
        for a, b in runs:
            count[a : b + 1] += 1
    columns["ik_filled_keypoints_count"] = count
    columns["ik_outlier_keypoints_count"] = outliers.sum(axis=1).astype(float)
    data = pd.DataFrame(columns)
    return data


def import_keypoints(
    case: dict,
    pose_file: str | Path,
    *,
    settings: KeypointSettings,
    preset_dirs: tuple = (),
) -> PoseTrack:
    """The pose track of a ``trc`` or ``keypoints`` case (see the module docstring). ``case``:
    the import's sheet fields (format, skeleton_preset, metres_per_unit, up_axis,
    frame_rate_hz, height_m, sex)."""
    from ..physics.bodymodel import geometry_from_skeleton

    cid = case.get("case_id")
    where = f"case {cid}: {pose_file}"
    raw = read_keypoint_file(
        pose_file,
        case["format"],
        up_axis=case.get("up_axis") or ("+y" if case["format"] == "trc" else "+z"),
        metres_per_unit=None if case["format"] == "trc" else case.get("metres_per_unit"),
        frame_rate_hz=case.get("frame_rate_hz"),
        case_id=cid,
    )
    kset, choice = choose_keypoint_set(
        raw.names, case.get("skeleton_preset"), tuple(preset_dirs), where=where
    )
    rate = 1.0 / float(np.median(np.diff(raw.time_s)))
    max_gap = int(np.floor(settings.max_gap_s * rate + 1e-9))
    filled = fill_gaps(raw, kset.file_keypoints(), max_gap, where=where)
    swapped = unswap_labels(raw, kset.file_keypoints(), where=where)
    track = derive_means(raw, kset, where=where)
    sides = check_sides(track, kset, where=where)
    sex = case.get("sex") or "male"
    height = case.get("height_m")
    if not height:
        raise KeypointError(f"{where}: a keypoint case needs height_m in the sheet")
    skeleton, scaling = scale_skeleton(track, kset, float(height), sex, where=where)
    geometry = geometry_from_skeleton(skeleton, float(height))
    model = keypoint_model(geometry, kset, sex=sex, height_m=float(height))
    q, resid, fit = fit_track(
        track,
        kset,
        model,
        settings.ik,
        where=where,
        observability_tolerance=settings.observability_tolerance,
        outlier=(settings.outlier_factor, settings.outlier_min_mm / 1000.0),
    )
    resid_mm = 1000.0 * resid
    limits = observation_limits(kset, geometry, fit["regularised"]["all"])
    if limits:
        log.warning(
            "%s: the keypoints of set %s cannot give %s: see observation_limits in the pose "
            "metadata (the moments are resolved on axes the keypoints do not fix)",
            where,
            kset.name,
            ", ".join(limits),
        )
    outliers = fit.pop("outlier_mask")
    data = _table(track, q, resid_mm, filled, outliers)
    rms = np.sqrt(np.mean(resid_mm**2, axis=0))
    gaps = {n: runs for n, runs in filled.items()}
    quality = {
        "format": case["format"],
        "pose_file": str(pose_file),
        "keypoint_set": kset.name,
        "keypoint_set_file": kset.source,
        "keypoint_set_choice": choice,
        "file": raw.info,
        "source_frame_time_s": raw.info.get("source_frame_time_s"),
        "frame_time_s": 1.0 / rate,
        "n_frames": len(track.time_s),
        "scaling": scaling,
        "side_check": sides,
        "gaps_filled_frames": gaps,
        "label_swaps_undone_frames": swapped,
        "max_gap_frames": max_gap,
        "regularised_coordinates": fit["regularised"]["all"],
        "observation_limits": limits,
        "ik": fit,
        "ik_residual_rms_mm": {n: float(v) for n, v in zip(track.names, rms, strict=True)},
        "ik_residual_gate_mm": {
            "warn": settings.residual_warn_mm,
            "fail": settings.residual_fail_mm,
        },
        "gimbal_frames": _gimbal(q),
        "estimated_landmarks": {},
        "landmarks_estimated": False,
    }
    return PoseTrack(data=data, skeleton=skeleton, quality=quality)
