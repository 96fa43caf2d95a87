"""Tables across cases: the paper's Table 1 (kinematics summary) and the GRF quality table.

Each table is written as Parquet, CSV and Markdown with the same columns.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from .grf import G_M_S2, intervals
from .io import write_table, write_text_atomic

PAPER_TABLE = Path(__file__).with_name("data") / "paper_table1.csv"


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


def kinematics_summary_row(
    case: dict, kin: pd.DataFrame, grf: pd.DataFrame, diagnostics: dict
) -> dict:
    """One row of Table 1 for a case (angles in degrees over the injured foot's contact)."""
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
    row["flight_rms_force_BW"] = diagnostics.get("flight_rms_force_BW", np.nan)
    row["flight_core_mean_com_acc_z_m_s2"] = diagnostics.get(
        "flight_core_mean_com_acc_z_m_s2", np.nan
    )
    if case.get("truth_file"):
        from .io import read_table

        _, truth_meta = read_table(case["truth_file"])
        for key in TRUTH_SUMMARY_KEYS:
            row[f"truth_{key}"] = float(truth_meta["summary"][key])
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
        "cop_method",
        "heading_source",
    )
    return {"case_id": case["case_id"], **{k: diagnostics.get(k, np.nan) for k in keys}}


def write_table_set(rows: list[dict], stem: str | Path, *, stage: str, caption: str) -> None:
    """Write ``stem``.parquet, .csv and .md from rows (one per case, sorted by case id)."""
    df = pd.DataFrame(rows).sort_values("case_id", kind="stable").reset_index(drop=True)
    stem = Path(stem)
    write_table(
        df,
        stem.with_suffix(".parquet"),
        case_id=None,
        stage=stage,
        frame="",
        params={"cases": df["case_id"].tolist()},
        allow_nan=True,
    )
    write_text_atomic(df.to_csv(index=False, float_format="%.6g"), stem.with_suffix(".csv"))
    md = df.to_markdown(index=False, floatfmt=".4g", missingval="")
    write_text_atomic(f"{caption}\n\n{md}\n", stem.with_suffix(".md"))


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
