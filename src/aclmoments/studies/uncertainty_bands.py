"""The bands, peaks, intervals and coverage made of the draws of
:mod:`aclmoments.studies.uncertainty`.

Per case (rule ``uncertainty``, :func:`case_bands`): percentiles of the draws at every time
(:func:`bands`), with the calibrated bands of :mod:`aclmoments.studies.calibration` where an
error-curve
file is given; the peaks of the injured leg's knee and ankle moments with their 90 % intervals
and the variance share of each error source (:func:`peak_rows`); the paper's Table 1 values
with intervals (:func:`table1_row`). Across cases (rule ``uncertainty_tables``):
:func:`peaks_with_intervals` and the coverage of the truth by the bands
(:func:`coverage_table`).
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..pipeline.tables import StageTable
from . import calibration as cal
from .accuracy import published_truth, truth_ic_time_s
from .band_keys import PEAK_WINDOWS, PERCENTILES, SOURCES, TABLE1_KEYS, percentile_column
from .comparison import leg_coordinates, peak, window_mask

log = logging.getLogger(__name__)


def value_columns(draws: pd.DataFrame) -> list[str]:
    skip = {"time_s", "time_from_ic_s", "draw", "body_mass_kg"}
    return [c for c in draws.columns if c not in skip]


def bands(draws: pd.DataFrame, nominal: pd.DataFrame | None = None) -> pd.DataFrame:
    """Percentiles :data:`PERCENTILES` over the draws at every time, per value column:
    ``{stem}_p05{unit}`` ...; with ``nominal`` (the deterministic chain, same long layout with
    one draw) also its values under the plain column names."""
    cols = value_columns(draws)
    times = np.unique(draws["time_s"].to_numpy())
    n_draws = draws["draw"].nunique()
    if len(draws) != len(times) * n_draws:
        raise ValueError("the draws do not share one time grid")
    values = draws[cols].to_numpy(float).reshape(len(times), n_draws, len(cols))
    pct = np.percentile(values, PERCENTILES, axis=1)  # (P, T, C)
    first = draws.drop_duplicates("time_s")
    out = {"time_s": times, "time_from_ic_s": first["time_from_ic_s"].to_numpy(float)}
    for j, col in enumerate(cols):
        if nominal is not None:
            out[col] = nominal[col].to_numpy(float)
        for i, p in enumerate(PERCENTILES):
            out[percentile_column(col, p)] = pct[i, :, j]
    return pd.DataFrame(out)


def peak_values(
    draws: pd.DataFrame, column: str, window_s: tuple[float, float], sign: float
) -> np.ndarray:
    """Per draw, the peak of ``column`` in ``window_s`` after IC in the direction ``sign``
    (the sign of the deterministic peak): ``sign * max(sign * x)``."""
    mask = window_mask(draws["time_from_ic_s"].to_numpy(), *window_s)
    sub = draws.loc[mask, ["draw", column]]
    return sign * (sign * sub[column]).groupby(sub["draw"]).max().to_numpy(float)


def variance_shares(per_source: dict[str, np.ndarray]) -> dict[str, float]:
    """Each source's share of the summed variances of its one-source batch (sum 1; NaN
    when no source varies)."""
    var = {s: float(np.var(x, ddof=1)) if len(x) > 1 else 0.0 for s, x in per_source.items()}
    total = sum(var.values())
    return {s: (v / total if total > 0 else float("nan")) for s, v in var.items()}


def _calibrated_limits(band: pd.DataFrame | None, column: str):
    """The calibrated 5 and 95 % limits (N,) of ``column`` (a published moment in N m: the
    estimate minus the validation draws' error curves of its input quality,
    :mod:`aclmoments.studies.calibration`) and their times after IC, or None without them."""
    if band is None:
        return None
    lo_col, hi_col = cv.calibrated_column(column, 5), cv.calibrated_column(column, 95)
    if lo_col not in band or hi_col not in band:
        return None
    return (band["time_from_ic_s"].to_numpy(float), band[lo_col].to_numpy(float),
            band[hi_col].to_numpy(float))  # fmt: skip


def _window_limits(band: pd.DataFrame | None, column: str, window_s):
    """The calibrated 5 and 95 % limits of ``column`` (:func:`_calibrated_limits`) at the
    samples of ``window_s`` (s after IC) where both are known, or None without any."""
    limits = _calibrated_limits(band, column)
    if limits is None:
        return None
    t, lo, hi = limits
    mask = window_mask(t, *window_s)
    ok = mask & np.isfinite(lo) & np.isfinite(hi)
    return (lo[ok], hi[ok]) if ok.any() else None


def sign_resolved_fraction(band: pd.DataFrame | None, column: str, window_s) -> float:
    """The fraction of the samples of ``window_s`` (s after IC) at which the calibrated 5-95 %
    band of ``column`` (:func:`_calibrated_limits`) lies on one side of zero: where it
    straddles zero, the estimator's own error at this input quality could flip the moment's
    sign. NaN without calibrated bands."""
    limits = _window_limits(band, column, window_s)
    if limits is None:
        return float("nan")
    lo, hi = limits
    return float(np.mean((lo > 0.0) | (hi < 0.0)))


def peak_sign_resolved(band: pd.DataFrame | None, column: str, window_s, sign: float) -> float:
    """1.0 where the calibrated 5-95 % band of ``column`` (:func:`_calibrated_limits`) over
    ``window_s`` (s after IC) leaves the truth's peak there (its largest-magnitude sample) no
    sign but ``sign`` (+1 or -1, the estimate's peak's): every path inside the band reaches
    farther to that side than it can to the other (for +1: the band's largest lower limit is
    positive and larger than the magnitude of its smallest lower limit). 0.0 where a path
    inside the band has its peak of the other sign, even if the band keeps to one side of
    zero at the estimate's peak: the truth's largest sample may fall at another instant. NaN
    without calibrated bands in the window."""
    limits = _window_limits(band, column, window_s)
    if limits is None:
        return float("nan")
    lo, hi = limits
    if sign < 0:  # the same test on the mirrored band
        lo, hi = -hi, -lo
    surely, possibly_other = float(np.max(lo)), max(0.0, float(-np.min(lo)))
    return float(surely > 0.0 and surely > possibly_other)


def peak_rows(
    case: dict,
    nominal: pd.DataFrame,
    draws: pd.DataFrame,
    shares: pd.DataFrame | None,
    side: str,
    tag: str,
    band: pd.DataFrame | None = None,
) -> list[dict]:
    """Peaks of the injured leg's six knee and ankle moments in :data:`PEAK_WINDOWS`: the
    deterministic value, the median and 90 % interval of the draws (N m and N m/kg), the
    variance share of each source and the dominant one, and where ``band`` holds calibrated
    bands whether they resolve the peak's sign (:func:`peak_sign_resolved`) and in how much
    of the window they resolve the moment's (:func:`sign_resolved_fraction`)."""
    rows = []
    for coord in leg_coordinates(side):
        for unit in ("Nm", "Nm_kg"):
            col = f"{coord}_{tag}_{unit}"
            for wname, window in PEAK_WINDOWS.items():
                mask = window_mask(nominal["time_from_ic_s"].to_numpy(), *window)
                x = nominal.loc[mask, col].to_numpy(float)
                if not len(x):
                    continue
                k = int(np.argmax(np.abs(x)))
                value = float(x[k])
                sign = 1.0 if value >= 0 else -1.0
                peaks = peak_values(draws, col, window, sign)
                row = {
                    "case_id": case["case_id"],
                    "coordinate": coord,
                    "axis": coord.removeprefix(f"{side}_"),
                    "unit": unit.replace("Nm_kg", "N m/kg").replace("Nm", "N m"),
                    "window": wname,
                    "peak": value,
                    "p05": float(np.percentile(peaks, 5)),
                    "p50": float(np.percentile(peaks, 50)),
                    "p95": float(np.percentile(peaks, 95)),
                    "draws": len(peaks),
                    "peak_sign_resolved": peak_sign_resolved(
                        band, f"{coord}_{tag}_Nm", window, sign
                    ),
                    "sign_resolved_fraction": sign_resolved_fraction(
                        band, f"{coord}_{tag}_Nm", window
                    ),
                }
                if shares is not None and len(shares):
                    per = {
                        s: peak_values(shares[shares["source"] == s], col, window, sign)
                        for s in SOURCES
                        if (shares["source"] == s).any()
                    }
                    sh = variance_shares(per)
                    for s in SOURCES:
                        row[f"share_{s}"] = sh.get(s, float("nan"))
                    total = sum(np.var(v, ddof=1) for v in per.values() if len(v) > 1)
                    all_var = float(np.var(peaks, ddof=1)) if len(peaks) > 1 else float("nan")
                    row["additivity"] = total / all_var if all_var > 0 else float("nan")
                    known = {s: v for s, v in sh.items() if v == v}
                    row["dominant_source"] = max(known, key=known.get) if known else ""
                rows.append(row)
    return rows


