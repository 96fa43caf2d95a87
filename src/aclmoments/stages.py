"""One function per workflow stage: read the stage's inputs, compute, write its outputs.

The Snakemake scripts in ``workflow/scripts`` only call these; a user can call them directly to
run a stage outside the workflow. ``case`` is one row of the cases sheet as a dict (see
config/README.md for the columns).
"""

from __future__ import annotations

import logging
import math
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from . import bodymodel, engines
from . import conventions as cv
from . import inverse_dynamics as idyn
from .bvh import read_bvh
from .com import com_kinematics, state_arrays
from .grf import SOLE_POINTS, GrfSettings, compute_grf
from .io import read_table, write_table, write_text_atomic
from .kinematics import SmoothingSettings, compute_kinematics
from .loads import FootLoads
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


def anthropometry_case(
    pose_path: str | Path, out_path: str | Path, *, case: dict, inertia_source: str = "de_leva"
) -> None:
    """de Leva anthropometry on the case's geometry into ``anthropometry.parquet``.

    Segment lengths and joint centres come from the pose file's skeleton when it has one, else
    from body height. The geometry travels in the table's metadata for the model stage.
    """
    _, pose_meta = read_table(pose_path)
    skeleton = pose_meta.get("skeleton") or {}
    height = float(case["height_m"])
    if skeleton:
        geometry = bodymodel.geometry_from_skeleton(skeleton, height)
    else:
        geometry = bodymodel.geometry_from_height(height, case["sex"])
    table = bodymodel.anthropometry_table(
        float(case["body_mass_kg"]), height, case["sex"], geometry
    )
    if inertia_source == "solids":
        table = bodymodel.with_solid_inertia(table, geometry)
    elif inertia_source != "de_leva":
        raise ValueError(f"unknown inertia source {inertia_source!r} (de_leva or solids)")
    total = float(table["mass_kg"].sum())
    log.info(
        "case %s: 16 segments, total mass %.12g kg (body mass %s kg), lengths from %s",
        case["case_id"],
        total,
        case["body_mass_kg"],
        "the skeleton" if skeleton else "body height",
    )
    write_table(
        table,
        out_path,
        case_id=case["case_id"],
        stage="anthropometry",
        frame="segment frames in the upright rest pose: x anterior, y left, z up",
        params={
            "inertia_source": inertia_source,
            "sex": case["sex"],
            "body_mass_kg": float(case["body_mass_kg"]),
            "height_m": height,
        },
        extra={"geometry": bodymodel.geometry_to_json(geometry), "case": case_summary(case)},
    )


def model_case(
    anthropometry_path: str | Path,
    out_model: str | Path,
    out_contact_model: str | Path,
    *,
    case: dict,
    timestep_s: float,
    contact_friction: float,
    contact_radius_m: float,
    engine_tolerance: float = 1e-9,
) -> dict:
    """Write the analysis model and its foot-contact variant; check both engines agree.

    Raises RuntimeError if MuJoCo and Pinocchio disagree on the mass matrix, bias forces, COM
    or COM Jacobian by more than ``engine_tolerance`` (relative) at 20 random states.
    """
    table, meta = read_table(anthropometry_path)
    geometry = bodymodel.geometry_from_json(meta["geometry"])
    texts = {
        out_model: bodymodel.build_mjcf(
            table, geometry, model_name=case["case_id"], timestep_s=timestep_s
        ),
        out_contact_model: bodymodel.build_mjcf(
            table,
            geometry,
            model_name=f"{case['case_id']}_contact",
            contact=True,
            timestep_s=timestep_s,
            contact_friction=contact_friction,
            contact_radius_m=contact_radius_m,
        ),
    }
    with tempfile.TemporaryDirectory() as tmp:
        check = Path(tmp) / "model.xml"
        check.write_text(texts[out_model])
        mj, pm = engines.load_mujoco(check), engines.load_pinocchio(check)
        worst = engines.compare_engines(mj, pm, engines.coordinate_map(mj, pm))
    log.info(
        "case %s: MuJoCo nv=%d, Pinocchio nv=%d; largest relative differences at 20 "
        "random states: %s",
        case["case_id"],
        mj.nv,
        pm.nv,
        worst,
    )
    if max(worst.values()) > engine_tolerance:
        raise RuntimeError(
            f"case {case['case_id']}: MuJoCo and Pinocchio disagree on the model: {worst}"
        )
    for path, text in texts.items():
        write_text_atomic(text, path)
    return worst


def com_case(
    model_path: str | Path, kinematics_path: str | Path, out_path: str | Path, *, case: dict
) -> None:
    """Whole-body and segment COM kinematics and angular momentum into ``com.parquet``."""
    kin, kin_meta = read_table(kinematics_path)
    mj, pm = engines.load_mujoco(model_path), engines.load_pinocchio(model_path)
    cmap = engines.coordinate_map(mj, pm)
    q, v, a = state_arrays(kin)
    table = com_kinematics(
        pm, cmap, engines.pinocchio_body_joints(mj, pm), kin["time_s"].to_numpy(), q, v, a
    )
    write_table(
        table,
        out_path,
        case_id=case["case_id"],
        stage="com",
        frame=kin_meta.get("frame", WORLD_FRAME),
        params={"model": str(model_path)},
        extra={"total_mass_kg": float(sum(mj.body_mass)), "case": case_summary(case)},
    )


