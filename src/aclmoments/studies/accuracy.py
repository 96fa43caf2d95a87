"""Accuracy against ground truth (synthetic cases with known GRF, COP and joint moments).

All comparisons use the pose file's time base (the truth is written on it). Windows are after
the truth's initial contact (the start of the injured foot's first truth contact).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..conventions import G_M_S2
from ..estimation.grf import clean_mask, intervals
from .comparison import input_quality_rows, leg_coordinates, peak, rms_and_correlation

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


def published_truth(
    truth: pd.DataFrame, side: str, conventions: dict, mass_kg: float, height_m, angles=None
):
    """The knee and ankle moments of ``side`` of ``truth`` (hinge moments ``{coord}_Nm``: a
    truth, or newton_euler.parquet) in the published convention, with ``time_s``;
    ``angles``: the coordinates on the same rows (for the distal frame; default ``truth``'s
    own)."""
    published = cv.publish_moments(
        truth,
        (f"{side}_knee", f"{side}_ankle"),
        convention=conventions["moment_convention"],
        frame=conventions["moment_frame"],
        angles=truth if angles is None else angles,
        body_mass_kg=float(mass_kg),
        height_m=float(height_m),
    )
    return pd.concat([truth[["time_s"]], published], axis=1)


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
    suffix: str = "_Nm",
    height_m: float | None = None,
) -> list[dict]:
    """Per knee and ankle coordinate: RMS and peak errors over 0-150 ms after the truth IC.

    Both tables hold ``{coord}{suffix}`` columns in the same convention (``_ext_Nm``:
    external); the output's moment columns carry the convention tag (``rms_error_ext_Nm``),
    and with ``height_m`` also the error in % BW x height (``_pct_BWh``)."""
    rows = []
    unit = suffix.removeprefix("_")
    per_kg = unit.removesuffix("Nm") + "Nm_kg"
    t_e = estimate["time_s"].to_numpy() - ic_s
    t_t = truth["time_s"].to_numpy() - ic_s
    for coord in leg_coordinates(side):
        e, t = estimate[f"{coord}{suffix}"].to_numpy(), truth[f"{coord}{suffix}"].to_numpy()
        rms, r = rms_and_correlation(t_e, e, t_t, t, *MOMENT_WINDOW_S)
        pe, te = peak(t_e, e, *MOMENT_WINDOW_S)
        pt, tt = peak(t_t, t, *MOMENT_WINDOW_S)
        row = {
            "source": source,
            "coordinate": coord,
            f"rms_error_{unit}": rms,
            f"rms_error_{per_kg}": rms / body_mass_kg,
            f"peak_{unit}": pe,
            f"truth_peak_{unit}": pt,
            f"peak_error_{unit}": pe - pt,
            f"peak_error_{per_kg}": (pe - pt) / body_mass_kg,
            "peak_timing_error_ms": 1000.0 * (te - tt),
            "correlation": r,
        }
        if height_m:
            scale = 100.0 / (body_mass_kg * G_M_S2 * float(height_m))
            row[f"rms_error_{unit.removesuffix('Nm')}pct_BWh"] = rms * scale
            row[f"peak_error_{unit.removesuffix('Nm')}pct_BWh"] = (pe - pt) * scale
        rows.append(row)
    return rows


def summarise_moments(rows: list[dict]) -> dict:
    """Pooled RMS error and largest peak error per source and joint (knee, ankle), in every
    unit the rows carry (``_Nm``, ``_Nm_kg``, ``_pct_BWh``, with their convention tag)."""
    out = {}
    table = pd.DataFrame(rows)
    rms_cols = [c for c in table.columns if c.startswith("rms_error_")]
    peak_cols = [c for c in table.columns if c.startswith("peak_error_")]
    first_peak = next(c for c in peak_cols if c.endswith("Nm"))
    for (source, joint), group in table.groupby(
        [table["source"], table["coordinate"].str.split("_").str[1]], sort=True
    ):
        key = f"{source}_{joint}"
        for col in rms_cols:
            out[f"{key}_{col}"] = float(np.sqrt(np.mean(group[col] ** 2)))
        worst = group.loc[group[first_peak].abs().idxmax()]
        for col in peak_cols:
            out[f"{key}_max_{col}"] = float(worst[col])
    return out


def case_accuracy(
    case_id: str,
    side: str,
    body_mass_kg: float,
    grf: pd.DataFrame,
    sim: pd.DataFrame,
    ne: pd.DataFrame,
    truth: pd.DataFrame,
    *,
    convention: str | None = None,
    frame: str = "jcs",
    height_m: float | None = None,
) -> tuple[dict, list[dict]]:
    """Errors of the GRF, COP and knee and ankle moments of one case against its ground
    truth: one summary row and one row per source (``sim``, ``id``) and coordinate.

    With ``convention`` the published moments (``{coord}_ext_Nm`` or ``_int_Nm``, ``frame``)
    are compared with the truth's generalised forces published the same way; without, the
    generalised forces ``{coord}_Nm`` themselves."""
    from ..conventions import moment_tag, publish_moments

    mass = float(body_mass_kg)
    ic = truth_ic_time_s(truth, side)
    suffix = "_Nm"
    if convention is not None:
        suffix = f"_{moment_tag(convention)}_Nm"
        published = publish_moments(
            truth,
            (f"{side}_knee", f"{side}_ankle"),
            convention=convention,
            frame=frame,
            angles=truth,
            body_mass_kg=mass,
            height_m=float(height_m),
        )
        truth = truth.drop(columns=[c for c in published if c in truth]).join(published)
    kw = {"suffix": suffix, "height_m": height_m}
    rows = moment_accuracy(sim, truth, side, ic, "sim", mass, **kw) + moment_accuracy(
        ne, truth, side, ic, "id", mass, **kw
    )
    for row in rows:
        row["case_id"] = case_id
    summary = {
        "case_id": case_id,
        "body_mass_kg": mass,
        "truth_ic_time_s": ic,
        "moment_convention": convention or "internal (generalised forces)",
        "moment_frame": frame,
        **grf_accuracy(grf, truth, side),
        **summarise_moments(rows),
    }
    return summary, rows


def input_quality(
    cases: list[dict], simulations: Iterable[tuple[pd.DataFrame, dict]], truth: pd.DataFrame
) -> tuple[list[dict], dict, dict]:
    """One movement at several input qualities against its truth (rule ``input_quality``).

    ``cases``: the sheet's ``case_id``, ``injured_side``, ``body_mass_kg``, ``height_m`` of
    the cases of one truth; ``simulations``: each case's simulation.parquet (table,
    metadata); ``truth``: their truth table. Returns the rows of
    :func:`aclmoments.studies.comparison.input_quality_rows` of every case, the curves of
    :func:`aclmoments.outputs.figures.plot_input_quality` (``truth`` first; time after the truth's
    IC) and its ``side``, ``suffix``, ``convention`` and ``frame``, the truth's moments
    published in each case's convention with the case's body."""
    side = cases[0]["injured_side"]
    ic = truth_ic_time_s(truth, side)
    rows, curves = [], {}
    for case, (sim, meta) in zip(cases, simulations, strict=True):
        conventions = {k: meta[k] for k in ("moment_convention", "moment_frame")}
        curves[case["case_id"]] = (sim["time_s"].to_numpy() - ic, sim)
        truth_published = published_truth(
            truth, side, conventions, case["body_mass_kg"], case["height_m"]
        )
        suffix = f"_{cv.moment_tag(conventions['moment_convention'])}_Nm"
        rows += input_quality_rows(case["case_id"], sim, truth_published, ic, side, suffix=suffix)
    curves = {"truth": (truth["time_s"].to_numpy() - ic, truth_published), **curves}
    style = {"side": side, "suffix": suffix, "convention": conventions["moment_convention"],
             "frame": conventions["moment_frame"]}  # fmt: skip
    return rows, curves, style
