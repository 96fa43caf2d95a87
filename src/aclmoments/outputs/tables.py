"""Rows of the tables across cases: the paper's Table 1 (kinematics summary), the GRF
quality, the root residuals and the tracking RMS with the paper's values.

The workflow writes each table as Parquet, CSV and Markdown
(:func:`aclmoments.formats.io.write_table_set`).
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from ..conventions import G_M_S2
from ..physics.loads import intervals

PAPER_TABLE = Path(__file__).resolve().parents[1] / "data" / "paper_table1.csv"


@lru_cache(maxsize=1)
def paper_table1() -> pd.DataFrame:
    """The reference paper's Table 1 (L1-L3), indexed by ``paper_case``."""
    return pd.read_csv(PAPER_TABLE, comment="#").set_index("paper_case")


#: Values of a synthetic case's truth shown beside the estimate in Table 1.
TRUTH_SUMMARY_KEYS = (
    "knee_flexion_min_deg",
    "knee_flexion_max_deg",
    "knee_valgus_min_deg",
    "knee_valgus_max_deg",
    "knee_int_rotation_min_deg",
    "knee_int_rotation_max_deg",
    "max_vertical_grf_N",
    "max_vertical_grf_BW",
    "ap_grf_at_max_N",
    "ml_grf_at_max_N",
)


def first_contact(grf: pd.DataFrame, side: str) -> tuple[int, int] | None:
    """Index range (start, stop) of the injured foot's first contact, or None."""
    runs = intervals(grf[f"{side}_contact"].to_numpy(bool))
    return runs[0] if runs else None


def peak_context(
    t: np.ndarray, vertical_N: np.ndarray, a: int, b: int, k: int, mass_kg: float
) -> dict:
    """Vertical impulse over the contact [a, b) and the mean force over the 50 ms centred on
    the peak sample ``k`` (trapezoid rule)."""
    impulse = float(np.trapezoid(vertical_N[a:b], t[a:b])) if b - a > 1 else 0.0
    window = (t >= t[k] - 0.025 - 1e-9) & (t <= t[k] + 0.025 + 1e-9)
    window[:a] = False
    window[b:] = False
    mean = float(np.mean(vertical_N[window]))
    return {
        "vertical_impulse_Ns": impulse,
        "vertical_impulse_BWs": impulse / (mass_kg * G_M_S2),
        "mean_vertical_grf_50ms_at_max_N": mean,
        "mean_vertical_grf_50ms_at_max_BW": mean / (mass_kg * G_M_S2),
    }