def table1_row(case: dict, nominal: dict, summary: pd.DataFrame) -> dict:
    """The paper's Table 1 values of a case with the 5th and 95th percentiles of the draws."""
    row = {"case_id": case["case_id"], "draws": len(summary)}
    for key in TABLE1_KEYS:
        values = summary[key].to_numpy(float)
        values = values[np.isfinite(values)]
        row[key] = nominal.get(key, np.nan)
        row[f"{key}_p05"] = float(np.percentile(values, 5)) if len(values) else np.nan
        row[f"{key}_p95"] = float(np.percentile(values, 95)) if len(values) else np.nan
    return row


def coverage_rows(
    case_id: str,
    band: pd.DataFrame,
    truth: pd.DataFrame,
    truth_ic_s: float,
    side: str,
    tag: str,
    window_s: tuple[float, float] = (0.0, 0.15),
    target: float = 0.8,
) -> list[dict]:
    """Per knee and ankle axis of the injured leg: the fraction of the truth's samples in
    ``window_s`` after the truth's IC that lie inside the 5-95 % band (band interpolated to
    the truth's times; N m), the band's mean width, the median's RMS error and whether the
    coverage reaches ``target``. ``truth`` holds the published ``{coord}_{tag}_Nm``."""
    t_truth = truth["time_s"].to_numpy(float)
    mask = window_mask(t_truth - truth_ic_s, *window_s)
    t = t_truth[mask]
    tb = band["time_s"].to_numpy(float)
    inside_band = (t >= tb[0] - 1e-9) & (t <= tb[-1] + 1e-9)
    rows = []
    for coord in leg_coordinates(side):
        col = f"{coord}_{tag}_Nm"
        y = truth[col].to_numpy(float)[mask][inside_band]
        tt = t[inside_band]
        lo = np.interp(tt, tb, band[percentile_column(col, 5)])
        hi = np.interp(tt, tb, band[percentile_column(col, 95)])
        med = np.interp(tt, tb, band[percentile_column(col, 50)])
        covered = float(np.mean((y >= lo) & (y <= hi))) if len(y) else float("nan")
        rows.append(
            {
                "case_id": case_id,
                "coordinate": col,
                "axis": coord.removeprefix(f"{side}_"),
                "samples": int(len(y)),
                "coverage": covered,
                "target": target,
                "meets_target": bool(covered >= target),
                "mean_band_width_Nm": float(np.mean(hi - lo)) if len(y) else float("nan"),
                "median_rms_error_Nm": float(np.sqrt(np.mean((med - y) ** 2)))
                if len(y)
                else float("nan"),
                "median_bias_Nm": float(np.mean(med - y)) if len(y) else float("nan"),
                # Why a band misses the truth: the median's bias beyond the half width
                # (a systematic error of the estimate), or a band too narrow for the error.
                "miss_cause": ""
                if not len(y) or covered >= target
                else "bias"
                if abs(float(np.mean(med - y))) > 0.5 * float(np.mean(hi - lo))
                else "width",
                "truth_rms_Nm": float(np.sqrt(np.mean(y**2))) if len(y) else float("nan"),
                **_calibrated_coverage(band, col, tb, tt, y),
                **_peak_signs(band, col, y, window_s),
            }
        )
    return rows


