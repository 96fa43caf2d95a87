"""A measured force in the workflow: grf.parquet from force-plate loads, and the rows of
``results/tables/grf_vs_measured`` that score the Newton's-law estimate against them.

With ``grf.method: measured`` the moments use the measured loads: :func:`measured_grf_table`
turns the measured load table (on the analysis grid, see
:func:`aclmoments.formats.forceplate.prepare_measured_loads`) into a table with every column of the
estimated grf.parquet (:func:`aclmoments.estimation.grf.compute_grf`), so that the later stages
read it
unchanged. The Newton's-law estimate is still computed; :func:`grf_vs_measured_row` scores it
(:func:`aclmoments.formats.forceplate.score_grf`) and the knee and ankle moments computed with it
against those computed with the measured load (:func:`aclmoments.formats.forceplate.score_moments`),
and, where the case names one, the measured-load moments against an OpenSim
inverse-dynamics result (:func:`aclmoments.formats.forceplate.compare_reference_moments`).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable

import numpy as np
import pandas as pd

from ..conventions import G_M_S2
from ..formats.forceplate import compare_reference_moments, score_grf, score_moments
from ..physics.loads import SIDES, grf_columns, intervals

log = logging.getLogger(__name__)

#: Columns of grf.parquet that :func:`measured_grf_table` recomputes from the measured loads.
_BW_COLUMNS = ("grf_vertical", "grf_ap", "grf_ml", "grf_x", "grf_y", "grf_z")


def measured_stance(measured: pd.DataFrame, side: str) -> tuple[float, float] | None:
    """Start and end time (s) of the side's first measured contact, or None."""
    runs = intervals(measured[f"{side}_contact"].to_numpy(bool))
    if not runs:
        return None
    t = measured["time_s"].to_numpy(float)
    a, b = runs[0]
    return float(t[a]), float(t[b - 1])


def measured_grf_table(
    estimated: pd.DataFrame,
    info: dict,
    measured: pd.DataFrame,
    *,
    mass_kg: float,
    injured_side: str,
) -> tuple[pd.DataFrame, dict]:
    """grf.parquet with the measured loads in place of the estimate.

    ``estimated`` and ``info``: :func:`aclmoments.estimation.grf.compute_grf`'s table and
    diagnostics on
    the analysis grid; ``measured``: the measured load table on the same ``time_s``. Per-foot
    loads, totals, the injured foot's COP, free moment and heading-frame force (with the
    estimate's heading axes), the BW columns, contact and flight flags come from the measured
    loads, and so does the initial contact (the first measured contact of the injured foot);
    ``newton_grf_z_N`` keeps the estimate's vertical force. ``unmeasured_contact`` flags the
    samples where the estimate has a foot in contact and no platform measured it (a step
    beside the plates: zero measured load there). Returns the table and the diagnostics,
    updated (``grf_source: measured``, ``unmeasured_contact_intervals_s``).
    """
    if not np.allclose(estimated["time_s"], measured["time_s"], rtol=0, atol=1e-9):
        raise ValueError("the measured loads must be on the analysis grid (same time_s)")
    table = estimated.copy()
    for side in SIDES:
        for col in grf_columns(side):
            table[col] = measured[col].to_numpy()
    for a in "xyz":
        table[f"grf_{a}_N"] = measured[f"left_grf_{a}_N"] + measured[f"right_grf_{a}_N"]
        table[f"cop_{a}_m"] = measured[f"{injured_side}_cop_{a}_m"].to_numpy()
    table["free_moment_Nm"] = measured[f"{injured_side}_free_moment_Nm"].to_numpy()
    force = measured[[f"{injured_side}_grf_{a}_N" for a in "xyz"]].to_numpy(float)
    anterior = np.asarray(info["heading_anterior"], float)
    medial = np.asarray(info["heading_medial"], float)
    table["grf_vertical_N"] = force[:, 2]
    table["grf_ap_N"] = force @ anterior
    table["grf_ml_N"] = force @ medial
    bw = mass_kg * G_M_S2
    for name in _BW_COLUMNS:
        table[f"{name}_BW"] = table[f"{name}_N"] / bw
    left = measured["left_contact"].to_numpy(bool)
    right = measured["right_contact"].to_numpy(bool)
    table["double_support"] = left & right
    table["flight"] = ~(left | right)
    table["cop_bound_active"] = False
    table["cop_fallback"] = False
    t = table["time_s"].to_numpy(float)
    out = dict(info)
    stance = measured_stance(measured, injured_side)
    out["estimate_ic_time_s"] = info.get("ic_time_s")
    if stance is not None:
        out["ic_time_s"] = stance[0]
        out["ic_index"] = int(np.searchsorted(t, stance[0] - 1e-9))
        out["ic_source"] = "measured force"
        table["time_from_ic_s"] = t - stance[0]
    out["contact_intervals_s"] = {
        s: [[float(t[a]), float(t[b - 1])] for a, b in intervals(measured[f"{s}_contact"])]
        for s in SIDES
    }
    # Contacts the estimate sees and no platform measured (a step beside the plates): the
    # measured load there is zero, which the moments cannot know. Flagged and listed.
    unmeasured = np.zeros(len(t), bool)
    for side in SIDES:
        unmeasured |= estimated[f"{side}_contact"].to_numpy(bool) & ~measured[
            f"{side}_contact"
        ].to_numpy(bool)
    table["unmeasured_contact"] = unmeasured
    out["unmeasured_contact_intervals_s"] = [
        [float(t[a]), float(t[b - 1])] for a, b in intervals(unmeasured)
    ]
    out["grf_source"] = "measured"
    out["double_support_samples"] = int((left & right).sum())
    return table, out