def kinematics_summary_row(
    case: dict,
    kin: pd.DataFrame,
    grf: pd.DataFrame,
    diagnostics: dict,
    truth_summary: dict | None = None,
    ic_peak_window_s: float = 0.02,
) -> dict:
    """One row of Table 1 for a case (angles in degrees over the injured foot's contact).

    Beside the peak vertical GRF (for a case with a measured force: at the kinematics'
    bandwidth, with the plate's own unfiltered peak and its time after IC beside it,
    ``max_vertical_grf_raw_*``): the vertical impulse over the contact (N s, and BW s), the
    mean vertical force over the 50 ms centred on the peak, ``peak_near_ic`` (the peak lies
    within ``ic_peak_window_s`` of IC: likely an impact artefact of the estimate) and the
    number of friction-clipped samples in the contact.

    ``truth_summary``: the ``summary`` of a synthetic case's truth file (its metadata), shown
    beside the estimate as ``truth_*`` columns.
    """
    side = case["injured_side"]
    mass = float(case["body_mass_kg"])
    row = {
        "case_id": case["case_id"],
        "injured_side": side,
        "body_mass_kg": mass,
        "ic_time_s": diagnostics.get("ic_time_s"),
        "ic_source": diagnostics.get("ic_source"),
    }
    contact = first_contact(grf, side)
    if contact is None:
        row["contact_duration_s"] = 0.0
    else:
        a, b = contact
        t = grf["time_s"].to_numpy()
        # From IC: the stance may start a pose frame before it (grf.ic_lead_frames).
        ic = diagnostics.get("ic_time_s")
        if ic is not None:
            a = min(max(a, int(np.searchsorted(t, float(ic) - 1e-9))), b - 1)
        row["contact_duration_s"] = float(t[b - 1] - t[a])
        for axis in ("flexion", "valgus", "int_rotation"):
            angle = np.rad2deg(kin[f"{side}_knee_{axis}_rad"].to_numpy()[a:b])
            row[f"knee_{axis}_min_deg"] = float(angle.min())
            row[f"knee_{axis}_max_deg"] = float(angle.max())
        vertical = grf["grf_vertical_N"].to_numpy()[a:b]
        k = a + int(np.argmax(vertical))
        row["max_vertical_grf_N"] = float(grf["grf_vertical_N"].iloc[k])
        row["max_vertical_grf_BW"] = row["max_vertical_grf_N"] / (mass * G_M_S2)
        row["time_of_max_from_ic_s"] = float(t[k] - t[a])
        row["ap_grf_at_max_N"] = float(grf["grf_ap_N"].iloc[k])
        row["ml_grf_at_max_N"] = float(grf["grf_ml_N"].iloc[k])
        row.update(peak_context(t, grf["grf_vertical_N"].to_numpy(), a, b, k, mass))
        row["peak_near_ic"] = bool(row["time_of_max_from_ic_s"] <= ic_peak_window_s + 1e-9)
        if "friction_clipped" in grf:
            row["friction_clipped_samples"] = int(grf["friction_clipped"].to_numpy()[a:b].sum())
    raw = ((diagnostics.get("measured_force") or {}).get("raw") or {}).get(side) or {}
    if raw.get("peak_vertical_N") is not None:
        # A case with a measured force: the plate's own peak (the impact transient, which the
        # bandwidth-matched force of max_vertical_grf_N no longer shows) and its time.
        row["max_vertical_grf_raw_N"] = float(raw["peak_vertical_N"])
        row["max_vertical_grf_raw_BW"] = row["max_vertical_grf_raw_N"] / (mass * G_M_S2)
        ic = diagnostics.get("ic_time_s")
        row["time_of_raw_max_from_ic_s"] = (
            float(raw["peak_time_s"]) - float(ic) if ic is not None else np.nan
        )
    row["flight_rms_force_BW"] = diagnostics.get("flight_rms_force_BW", np.nan)
    row["flight_core_mean_com_acc_z_m_s2"] = diagnostics.get(
        "flight_core_mean_com_acc_z_m_s2", np.nan
    )
    if truth_summary is not None:
        for key in TRUTH_SUMMARY_KEYS:
            row[f"truth_{key}"] = float(truth_summary[key])
    reference = case.get("paper_reference")
    if reference:
        paper = paper_table1().loc[reference]
        row["paper_case"] = reference
        for col, value in paper.items():
            row[f"paper_{col}"] = float(value)
    return row


def grf_quality_row(case: dict, diagnostics: dict) -> dict:
    """One row of the GRF quality table: flight-phase check and flags."""
    keys = (
        "ic_time_s",
        "ic_source",
        "ground_height_m",
        "flight_samples",
        "flight_mean_error_x_m_s2",
        "flight_mean_error_y_m_s2",
        "flight_mean_error_z_m_s2",
        "flight_mean_com_acc_z_m_s2",
        "flight_core_mean_com_acc_z_m_s2",
        "flight_rms_error_m_s2",
        "flight_rms_force_N",
        "flight_rms_force_BW",
        "double_support_samples",
        "cop_bound_active_samples",
        "cop_fallback_samples",
        "negative_vertical_in_contact_samples",
        "friction_clipped_samples",
        "friction_mu",
        "grf_estimator",
        "consistent_smoothing",
        "consistent_smoothing_source",
        "consistent_fit_rms_m",
        "consistent_flight_noise_m",
        "consistent_fit_rms_to_flight_noise",
        "contact_end_source",
        "cop_method",
        "free_moment_source",
        "heading_source",
    )
    return {"case_id": case["case_id"], **{k: diagnostics.get(k, np.nan) for k in keys}}