def _peak_signs(band: pd.DataFrame, col: str, truth_y: np.ndarray, window_s) -> dict:
    """Whether the estimate's peak in ``window_s`` (the largest-magnitude sample of the
    deterministic chain ``band[col]``, s after its IC) has the sign of the truth's peak
    (``truth_y``, the truth's samples in the window), and whether the calibrated band resolves
    that sign (:func:`peak_sign_resolved`; NaN without calibrated bands)."""
    if col not in band or "time_from_ic_s" not in band:
        return {"peak_sign_right": float("nan"), "peak_sign_resolved": float("nan")}
    t = band["time_from_ic_s"].to_numpy(float)
    value, _ = peak(t, band[col].to_numpy(float), *window_s)
    if not len(truth_y) or not np.isfinite(value):
        return {"peak_sign_right": float("nan"), "peak_sign_resolved": float("nan")}
    truth_peak = float(truth_y[int(np.argmax(np.abs(truth_y)))])
    return {
        "peak_sign_right": float(np.sign(value) == np.sign(truth_peak)),
        "peak_sign_resolved": peak_sign_resolved(band, col, window_s, 1.0 if value >= 0 else -1.0),
    }


def _calibrated_coverage(band, col, tb, tt, y) -> dict:
    """Coverage and mean width of the calibrated 5-95 % band (:mod:`aclmoments.studies.calibration`)
    where the band file has it; NaN where it does not."""
    lo_col, hi_col = cv.calibrated_column(col, 5), cv.calibrated_column(col, 95)
    if lo_col not in band or not len(y):
        return {"calibrated_coverage": float("nan"), "calibrated_band_width_Nm": float("nan")}
    lo = np.interp(tt, tb, band[lo_col])
    hi = np.interp(tt, tb, band[hi_col])
    ok = np.isfinite(lo) & np.isfinite(hi)
    if not ok.any():
        return {"calibrated_coverage": float("nan"), "calibrated_band_width_Nm": float("nan")}
    return {
        "calibrated_coverage": float(np.mean((y[ok] >= lo[ok]) & (y[ok] <= hi[ok]))),
        "calibrated_band_width_Nm": float(np.mean(hi[ok] - lo[ok])),
    }