def figure_instants(time_s, ic_time_s: float | None) -> tuple[list[float], list[str]]:
    """Instants for per-case pictures: IC - 50 ms, IC, IC + 100 ms (inside the track) when IC
    is known, else the quartiles of the track."""
    t0, t1 = float(time_s[0]), float(time_s[-1])
    if ic_time_s is not None and t0 <= ic_time_s <= t1:
        times = [max(t0, ic_time_s - 0.05), ic_time_s, min(t1, ic_time_s + 0.1)]
        return times, ["IC - 50 ms", "initial contact", "IC + 100 ms"]
    times = [t0 + f * (t1 - t0) for f in (0.25, 0.5, 0.75)]
    return times, ["25 % of track", "50 % of track", "75 % of track"]


def model_sites(model_path: str | Path, kinematics, times_s: list[float]) -> list[dict]:
    """World positions of every site of the model at the given instants (nearest sample)."""
    mj = engines.load_mujoco(model_path)
    cmap = engines.coordinate_map(mj, engines.load_pinocchio(model_path))
    q, _, _ = state_arrays(kinematics)
    t = kinematics["time_s"].to_numpy()
    picked = q[[int(abs(t - when).argmin()) for when in times_s]]
    names = tuple(mj.site(i).name for i in range(mj.nsite))
    sites, _ = engines.site_and_body_trajectories(mj, cmap, picked, sites=names)
    return [{name: sites[name][k] for name in names} for k in range(len(times_s))]


def grf_settings(config_grf: dict, case: dict) -> GrfSettings:
    """GRF settings from the ``grf`` section of config.yaml and the case's own columns."""
    method = case.get("cop_method") or config_grf.get("cop_method", "foot_point")
    keys = (
        "height_threshold_m",
        "speed_threshold_m_s",
        "min_contact_s",
        "min_gap_s",
        "ground_height_m",
        "cop_start_fraction",
        "cop_end_fraction",
        "min_vertical_force_bw",
    )
    return GrfSettings(cop_method=method, **{k: config_grf[k] for k in keys if k in config_grf})


def sole_trajectories(model_path: str | Path, kinematics) -> tuple[dict, dict, float]:
    """Sole points (side -> point -> (N, 3)) and foot frames (side -> (pos, rot)) over time,
    and the model's total mass (kg)."""
    mj = engines.load_mujoco(model_path)
    cmap = engines.coordinate_map(mj, engines.load_pinocchio(model_path))
    q, _, _ = state_arrays(kinematics)
    names = tuple(f"{s}_{p}" for s in ("left", "right") for p in SOLE_POINTS)
    sites, bodies = engines.site_and_body_trajectories(
        mj, cmap, q, sites=names, bodies=("left_foot", "right_foot")
    )
    sole = {s: {p: sites[f"{s}_{p}"] for p in SOLE_POINTS} for s in ("left", "right")}
    feet = {s: bodies[f"{s}_foot"] for s in ("left", "right")}
    return sole, feet, float(sum(mj.body_mass))


def grf_case(
    model_path: str | Path,
    kinematics_path: str | Path,
    com_path: str | Path,
    out_path: str | Path,
    *,
    case: dict,
    config_grf: dict,
) -> dict:
    """Ground reaction force, COP and contact phases into ``grf.parquet``; returns the
    diagnostics (also kept in the file's metadata)."""
    kin, kin_meta = read_table(kinematics_path)
    com, _ = read_table(com_path)
    settings = grf_settings(config_grf, case)
    sole, _, mass = sole_trajectories(model_path, kin)
    table, info = compute_grf(
        kin["time_s"].to_numpy(),
        com,
        sole,
        mass,
        case["injured_side"],
        settings,
        ic_time_s=_optional(case, "ic_time_s"),
        contact_end_s=_optional(case, "contact_end_s"),
    )
    log.info("case %s: GRF diagnostics %s", case["case_id"], info)
    write_table(
        table,
        out_path,
        case_id=case["case_id"],
        stage="grf",
        frame=kin_meta.get("frame", WORLD_FRAME),
        params={"settings": settings.__dict__},
        extra={"diagnostics": info, "case": case_summary(case), "body_mass_kg": mass},
    )
    return info