#: The paper's tracking RMS (deg): lab trial per joint, and the range over the injury cases.
PAPER_TRACKING_RMS_DEG = {
    "lab_knee": (0.0719, 0.414),
    "lab_ankle": (0.1007, 0.3707),
    "injuries": (0.022, 1.32),
}


def with_paper_tracking_rms(row: dict) -> dict:
    """A tracking-RMS row with the paper's ranges for its joint beside it."""
    lab = PAPER_TRACKING_RMS_DEG[f"lab_{row['joint']}"]
    inj = PAPER_TRACKING_RMS_DEG["injuries"]
    order = ("case_id", "coordinate", "side", "joint", "axis", "rms_contact_deg", "rms_run_deg")
    row = {k: row[k] for k in order}
    return {
        **row,
        "paper_lab_min_deg": lab[0],
        "paper_lab_max_deg": lab[1],
        "paper_injuries_min_deg": inj[0],
        "paper_injuries_max_deg": inj[1],
        "within_0_5_deg": bool(row["rms_run_deg"] <= 0.5),
    }


#: The tables of rule ``tables``, in the order they are written.
CASE_TABLES = (
    "kinematics_summary",
    "grf_quality",
    "residuals",
    "inertia_comparison",
    "tracking_rms",
    "sim_vs_id",
)


def case_tables(
    cases: list[dict], per_case: Iterable[dict], *, ic_peak_window_s: float
) -> dict[str, list[dict]]:
    """The rows of every table of :data:`CASE_TABLES` across cases.

    ``cases``: the sheet's ``case_id``, ``injured_side``, ``body_mass_kg``, ``height_m``,
    ``sex``, ``paper_reference``; ``per_case``: each case's ``quality`` (pose.parquet's
    metadata), ``kinematics`` table, ``grf`` (table, metadata), the metadata of
    ``newton_euler``, ``anthropometry`` and ``simulation``, the ``sim_vs_id`` table and the
    ``truth`` summary (truth.parquet's metadata) or None. An OpenSim case whose sheet leaves
    the body mass empty takes its model's."""
    from ..formats.opensim_io import body_mass_kg
    from ..physics.bodymodel import geometry_from_json, inertia_comparison

    out: dict[str, list[dict]] = {name: [] for name in CASE_TABLES}
    for case, tables in zip(cases, per_case, strict=True):
        mass = body_mass_kg(case["body_mass_kg"], tables["quality"])
        case = {**case, "body_mass_kg": mass}
        grf, grf_meta = tables["grf"]
        diagnostics = grf_meta["diagnostics"]
        out["kinematics_summary"].append(
            kinematics_summary_row(case, tables["kinematics"], grf, diagnostics, tables["truth"],
                                   ic_peak_window_s=ic_peak_window_s)
        )  # fmt: skip
        out["grf_quality"].append(grf_quality_row(case, diagnostics))
        ne_meta = tables["newton_euler"]
        agreement = {f"engines_{key}": v for key, v in ne_meta["engine_agreement"].items()}
        out["residuals"].append({"case_id": case["case_id"], **ne_meta["residuals"], **agreement})
        geometry = geometry_from_json(tables["anthropometry"]["geometry"])
        inertia = inertia_comparison(geometry, mass, case["height_m"], case["sex"])
        inertia.insert(0, "case_id", case["case_id"])
        out["inertia_comparison"] += inertia.to_dict("records")
        out["tracking_rms"] += map(with_paper_tracking_rms, tables["simulation"]["tracking_rms"])
        out["sim_vs_id"] += tables["sim_vs_id"].to_dict("records")
    return out