def _peak_sign_note(rows: list[dict]) -> str:
    """How often the peak's sign is right where the calibrated band resolves it and where it
    does not (rows with both verdicts)."""
    judged = [r for r in rows if np.isfinite(r.get("peak_sign_resolved", float("nan")))
              and np.isfinite(r.get("peak_sign_right", float("nan")))]  # fmt: skip
    if not judged:
        return ""
    resolved = [r for r in judged if r["peak_sign_resolved"] == 1.0]
    unresolved = [r for r in judged if r["peak_sign_resolved"] == 0.0]

    def right(group):
        return sum(int(r["peak_sign_right"]) for r in group)

    return (
        f"**Peak signs** (0-150 ms, the estimate's largest-magnitude sample against the "
        f"truth's): the calibrated band over the window resolves the peak's sign (every path "
        f"inside it peaks to the estimate's side) on {len(resolved)} case-axis pairs, "
        f"{right(resolved)} of them with the truth's sign; it does not on {len(unresolved)}, "
        f"{right(unresolved)} of them with the truth's sign.\n"
    )


def coverage_note(rows: list[dict], target: float) -> str:
    """What the coverage table says, under-coverage first (never left out)."""
    low = [r for r in rows if not r["meets_target"]]
    lines = []
    if not rows:
        return "No case with a truth file: no coverage to report."
    cal = [r for r in rows if np.isfinite(r.get("calibrated_coverage", float("nan")))]
    if cal:
        met = [r for r in cal if r["calibrated_coverage"] >= target]
        worst = min(cal, key=lambda r: r["calibrated_coverage"])
        lines.append(
            f"**Calibrated bands** (the estimate minus the validation draws' error curves of "
            f"the other designs): {len(met)} of {len(cal)} case-axis pairs reach "
            f"{100 * target:.0f} % (median coverage "
            f"{100 * float(np.median([r['calibrated_coverage'] for r in cal])):.0f} %; lowest "
            f"{worst['case_id']} {worst['axis']}, {100 * worst['calibrated_coverage']:.0f} %).\n"
        )
        lines.append(_peak_sign_note(cal))
    if not low:
        lines.append(
            f"Every case and axis reaches the target: the truth lies inside the 90 % band "
            f"for at least {100 * target:.0f} % of the samples 0-150 ms after IC."
        )
        return "\n".join(lines)
    lines.append(
        f"**Under-coverage:** {len(low)} of {len(rows)} case-axis pairs stay below "
        f"{100 * target:.0f} %:"
    )
    for r in low:
        cause = {
            "bias": "the median's bias exceeds the band's half width",
            "width": "the band is too narrow for the error about its median",
        }.get(r.get("miss_cause", ""), "")
        lines.append(
            f"- {r['case_id']} {r['axis']}: {100 * r['coverage']:.0f} %, {cause} (band width "
            f"{r['mean_band_width_Nm']:.3g} N m, median off the truth by "
            f"{r['median_rms_error_Nm']:.3g} N m RMS, mean bias {r['median_bias_Nm']:+.3g} N m)"
        )
    lines.append(
        "\nThe draws are centred on the case's own estimate: where the estimate is biased by "
        "something no modelled source reproduces (the Newton's-law GRF smoothing the impact "
        "peak, the foot-point COP path against the truth's, the rigid foot), the band is "
        "narrower than the error and the truth falls outside it. Such an axis's band is a "
        "lower bound of its uncertainty."
    )
    return "\n".join(lines)


