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

from . import bodymodel, engines
from .bvh import read_bvh
from .com import com_kinematics, state_arrays
from .io import read_table, write_table, write_text_atomic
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


def anthropometry_case(pose_path: str | Path, out_path: str | Path, *, case: dict) -> None:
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
    import mujoco

    mj = engines.load_mujoco(model_path)
    pm = engines.load_pinocchio(model_path)
    cmap = engines.coordinate_map(mj, pm)
    q, _, _ = state_arrays(kinematics)
    t = kinematics["time_s"].to_numpy()
    data = mujoco.MjData(mj)
    out = []
    for when in times_s:
        data.qpos[:] = cmap.to_mujoco(q[int(abs(t - when).argmin())])
        mujoco.mj_kinematics(mj, data)
        out.append({mj.site(i).name: data.site_xpos[i].copy() for i in range(mj.nsite)})
    return out