#: Captions of the tables across cases (first line of their Markdown files).
CAPTIONS = {
    "kinematics_summary": "Kinematics summary (the paper's Table 1): knee angles over the "
    "injured foot's first contact (deg), maximum vertical GRF (N, BW) and AP/ML GRF at its "
    "time (N), as the workflow estimates them, with the vertical impulse over the contact, "
    "the mean vertical GRF over the 50 ms around the peak, peak_near_ic (peak within 20 ms "
    "of IC: suspect) and the friction-clipped samples; truth_* columns: the known values of "
    "synthetic cases; paper_* columns: the paper's Table 1 for the cases matched to L1-L3.",
    "grf_quality": "GRF quality: kinematic error M (a_com - g) in true flight, the "
    "estimator, the consistent fit's roughness weight, its source and its score (the fit's "
    "residual RMS over the COM noise measured in flight: near 1 where the residual is that "
    "noise; empty without enough flight), how the stance ended, and flags (friction cone, "
    "COP, free moment).",
    "residuals": "Root residual wrench of the inverse dynamics over ground contact (peak and "
    "RMS of its norm; thresholds 5 % of the peak GRF and 1 % of COM height times the peak "
    "GRF), and the largest difference between the Pinocchio and MuJoCo joint moments.",
    "inertia_comparison": "Principal moments of inertia about the segment COM (kg m^2): de "
    "Leva (1996) and uniform Hanavan-style solids of the same mass, and their ratio.",
    "tracking_rms": "Tracking RMS (desired minus actual angle, deg) of the knee and ankle "
    "motors, over the injured foot's contact and over the whole run (start-up transient "
    "excluded), with the paper's ranges (lab trial: ankle 0.1007-0.3707, knee 0.0719-0.414; "
    "injuries 0.022-1.32 deg).",
    "sim_vs_id": "Simulation (sim) against inverse dynamics (id), knee and ankle moments in "
    "the published convention (columns _ext_Nm: external moments, ACL convention: external "
    "knee abduction + = valgus loading; _int_Nm: internal), joint coordinate system unless "
    "the configuration says otherwise: peak in 0-100 ms after IC and its time, RMS "
    "difference and correlation in 0-150 ms; peak_*_near_ic flags a peak within 20 ms of IC "
    "(likely an impact artefact).",
    "accuracy_cases": "Accuracy against ground truth (synthetic cases): peak vertical GRF of the "
    "injured foot (error in N and %, timing error in ms), GRF RMS error (N, force vector) and "
    "COP RMS error (mm) over its first contact; knee and ankle moment errors over 0-150 ms "
    "after IC (RMS pooled over the three axes, and the largest peak error), for the "
    "simulation (sim) and the Newton-Euler inverse dynamics (id), in N m, N m/kg and % BW x "
    "height, in the published convention (_ext_: external moments, ACL convention; the "
    "moment_convention and moment_frame columns say which).",
    "accuracy_cases_moments": "Knee and ankle moment errors against ground truth per source and "
    "axis, 0-150 ms after IC, in the published convention (_ext_: external, ACL convention): "
    "RMS error, peak (largest magnitude) against the truth's, and timing of the peak.",
    "input_quality": "Input quality: per case and knee/ankle coordinate, the time shift of the "
    "simulated moment (published convention, _ext_: external) against the truth (ms, "
    "positive: late), its high-frequency noise (N m, what a 21 ms triangular average "
    "removes; the truth's own beside), RMS error and correlation over 0-150 ms after IC.",
    "grf_vs_measured": "Newton's-law GRF against the measured force, per case with a force "
    "file, over the injured foot's measured stance: peak vertical force (N) and its error (% of "
    "the measured peak) against the measured force at the kinematics' bandwidth (what the "
    "moments use; peak_vertical_measured_N) and against the plate's own unfiltered peak "
    "(peak_vertical_measured_raw_N at peak_vertical_measured_raw_time_s: the impact "
    "transient), the stance start by the plate's own force against the estimate's "
    "(stance_start_error_s), RMS errors of the vertical and horizontal force (% BW), COP error "
    "(mm); RMS differences of the knee and ankle hinge moments computed with the estimated "
    "load against those computed with the measured load (N m, % BW x height); opensim_id_*: "
    "the measured-load moments against the case's OpenSim inverse-dynamics result.",
    "gain_study": "Gain study: largest tracking RMS (deg) per case and Kp, Kv pair, and the "
    "knee and ankle moment RMS error against the truth (N m, 0-150 ms after IC) where a case "
    "has one.",
}