#: Captions of the uncertainty tables (first line of their Markdown files).
CAPTIONS = {
    "peaks_with_intervals": "The paper's Table 1 (knee angles over the injured foot's first "
    "contact, peak vertical GRF and the AP/ML GRF at its time) and the peak knee and ankle "
    "moments of the injured leg (inverse dynamics, published convention: _ext_ external, "
    "ACL convention) in 0-100 ms and 80-150 ms after IC, each with the 5th and 95th "
    "percentiles of the perturbed re-runs (a 90 % interval), and for the peaks the variance "
    "share of each error source (one-source batches; shares sum to 1) and the dominant one; "
    "'peak sign': whether the calibrated 90 % band (the estimate minus the error curves of the "
    "validation draws of its input quality) resolves the sign of the window's peak: every "
    "path inside the band over the window reaches farther to the estimate's side of zero "
    "than to the other (NOT resolved: the estimator's own error could give the truth a peak "
    "of the other sign, at that instant or another), and 'window resolved' the fraction of "
    "the window in which the band keeps to one side of zero.",
    "uncertainty_coverage": "Coverage of the truth by the 90 % bands (5th-95th percentile of "
    "the perturbed re-runs) of the knee and ankle moments of the injured leg (inverse "
    "dynamics, published convention), per truth case and axis, over 0-150 ms after the "
    "truth's IC: the fraction of the truth's samples inside the band (column target: "
    "uncertainty.coverage_target), the band's mean width, the RMS error and mean bias of the "
    "band's median against the truth; and the coverage and mean width of the calibrated band "
    "(the case's estimate minus the error curves of the validation draws of its input quality "
    "and of the other designs: leave-one-design-out, widened for a design not seen as "
    "uncertainty.calibration_widening says, with its own design left out of that choice too; "
    "aclmoments.studies.calibration).",
}


