"""Accuracy against ground truth (synthetic cases with known GRF, COP and joint moments).

All comparisons use the pose file's time base (the truth is written on it). Windows are after
the truth's initial contact (the start of the injured foot's first truth contact).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .comparison import leg_coordinates, peak, rms_and_correlation
from .grf import clean_mask, intervals

MOMENT_WINDOW_S = (0.0, 0.15)


#: Force-plate contact of the truth: gaps up to 5 ms (the soft contact chatters) are filled and
#: touches shorter than 10 ms dropped.
TRUTH_MIN_GAP_S = 0.005
TRUTH_MIN_CONTACT_S = 0.01


def truth_contact(truth: pd.DataFrame, side: str) -> np.ndarray:
    """The truth's contact mask of one foot, cleaned of chatter (see the constants)."""
    dt = float(np.median(np.diff(truth["time_s"].to_numpy())))
    return clean_mask(
        truth[f"{side}_contact"].to_numpy(bool), dt, TRUTH_MIN_CONTACT_S, TRUTH_MIN_GAP_S
    )


def truth_ic_time_s(truth: pd.DataFrame, side: str) -> float:
    runs = intervals(truth_contact(truth, side))
    if not runs:
        raise ValueError(f"the truth has no contact of the {side} foot")
    return float(truth["time_s"].iloc[runs[0][0]])


def grf_accuracy(grf: pd.DataFrame, truth: pd.DataFrame, side: str) -> dict:
    """Peak vertical GRF error (N, %), its timing error (ms), GRF RMS error (N, vector) and
    COP RMS error (mm, horizontal) over the injured foot's first truth contact."""
    runs = intervals(truth_contact(truth, side))
    a, b = runs[0]
    t_truth = truth["time_s"].to_numpy()[a:b]
    t_est = grf["time_s"].to_numpy()
    f_truth = truth[[f"{side}_grf_{x}_N" for x in "xyz"]].to_numpy()[a:b]
    f_est = np.stack([np.interp(t_truth, t_est, grf[f"{side}_grf_{x}_N"]) for x in "xyz"], 1)
    k_truth = int(np.argmax(f_truth[:, 2]))
    window = (t_est >= t_truth[0] - 1e-9) & (t_est <= t_truth[-1] + 1e-9)
    vertical = grf[f"{side}_grf_z_N"].to_numpy()
    k_est = np.flatnonzero(window)[int(np.argmax(vertical[window]))]
    peak_truth, peak_est = float(f_truth[k_truth, 2]), float(vertical[k_est])
    cop_truth = truth[[f"{side}_cop_{x}_m" for x in "xy"]].to_numpy()[a:b]
    cop_est = np.stack([np.interp(t_truth, t_est, grf[f"{side}_cop_{x}_m"]) for x in "xy"], 1)
    in_contact = np.interp(t_truth, t_est, grf[f"{side}_contact"].astype(float)) > 0.5
    cop_err = np.linalg.norm(cop_est - cop_truth, axis=1)[in_contact]
    return {
        "truth_peak_vertical_grf_N": peak_truth,
        "peak_vertical_grf_N": peak_est,
        "peak_vertical_grf_error_N": peak_est - peak_truth,
        "peak_vertical_grf_error_percent": 100.0 * (peak_est - peak_truth) / peak_truth,
        "peak_vertical_grf_timing_error_ms": 1000.0 * (t_est[k_est] - t_truth[k_truth]),
        "grf_rms_error_N": float(np.sqrt(np.mean(np.sum((f_est - f_truth) ** 2, axis=1)))),
        "cop_rms_error_mm": 1000.0 * float(np.sqrt(np.mean(cop_err**2)))
        if cop_err.size
        else float("nan"),
    }


def moment_accuracy(
    estimate: pd.DataFrame,
    truth: pd.DataFrame,
    side: str,
    ic_s: float,
    source: str,
    body_mass_kg: float,
) -> list[dict]:
    """Per knee and ankle coordinate: RMS and peak errors over 0-150 ms after the truth IC."""
    rows = []
    t_e = estimate["time_s"].to_numpy() - ic_s
    t_t = truth["time_s"].to_numpy() - ic_s
    for coord in leg_coordinates(side):
        e, t = estimate[f"{coord}_Nm"].to_numpy(), truth[f"{coord}_Nm"].to_numpy()
        rms, r = rms_and_correlation(t_e, e, t_t, t, *MOMENT_WINDOW_S)
        pe, te = peak(t_e, e, *MOMENT_WINDOW_S)
        pt, tt = peak(t_t, t, *MOMENT_WINDOW_S)
        rows.append(
            {
                "source": source,
                "coordinate": coord,
                "rms_error_Nm": rms,
                "rms_error_Nm_kg": rms / body_mass_kg,
                "peak_Nm": pe,
                "truth_peak_Nm": pt,
                "peak_error_Nm": pe - pt,
                "peak_error_Nm_kg": (pe - pt) / body_mass_kg,
                "peak_timing_error_ms": 1000.0 * (te - tt),
                "correlation": r,
            }
        )
    return rows


def summarise_moments(rows: list[dict]) -> dict:
    """Pooled RMS error and largest peak error per source and joint (knee, ankle)."""
    out = {}
    table = pd.DataFrame(rows)
    for (source, joint), group in table.groupby(
        [table["source"], table["coordinate"].str.split("_").str[1]], sort=True
    ):
        key = f"{source}_{joint}"
        out[f"{key}_rms_error_Nm"] = float(np.sqrt(np.mean(group["rms_error_Nm"] ** 2)))
        out[f"{key}_rms_error_Nm_kg"] = float(np.sqrt(np.mean(group["rms_error_Nm_kg"] ** 2)))
        worst = group.loc[group["peak_error_Nm"].abs().idxmax()]
        out[f"{key}_max_peak_error_Nm"] = float(worst["peak_error_Nm"])
        out[f"{key}_max_peak_error_Nm_kg"] = float(worst["peak_error_Nm_kg"])
    return out


def case_accuracy(
    case_id: str,
    side: str,
    body_mass_kg: float,
    grf: pd.DataFrame,
    sim: pd.DataFrame,
    ne: pd.DataFrame,
    truth: pd.DataFrame,
) -> tuple[dict, list[dict]]:
    """Errors of the GRF, COP and knee and ankle moments of one case against its ground
    truth: one summary row and one row per source (``sim``, ``id``) and coordinate."""
    mass = float(body_mass_kg)
    ic = truth_ic_time_s(truth, side)
    rows = moment_accuracy(sim, truth, side, ic, "sim", mass) + moment_accuracy(
        ne, truth, side, ic, "id", mass
    )
    for row in rows:
        row["case_id"] = case_id
    summary = {
        "case_id": case_id,
        "body_mass_kg": mass,
        "truth_ic_time_s": ic,
        **grf_accuracy(grf, truth, side),
        **summarise_moments(rows),
    }
    return summary, rows