def residual_summary(table: pd.DataFrame, grf: pd.DataFrame, com_height_m: float) -> dict:
    """Peak and RMS of the root residual wrench over contact, with thresholds flagged.

    Thresholds after Hicks et al. (2015, J Biomech Eng 137:020905): residual force below 5 %
    of the peak external force, residual moment below 1 % of COM height times that force.
    """
    contact = (grf["left_contact"] | grf["right_contact"]).to_numpy(bool)
    peak_grf = float(np.max(np.linalg.norm(grf[[f"grf_{a}_N" for a in "xyz"]].to_numpy(), axis=1)))
    out = {
        "peak_grf_N": peak_grf,
        "contact_samples": int(contact.sum()),
        "force_threshold_N": 0.05 * peak_grf,
        "moment_threshold_Nm": 0.01 * com_height_m * peak_grf,
    }
    for kind, unit, limit in (
        ("f", "N", out["force_threshold_N"]),
        ("m", "Nm", out["moment_threshold_Nm"]),
    ):
        values = table[[f"residual_{kind}{a}_{unit}" for a in "xyz"]].to_numpy()[contact]
        norm = np.linalg.norm(values, axis=1) if len(values) else np.zeros(1)
        out[f"residual_{kind}_peak_{unit}"] = float(norm.max())
        out[f"residual_{kind}_rms_{unit}"] = float(np.sqrt(np.mean(norm**2)))
        out[f"residual_{kind}_peak_exceeds_threshold"] = bool(norm.max() > limit)
    return out


def newton_euler_case(
    model_path: str | Path,
    kinematics_path: str | Path,
    grf_path: str | Path,
    com_path: str | Path,
    out_path: str | Path,
    *,
    case: dict,
    tolerance: float = 1e-6,
) -> dict:
    """Joint moments by inverse dynamics (Pinocchio RNEA, checked against MuJoCo's
    mj_inverse) and the root residual wrench into ``newton_euler.parquet``.

    Raises RuntimeError if the two engines differ by more than ``tolerance`` relative (and
    absolute, in N m).
    """
    kin, kin_meta = read_table(kinematics_path)
    grf, _ = read_table(grf_path)
    com, _ = read_table(com_path)
    loads = FootLoads.from_table(grf)
    mj, pm = engines.load_mujoco(model_path), engines.load_pinocchio(model_path)
    cmap = engines.coordinate_map(mj, pm)
    body_joint = engines.pinocchio_body_joints(mj, pm)
    q, v, a = state_arrays(kin)
    tau = idyn.pinocchio_inverse_dynamics(pm, cmap, body_joint, q, v, a, loads)
    tau_mj = idyn.mujoco_inverse_dynamics(mj, cmap, q, v, a, loads)
    diff = np.abs(tau - tau_mj)
    scale = float(max(np.abs(tau).max(), np.abs(tau_mj).max()))
    agreement = {
        "max_abs_Nm": float(diff.max()),
        "max_tau_Nm": scale,
        "max_rel": float(diff.max() / scale),
        "worst_coordinate": cmap.names[int(np.argmax(diff.max(axis=0)))],
    }
    log.info("case %s: Pinocchio vs MuJoCo inverse dynamics: %s", case["case_id"], agreement)
    if agreement["max_abs_Nm"] > tolerance and agreement["max_rel"] > tolerance:
        raise RuntimeError(f"case {case['case_id']}: the engines disagree: {agreement}")
    out = {"time_s": kin["time_s"].to_numpy()}
    for k, name in enumerate(cv.COORDINATES):
        if name not in cv.ROOT_TRANSLATIONS and not name.startswith("pelvis_"):
            out[f"{name}_Nm"] = tau[:, k]
    force, moment = idyn.root_residual_wrench(q, tau)
    for k, ax in enumerate("xyz"):
        out[f"residual_f{ax}_N"] = force[:, k]
    for k, ax in enumerate("xyz"):
        out[f"residual_m{ax}_Nm"] = moment[:, k]
    table = pd.DataFrame(out)
    residuals = residual_summary(table, grf, float(com["com_z_m"].mean()))
    log.info("case %s: root residuals over contact: %s", case["case_id"], residuals)
    write_table(
        table,
        out_path,
        case_id=case["case_id"],
        stage="newton_euler",
        frame=kin_meta.get("frame", WORLD_FRAME)
        + "; joint moments: generalised forces of the hinges, proximal on distal; "
        "residual: world frame, moment about the pelvis origin",
        params={"tolerance": tolerance},
        extra={"engine_agreement": agreement, "residuals": residuals, "case": case_summary(case)},
    )
    return {"engine_agreement": agreement, "residuals": residuals}


def inertia_comparison_rows(anthropometry_path: str | Path) -> list[dict]:
    """Rows (one per segment) comparing de Leva's moments of inertia with the solids'."""
    _, meta = read_table(anthropometry_path)
    geometry = bodymodel.geometry_from_json(meta["geometry"])
    case = meta["case"]
    de_leva = bodymodel.anthropometry_table(
        case["body_mass_kg"], case["height_m"], case["sex"], geometry
    )
    table = bodymodel.solid_inertia_table(de_leva, geometry)
    table.insert(0, "case_id", meta["case_id"])
    return table.to_dict("records")