def _interval(value: float, lo: float, hi: float, digits: int = 3) -> str:
    if value != value:
        return ""
    return f"{value:.{digits}g} [{lo:.{digits}g}, {hi:.{digits}g}]"


def peaks_markdown(table1: pd.DataFrame, peaks: pd.DataFrame, caption: str) -> str:
    """Markdown of peaks_with_intervals: Table 1 with intervals, then the peaks in N m with
    their intervals and variance shares."""
    keys = (
        "knee_flexion_min_deg", "knee_flexion_max_deg", "knee_valgus_min_deg",
        "knee_valgus_max_deg", "knee_int_rotation_min_deg", "knee_int_rotation_max_deg",
        "max_vertical_grf_BW", "ap_grf_at_max_N", "ml_grf_at_max_N",
    )  # fmt: skip
    t1 = pd.DataFrame(
        [
            {"case_id": r["case_id"], "draws": int(r["draws"]),
             **{k: _interval(r[k], r[f"{k}_p05"], r[f"{k}_p95"]) for k in keys}}
            for _, r in table1.sort_values("case_id").iterrows()
        ]
    )  # fmt: skip
    rows = []
    for _, r in peaks[peaks["unit"] == "N m"].sort_values(["case_id", "window"]).iterrows():
        row = {
            "case_id": r["case_id"],
            "window": r["window"].replace("_", "-").replace("ms", " ms"),
            "axis": r["axis"],
            "peak N m [5 %, 95 %]": _interval(r["peak"], r["p05"], r["p95"]),
        }
        kg = peaks[
            (peaks["case_id"] == r["case_id"])
            & (peaks["coordinate"] == r["coordinate"])
            & (peaks["window"] == r["window"])
            & (peaks["unit"] == "N m/kg")
        ]
        if len(kg):
            k = kg.iloc[0]
            row["peak N m/kg [5 %, 95 %]"] = _interval(k["peak"], k["p05"], k["p95"])
        for s in SOURCES:
            if f"share_{s}" in r:
                row[s] = f"{r[f'share_{s}']:.2f}" if r[f"share_{s}"] == r[f"share_{s}"] else ""
        row["dominant"] = r.get("dominant_source", "")
        resolved = r.get("peak_sign_resolved", float("nan"))
        if resolved == resolved:
            row["peak sign"] = "resolved" if resolved else "NOT resolved"
            row["window resolved"] = f"{100 * r['sign_resolved_fraction']:.0f} %"
        rows.append(row)
    return (
        f"{caption}\n\n## Table 1 with 90 % intervals (value [5th, 95th percentile])\n\n"
        f"{t1.to_markdown(index=False)}\n\n## Peak moments with 90 % intervals and variance "
        f"shares\n\n{pd.DataFrame(rows).to_markdown(index=False)}\n"
    )


# --------------------------------------------------------------------------------------------
# One case's bands (rule uncertainty) and the tables across cases (rule uncertainty_tables)
# --------------------------------------------------------------------------------------------

#: What the columns of uncertainty.parquet are (its metadata).
BAND_COLUMNS_NOTE = (
    "{coord}_{tag}_{unit}: the deterministic chain (inverse dynamics); "
    "{coord}_{tag}_pNN_{unit}: the NNth percentile of the draws; N m/kg per the draw's own "
    "body mass; {coord}_{tag}_cal_pNN_Nm: the NNth percentile of the deterministic chain "
    "minus the validation draws' error curves (aclmoments.studies.calibration)"
)


def calibrated(
    band: pd.DataFrame,
    nominal: pd.DataFrame,
    case: dict,
    tag: str,
    residuals: pd.DataFrame,
    *,
    quality: str,
    design: str | None,
    settings: cal.BandCalibration,
) -> tuple[pd.DataFrame, dict]:
    """``band`` with the calibrated bands
    (:func:`aclmoments.studies.calibration.add_calibrated_bands`)
    made of the error curves ``residuals`` of the validation draws of the case's ``quality``
    without those of its own ``design`` (a truth case; the widening is then chosen without it
    too), and what they were made of."""
    subset = cal.calibration_subset(residuals, quality, design)
    # The deterministic chain's body mass (a case with a model file takes the model's).
    mass = float(nominal["body_mass_kg"].iloc[0])
    bw_height = mass * cv.G_M_S2 * float(case["height_m"])
    band, info = cal.add_calibrated_bands(
        band, subset, case["injured_side"], tag, bw_height, PERCENTILES, settings
    )
    info |= {"calibration_quality": quality, "calibration_left_out_design": design}
    return band, info