def grf_vs_measured_row(
    case_id: str,
    estimated: pd.DataFrame,
    measured: pd.DataFrame,
    moments_estimated: pd.DataFrame,
    moments_measured: pd.DataFrame,
    *,
    body_mass_kg: float,
    height_m: float,
    side: str,
    reference: pd.DataFrame | None = None,
    correspondence: dict | None = None,
    raw: dict | None = None,
) -> dict:
    """One row of ``grf_vs_measured``: GRF scores over the measured stance of the injured
    foot, RMS differences of the knee and ankle moments (estimated-load against
    measured-load, % BW x height) over the same stance, and, with an OpenSim
    inverse-dynamics result, the RMS difference of the measured-load moments to it.

    ``measured`` is the force at the kinematics' bandwidth (what the moments use), so its
    peak is the bandwidth-matched one; ``raw`` (the injured foot's entry of
    :func:`aclmoments.formats.forceplate.raw_peaks`, from the grf metadata) adds the plate's
    own peak and its time, the estimate's peak error against it, and the stance start by the
    plate against the estimate's (the start of the estimated contact that overlaps the
    measured stance)."""
    row = {"case": case_id}
    row.update(score_grf(estimated, measured, body_mass_kg=body_mass_kg, side=side))
    row.update(_raw_plate_scores(estimated, row, side, raw))
    t = moments_measured["time_s"].to_numpy(float)
    stance = (t >= row["stance_start_s"]) & (t <= row["stance_end_s"])
    moments = score_moments(
        moments_estimated,
        moments_measured,
        body_mass_kg=body_mass_kg,
        height_m=height_m,
        side=side,
        mask=stance,
    )
    row.update({k: v for k, v in moments.items() if k != "side"})
    if reference is not None and correspondence:
        diff = compare_reference_moments(
            moments_measured,
            reference,
            {k: v for k, v in correspondence.items() if k.startswith(side)},
            body_mass_kg=body_mass_kg,
            height_m=height_m,
            mask_time_s=(row["stance_start_s"], row["stance_end_s"]),
        )
        for coord, d in diff.items():
            short = coord.removeprefix(f"{side}_")
            row[f"opensim_id_{short}_rms_Nm"] = d["rms_difference_Nm"]
            row[f"opensim_id_{short}_rms_percent_bw_height"] = d["rms_difference_percent_bw_height"]
    return row


