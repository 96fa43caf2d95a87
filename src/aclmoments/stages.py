"""One function per workflow stage: read the stage's inputs, compute, write its outputs.

The Snakemake scripts in ``workflow/scripts`` only call these; a user can call them directly to
run a stage outside the workflow. ``case`` is one row of the cases sheet as a dict (see
config/README.md for the columns).
"""

from __future__ import annotations

import logging
import math
import tempfile
from dataclasses import replace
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
from .simulation import (
    TRANSIENT_S,
    TrackingGains,
    simulate_tracking,
    steady_mask,
    tracking_rms_deg,
)
from .smoothing import weighted_moving_average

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


def display_name(case: dict) -> str:
    """The case id for figures, marked when the case is synthetic (its source says so)."""
    synthetic = str(case.get("source") or "").lower().startswith("synthetic")
    return f"{case['case_id']} (synthetic)" if synthetic else case["case_id"]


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
    cutoff = _optional(case, "smoothing_cutoff_hz")
    if cutoff is not None:
        settings = replace(settings, butterworth_cutoff_hz=cutoff, cutoff_selection="fixed")
        log.info(
            "case %s: Butterworth cutoff %.3g Hz from the cases sheet", case["case_id"], cutoff
        )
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
            "case_cutoff_hz": cutoff,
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
    mj, pm, cmap = engines.load_model(model_path)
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
    mj, _, cmap = engines.load_model(model_path)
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
    mj, _, cmap = engines.load_model(model_path)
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
    mj, pm, cmap = engines.load_model(model_path)
    body_joint = engines.pinocchio_body_joints(mj, pm)
    q, v, a = state_arrays(kin)
    tau = idyn.pinocchio_inverse_dynamics(pm, cmap, body_joint, q, v, a, loads)
    tau_mj = idyn.mujoco_inverse_dynamics(mj, cmap, q, v, a, loads)
    d = idyn.engine_difference(tau, tau_mj, cmap.names)
    agreement = {
        "max_abs_Nm": d["max_abs"],
        "max_tau_Nm": d["max_tau"],
        "max_rel": d["max_rel"],
        "worst_coordinate": d["worst_coordinate"],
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


def tracking_gains(config_sim: dict) -> TrackingGains:
    """Gains from the ``simulation`` section of config.yaml."""
    return TrackingGains(
        kp_per_s=float(config_sim["kp_per_s"]),
        kv_Nm_s_per_rad=float(config_sim["kv_Nm_s_per_rad"]),
        damping_Nm_s_per_rad=float(config_sim["damping_Nm_s_per_rad"]),
        overrides=dict(config_sim.get("overrides") or {}),
    )


def run_simulation(
    model_path,
    kin: pd.DataFrame,
    grf: pd.DataFrame,
    ic_time_s: float | None,
    config_sim: dict,
    gains: TrackingGains | None = None,
):
    """Simulate one case; returns the result and the mask of rows after the start transient."""
    mj, pm, cmap = engines.load_model(model_path)
    q, v, a = state_arrays(kin)
    result = simulate_tracking(
        mj,
        cmap,
        kin["time_s"].to_numpy(),
        q,
        v,
        a,
        FootLoads.from_table(grf),
        gains or tracking_gains(config_sim),
        timestep_s=float(config_sim["timestep_s"]),
        ic_s=ic_time_s,
    )
    return result, steady_mask(result)


def tracking_rms_rows(case_id: str, result, keep: np.ndarray, contact: np.ndarray) -> list[dict]:
    """Tracking RMS (deg) per knee and ankle coordinate over contact and the whole run."""
    whole = tracking_rms_deg(result, keep)
    during = tracking_rms_deg(result, keep & contact) if (keep & contact).any() else None
    rows = []
    for coord in result.coordinates:
        side, joint, *axis = coord.split("_")
        rows.append(
            {
                "case_id": case_id,
                "coordinate": coord,
                "side": side,
                "joint": joint,
                "axis": "_".join(axis),
                "rms_run_deg": float(whole[coord]),
                "rms_contact_deg": float(during[coord]) if during is not None else float("nan"),
            }
        )
    return rows


def simulation_case(
    model_path: str | Path,
    kinematics_path: str | Path,
    grf_path: str | Path,
    out_path: str | Path,
    *,
    case: dict,
    config_sim: dict,
) -> dict:
    """The tracking simulation of one case into ``simulation.parquet``.

    The rows of the start-up transient (the first ``TRANSIENT_S``, while the motors settle
    onto the input) are left out; the metadata holds the tracking RMS per coordinate.
    """
    kin, kin_meta = read_table(kinematics_path)
    grf, grf_meta = read_table(grf_path)
    ic = grf_meta["diagnostics"].get("ic_time_s")
    result, keep = run_simulation(model_path, kin, grf, ic, config_sim)
    window = max(
        3,
        int(
            round(
                float(config_sim["moment_smoothing_window_s"])
                / result.timestep_s
                / result.steps_per_sample
            )
        )
        | 1,
    )
    table = result.to_table().loc[keep].reset_index(drop=True)
    net = table[[f"{c}_Nm" for c in result.coordinates]].to_numpy()
    smoothed = weighted_moving_average(net, window, weights="triangular")
    for k, coord in enumerate(result.coordinates):
        table.insert(
            table.columns.get_loc(f"{coord}_Nm") + 1, f"{coord}_smoothed_Nm", smoothed[:, k]
        )
    contact = grf[f"{case['injured_side']}_contact"].to_numpy(bool)[: len(keep)]
    rows = tracking_rms_rows(case["case_id"], result, keep, contact)
    worst = max(rows, key=lambda r: r["rms_run_deg"])
    log.info(
        "case %s: simulated %d steps of %.4g s; worst tracking RMS %.4f deg (%s)",
        case["case_id"],
        result.n_steps,
        result.timestep_s,
        worst["rms_run_deg"],
        worst["coordinate"],
    )
    write_table(
        table,
        out_path,
        case_id=case["case_id"],
        stage="simulation",
        frame=kin_meta.get("frame", WORLD_FRAME)
        + "; moments: motor + damping torque on the hinge, proximal on distal",
        params={
            **{k: v for k, v in config_sim.items() if k != "sweep"},
            "smoothing_window_samples": window,
        },
        extra={
            "tracking_rms": rows,
            "ic_time_s": ic,
            "case": case_summary(case),
            "transient_s": TRANSIENT_S,
            "n_steps": result.n_steps,
        },
    )
    return {"tracking_rms": rows}


def sim_vs_id_case(
    simulation_path, newton_euler_path, grf_path, *, table_path, fig2_paths, six_paths, case: dict
) -> pd.DataFrame:
    """Simulation against inverse dynamics for one case: table and the paper's Fig. 2."""
    from . import comparison, figures

    sim, _ = read_table(simulation_path)
    ne, _ = read_table(newton_euler_path)
    _, grf_meta = read_table(grf_path)
    ic = grf_meta["diagnostics"].get("ic_time_s")
    if ic is None:
        raise ValueError(f"case {case['case_id']}: no initial contact, so no comparison after IC")
    side = case["injured_side"]
    t_sim = sim["time_s"].to_numpy() - ic
    t_ne = ne["time_s"].to_numpy() - ic
    mass = float(case["body_mass_kg"])
    rows = comparison.compare_curves(
        case["case_id"],
        t_sim,
        sim,
        t_ne,
        ne,
        comparison.KNEE_ANKLE,
        labels=("sim", "id"),
        body_mass_kg=mass,
    )
    table = pd.DataFrame(rows)
    write_table(
        table,
        table_path,
        case_id=case["case_id"],
        stage="sim_vs_id",
        frame="",
        allow_nan=True,
        extra={
            "caption": "Simulation (sim) against inverse dynamics "
            "(id): peak in 0-100 ms after IC and its time, RMS "
            "difference and correlation in 0-150 ms."
        },
    )
    curves = {"simulation (motor + damping)": (t_sim, sim), "inverse dynamics": (t_ne, ne)}
    styles = {
        "simulation (motor + damping)": {"color": "C0"},
        "inverse dynamics": {"color": "k", "ls": "--"},
    }
    knee = [f"{side}_knee_valgus", f"{side}_knee_int_rotation"]
    for paths, coords, ncols in (
        (fig2_paths, knee, 2),
        (six_paths, comparison.leg_coordinates(side), 3),
    ):
        for path in paths:
            fig = figures.plot_moment_comparison(
                curves,
                tuple(coords),
                ncols=ncols,
                styles=styles,
                title=f"{display_name(case)}: {side} knee and ankle moments, simulation against "
                "inverse dynamics (IC dashed)",
            )
            for ax in fig.axes:
                ax.set_xlim(-0.08, min(0.4, float(t_sim[-1])))
            figures.save_figure(fig, path)
    return table


def truth_moment_rms(
    times_s: np.ndarray,
    moments: pd.DataFrame,
    truth: pd.DataFrame,
    ic_time_s: float,
    side: str,
    window_s=(0.0, 0.15),
) -> float:
    """RMS error (N m) of the six knee and ankle moments of ``side`` against the truth over
    ``window_s`` after IC (all six pooled)."""
    from . import comparison

    errors = []
    for coord in comparison.leg_coordinates(side):
        rms, _ = comparison.rms_and_correlation(
            times_s - ic_time_s,
            moments[f"{coord}_Nm"].to_numpy(),
            truth["time_s"].to_numpy() - ic_time_s,
            truth[f"{coord}_Nm"].to_numpy(),
            *window_s,
        )
        errors.append(rms)
    return float(np.sqrt(np.nanmean(np.square(errors))))


def gain_study(cases: list[dict], models, kinematics, grfs, config_sim: dict) -> pd.DataFrame:
    """Tracking RMS (and moment error against truth where a case has one) over a grid of Kp
    and Kv; one row per case and gain pair."""
    rows = []
    for case, model, kin_path, grf_path in zip(cases, models, kinematics, grfs, strict=True):
        kin, _ = read_table(kin_path)
        grf, grf_meta = read_table(grf_path)
        ic = grf_meta["diagnostics"].get("ic_time_s")
        truth = None
        if case.get("truth_file"):
            truth, _ = read_table(case["truth_file"])
        for kp in config_sim["sweep_kp_per_s"]:
            for kv in config_sim["sweep_kv_Nm_s_per_rad"]:
                gains = TrackingGains(
                    kp_per_s=kp,
                    kv_Nm_s_per_rad=kv,
                    damping_Nm_s_per_rad=config_sim["damping_Nm_s_per_rad"],
                )
                row = {"case_id": case["case_id"], "kp_per_s": kp, "kv_Nm_s_per_rad": kv}
                try:
                    result, keep = run_simulation(model, kin, grf, ic, config_sim, gains)
                except Exception as exc:  # an unstable pair is a result of the study
                    log.warning("case %s: Kp %s Kv %s failed: %s", case["case_id"], kp, kv, exc)
                    row.update(max_rms_deg=float("nan"), stable=False)
                    rows.append(row)
                    continue
                rms = tracking_rms_deg(result, keep)
                row.update(
                    max_rms_deg=float(rms.max()),
                    worst_coordinate=str(rms.idxmax()),
                    stable=bool(np.isfinite(result.net_Nm).all()),
                )
                if truth is not None and ic is not None:
                    table = result.to_table()
                    row["truth_moment_rms_Nm"] = truth_moment_rms(
                        table["time_s"].to_numpy()[keep],
                        table.loc[keep],
                        truth,
                        ic,
                        case["injured_side"],
                    )
                rows.append(row)
    return pd.DataFrame(rows)


def accuracy_case(
    grf_path, simulation_path, newton_euler_path, truth_path, *, case: dict
) -> tuple[dict, list[dict]]:
    """Errors of the GRF, COP and knee and ankle moments against the case's ground truth: one
    summary row and one row per source and coordinate."""
    from . import accuracy

    grf, _ = read_table(grf_path)
    sim, _ = read_table(simulation_path)
    ne, _ = read_table(newton_euler_path)
    truth, _ = read_table(truth_path)
    side = case["injured_side"]
    mass = float(case["body_mass_kg"])
    ic = accuracy.truth_ic_time_s(truth, side)
    rows = accuracy.moment_accuracy(sim, truth, side, ic, "sim", mass) + accuracy.moment_accuracy(
        ne, truth, side, ic, "id", mass
    )
    for row in rows:
        row["case_id"] = case["case_id"]
    summary = {
        "case_id": case["case_id"],
        "body_mass_kg": mass,
        "truth_ic_time_s": ic,
        **accuracy.grf_accuracy(grf, truth, side),
        **accuracy.summarise_moments(rows),
    }
    return summary, rows


def input_quality(cases: list[dict], simulations, truth_path, *, figure_paths) -> list[dict]:
    """Moments of the same movement at several input qualities against its truth: figure of
    the curves and, per case and coordinate, the time shift and the noise of the simulated
    moment (and the truth's own high-frequency content for reference)."""
    from . import accuracy, comparison, figures

    truth, _ = read_table(truth_path)
    side = cases[0]["injured_side"]
    ic = accuracy.truth_ic_time_s(truth, side)
    t_truth = truth["time_s"].to_numpy() - ic
    curves = {"truth": (t_truth, truth)}
    rows = []
    for case, path in zip(cases, simulations, strict=True):
        sim, _ = read_table(path)
        t = sim["time_s"].to_numpy() - ic
        curves[case["case_id"]] = (t, sim)
        for coord in comparison.leg_coordinates(side):
            x, y = sim[f"{coord}_Nm"].to_numpy(), truth[f"{coord}_Nm"].to_numpy()
            window = comparison.window_mask(t, 0.0, 0.15)
            rms, r = comparison.rms_and_correlation(t, x, t_truth, y, 0.0, 0.15)
            rows.append(
                {
                    "case_id": case["case_id"],
                    "coordinate": coord,
                    "shift_ms": 1000 * comparison.best_lag_s(t, x, t_truth, y, 0.0, 0.15),
                    "noise_Nm": comparison.high_frequency_rms(x[window]),
                    "truth_noise_Nm": comparison.high_frequency_rms(
                        y[comparison.window_mask(t_truth, 0.0, 0.15)]
                    ),
                    "rms_error_Nm": rms,
                    "correlation": r,
                }
            )
    colours = figures.case_colours([c["case_id"] for c in cases])
    styles = {
        "truth": {"color": "k", "lw": 2.0},
        **{c: {"color": colours[c], "lw": 1.0} for c in colours},
    }
    for path in figure_paths:
        fig = figures.plot_moment_comparison(
            curves,
            comparison.leg_coordinates(side),
            styles=styles,
            shade_s=(0.08, 0.15),
            title=f"Input quality: {side} knee and ankle moments (simulation) against the "
            "truth (black)",
        )
        for ax in fig.axes:
            ax.set_xlim(-0.05, 0.3)
        figures.save_figure(fig, path)
    return rows