def case_bands(
    case: dict,
    batches: list[tuple[pd.DataFrame, dict]],
    summaries: list[pd.DataFrame],
    shares: tuple[pd.DataFrame, dict],
    residuals: pd.DataFrame | None = None,
    *,
    quality: str | None = None,
    design: str | None = None,
    settings: cal.BandCalibration | None = None,
    calibration_file: str | None = None,
    measured_loads: bool = False,
) -> dict[str, StageTable]:
    """The tables of one case from its batches of draws (:func:`aclmoments.studies.uncertainty.
    run_batch`: ``batches`` the (draws table, metadata) of each all-source batch, the first
    holding the nominal draw; ``summaries`` their summary tables; ``shares`` the one-source
    batch): the bands (``bands``: :func:`bands`, calibrated with ``residuals`` when given,
    see :func:`calibrated`, made as ``settings`` says, by default the pooled percentiles not
    widened), the peaks with intervals and shares (``peaks``) and Table 1 with intervals
    (``table1``). ``measured_loads``: the case's chain applies a measured force, so the
    error curves, which are the Newton's-law estimator's, do not apply to it: no calibrated
    bands (its estimate's are checked against the plate in ``calibration_on_plates``)."""
    tables, metas = zip(*batches, strict=True)
    draws = pd.concat([t[t["source"] == "all"] for t in tables], ignore_index=True)
    draws = draws.sort_values(["time_s", "draw"], kind="stable").reset_index(drop=True)
    nominal = tables[0][tables[0]["source"] == "nominal"].reset_index(drop=True)
    share_draws = shares[0][shares[0]["source"] != "nominal"]
    summary = pd.concat(summaries, ignore_index=True)
    nominal_row = summary[summary["source"] == "nominal"].iloc[0].to_dict()
    summary = summary[summary["source"] == "all"]
    meta = metas[0]
    tag = cv.moment_tag(meta["moment_convention"])
    band = bands(draws.drop(columns="source"), nominal)
    calibration = {"calibration": "none (uncertainty.calibration_file is null)"}
    if residuals is not None and measured_loads:
        calibration = {"calibration": "none: the chain applies the measured force, and the "
                       "error curves are the load estimator's"}  # fmt: skip
    elif residuals is not None:
        band, calibration = calibrated(
            band, nominal, case, tag, residuals, quality=quality, design=design,
            settings=settings or cal.BandCalibration(),
        )  # fmt: skip
        calibration["calibration_file"] = str(calibration_file)
        log.info("case %s: calibrated bands %s", case["case_id"], calibration)
    cost = [m["cost"] for m in (*metas, shares[1])]
    n_draws = int(draws["draw"].nunique())
    log.info("case %s: %d draws, %d share draws, cost %s", case["case_id"], n_draws,
             len(share_draws["draw"]), cost)  # fmt: skip
    extra = {
        "draws": n_draws,
        "percentiles": list(PERCENTILES),
        "cost": cost,
        "nominal_ic_time_s": meta["nominal_ic_time_s"],
        "seeds": meta["seeds"],
        "moment_convention": meta["moment_convention"],
        "moment_frame": meta["moment_frame"],
        "columns": BAND_COLUMNS_NOTE,
        **calibration,
    }
    params = meta["params"]
    peaks = peak_rows(case, nominal, draws, share_draws, case["injured_side"], tag, band)
    unresolved = sorted(
        {f"{r['axis']} ({r['window']})" for r in peaks if r["peak_sign_resolved"] == 0.0}
    )
    if unresolved:
        log.warning(
            "case %s: the calibrated 90 %% band (the estimator's error at %s input quality) "
            "admits a peak of the other sign in the window for %s: the sign of these external "
            "moment peaks is not resolved by the estimate", case["case_id"], quality,
            ", ".join(unresolved),
        )  # fmt: skip
    extra["peak_sign_not_resolved"] = unresolved
    return {
        "bands": StageTable(
            band,
            "uncertainty",
            "published knee and ankle moments (inverse dynamics) and the injured foot's GRF "
            "(heading frame) against time after the deterministic IC",
            params,
            extra,
            allow_nan=residuals is not None,  # calibrated bands: NaN past the draws' span
        ),
        "peaks": StageTable(
            pd.DataFrame(peaks), "uncertainty_peaks",
            "peaks of the published moments in the windows after IC", params, extra,
            allow_nan=True,
        ),
        "table1": StageTable(
            pd.DataFrame([table1_row(case, nominal_row, summary)]), "uncertainty_table1",
            "Table 1 values (deg, N, BW, s) with the 5th and 95th percentiles of the draws",
            params, extra, allow_nan=True,
        ),
    }  # fmt: skip