def _raw_plate_scores(estimated: pd.DataFrame, row: dict, side: str, raw: dict | None) -> dict:
    """The plate's own peak beside the bandwidth-matched one (:func:`grf_vs_measured_row`)."""
    nan = float("nan")
    raw = raw or {}
    peak = raw.get("peak_vertical_N")
    start = raw.get("stance_start_s")
    t = estimated["time_s"].to_numpy(float)
    on = estimated[f"{side}_contact"].to_numpy(bool)
    est_start = nan
    if start is not None and on.any():
        # The estimated contact run that overlaps the measured stance (or the first after).
        edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
        runs = list(zip(edges[::2], edges[1::2], strict=True))
        end = row["stance_end_s"]
        overlapping = [(a, b) for a, b in runs if t[b - 1] >= start and t[a] <= end]
        if overlapping:
            est_start = float(t[overlapping[0][0]])
    return {
        "peak_vertical_measured_raw_N": nan if peak is None else float(peak),
        "peak_vertical_measured_raw_time_s": nan if peak is None else float(raw["peak_time_s"]),
        "peak_vertical_error_raw_percent": nan
        if peak is None
        else 100.0 * (row["peak_vertical_estimated_N"] - peak) / peak,
        "plate_rate_hz": float(raw.get("rate_hz", nan)),
        "stance_start_measured_raw_s": nan if start is None else float(start),
        "stance_start_estimated_s": est_start,
        "stance_start_error_s": nan if start is None else est_start - float(start),
    }


def knee_ankle_moments(table: pd.DataFrame) -> pd.DataFrame:
    """``time_s`` and the knee and ankle hinge moments of a newton_euler table, named
    ``{coordinate}_Nm`` (internal: proximal on distal) as :func:`grf_vs_measured_row` and
    :func:`aclmoments.outputs.figures.plot_grf_vs_measured` read them. The one place where the
    workflow names these columns."""
    from ..formats.forceplate import KNEE_ANKLE_AXES

    columns = [
        f"{side}_{joint}_{axis}_Nm"
        for side in SIDES
        for joint, axes in KNEE_ANKLE_AXES
        for axis in axes
    ]
    return table[["time_s", *columns]]


def _raw_of(grf_meta: dict | None, side: str) -> dict | None:
    """The injured foot's raw plate values in a measured grf table's metadata, if any."""
    measured = ((grf_meta or {}).get("diagnostics") or {}).get("measured_force") or {}
    return (measured.get("raw") or {}).get(side)


def grf_vs_measured_rows(cases: list[dict], per_case: Iterable[dict]) -> list[dict]:
    """The rows of ``grf_vs_measured`` (:func:`grf_vs_measured_row`), one per case with a
    measured force: ``cases`` the sheet's ``case_id``, ``injured_side``, ``body_mass_kg``
    (empty: an OpenSim model's mass) and ``height_m``; ``per_case`` each case's ``quality``
    (pose.parquet's metadata), its measured ``grf`` table (and its metadata ``grf_meta``, for
    the plate's own peak) and ``grf_estimated`` table, its
    ``newton_euler`` and ``newton_euler_estimated`` tables, and its OpenSim ``reference``
    moments or None."""
    from ..formats.opensim_io import body_mass_kg

    rows = []
    for case, tables in zip(cases, per_case, strict=True):
        quality = tables["quality"]
        row = grf_vs_measured_row(
            case["case_id"],
            tables["grf_estimated"],
            tables["grf"],
            knee_ankle_moments(tables["newton_euler_estimated"]),
            knee_ankle_moments(tables["newton_euler"]),
            body_mass_kg=body_mass_kg(case["body_mass_kg"], quality),
            height_m=case["height_m"],
            side=case["injured_side"],
            reference=tables["reference"],
            correspondence=quality.get("opensim_coordinates"),
            raw=_raw_of(tables.get("grf_meta"), case["injured_side"]),
        )
        row = {"case_id": row.pop("case"), **row}
        log.info("case %s: %s", case["case_id"], row)
        rows.append(row)
    return rows