def peaks_with_intervals(table1: pd.DataFrame, peaks: pd.DataFrame) -> pd.DataFrame:
    """The long table of peaks_with_intervals: per case, its Table 1 values (window ``first
    contact``) and then its peaks (``peak {axis} ({unit})``), each with ``value``, ``p05``,
    ``p95``, ``draws`` and for the peaks the variance shares."""
    rows = []
    for _, r in table1.iterrows():
        for key in TABLE1_KEYS:
            rows.append(
                {
                    "case_id": r["case_id"],
                    "quantity": key,
                    "window": "first contact",
                    "value": r[key],
                    "p05": r[f"{key}_p05"],
                    "p95": r[f"{key}_p95"],
                    "draws": r["draws"],
                }
            )
    skip = ("case_id", "axis", "unit", "coordinate")
    for _, r in peaks.iterrows():
        rows.append(
            {
                "case_id": r["case_id"],
                "quantity": f"peak {r['axis']} ({r['unit']})",
                **{k: r[k] for k in peaks.columns if k not in skip},
                "value": r["peak"],
            }
        )
    return pd.DataFrame(rows).drop(columns="peak")


def coverage_table(
    cases: list[dict],
    bands_of_cases: list[pd.DataFrame],
    truths: list[pd.DataFrame],
    conventions: dict,
    window_s: tuple[float, float],
    target: float,
) -> pd.DataFrame:
    """The coverage rows (:func:`coverage_rows`) of every truth case (``cases``: the sheet's
    ``case_id``, ``injured_side``, ``body_mass_kg``, ``height_m``; with its uncertainty.parquet
    table and its truth), the truth's moments published as the case's (``conventions``) and
    timed from the truth's IC; an empty table (``case_id`` alone) without truth cases."""
    tag = cv.moment_tag(conventions["moment_convention"])
    rows = []
    for case, band, truth in zip(cases, bands_of_cases, truths, strict=True):
        side = case["injured_side"]
        published = published_truth(
            truth, side, conventions, case["body_mass_kg"], case["height_m"]
        )
        ic = truth_ic_time_s(truth, side)
        rows += coverage_rows(case["case_id"], band, published, ic, side, tag,
                              window_s=tuple(window_s), target=target)  # fmt: skip
    return pd.DataFrame(rows) if rows else pd.DataFrame({"case_id": []})


def coverage_markdown(coverage: pd.DataFrame, caption: str, target: float) -> str:
    """uncertainty_coverage.md: the caption, the table and what it says
    (:func:`coverage_note`)."""
    rows = coverage.to_dict("records") if len(coverage) else []
    md = coverage.to_markdown(index=False, floatfmt=".3g") if rows else ""
    return f"{caption}\n\n{md}\n\n{coverage_note(rows, target)}\n"
