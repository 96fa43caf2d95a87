"""Accuracy of one estimate against its ground truth, and its summary over many draws.

A draw is one pose file made from a truth with its own seed (pose error, skeleton, frame
timing). :func:`draw_metrics` scores the estimated GRF, COP and knee and ankle moments of one
draw against the truth; :func:`summarise_draws` gives, per truth design, input quality and
metric, the mean (bias) and standard deviation (spread) over the draws.

Metrics (all over the truth's stance for the forces, over 0-150 ms after the truth's initial
contact for the moments):

* ``peak_vertical_grf_error_percent``: (estimated - true) peak vertical GRF, % of the truth's;
* ``vertical_grf_rms_error_BW``: RMS error of the vertical GRF over the truth's stance, in body
  weights (x 100 gives % BW);
* ``cop_rms_error_mm``: horizontal COP error where the truth's vertical force exceeds 0.1 BW
  and the estimate has a COP;
* ``stance_start_error_ms``, ``stance_end_error_ms``: (estimated - true) start and end of the
  injured foot's stance (the estimate's contact interval that overlaps the truth's most);
  ``stance_start_within_20ms``, ``stance_end_within_20ms``: 1 where that error is at most
  :data:`STANCE_TOLERANCE_MS`, else 0 (also 0 where no estimated contact overlaps the truth's),
  so that their mean over draws is the fraction of draws within it;
* per knee and ankle axis: ``{axis}_rms_error_{Nm,Nm_kg,pct_BW_h}`` and
  ``{axis}_peak_error_{Nm,Nm_kg,pct_BW_h}`` (signed, at the largest-magnitude sample of each
  curve) and ``{axis}_peak_timing_error_ms``; ``% BW x height`` is the moment divided by body
  weight times height, x 100 (the normalisation OpenCap reports);
* per axis, what an error means against the moment itself: ``{axis}_truth_rms_{unit}`` (the
  truth's own RMS over the window), ``{axis}_rms_error_to_truth_rms`` (the RMS error over it:
  below 1 the estimate resolves the moment at all, the estimator's target for the knee
  abduction moment at lab quality is 0.5) and ``{axis}_peak_sign_right`` (1 where the
  estimate's largest-magnitude sample has the truth's sign, else 0; its mean over draws is
  the fraction of draws whose peak has the right sign).

Each moment metric exists twice: against the raw truth, and (suffix ``_lowpass``) against the
truth low-passed with the analysis's own zero-lag Butterworth at the case's cutoff, which is
what the input's bandwidth can show at best. Moments are compared in the sign convention of the
inputs given (the caller passes both in the same convention).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..conventions import G_M_S2
from ..estimation.smoothing import butterworth_zero_lag
from ..physics.loads import intervals
from .comparison import leg_coordinates, peak, rms_and_correlation

MOMENT_WINDOW_S = (0.0, 0.15)
#: The stance timing tolerance of the estimator's target (ms): start and end within it.
STANCE_TOLERANCE_MS = 20.0
COP_MIN_FZ_BW = 0.1


def truth_stance(truth: pd.DataFrame, side: str) -> tuple[float, float]:
    """Start and end (s) of the truth's contact of the injured foot."""
    contact = truth[f"{side}_contact"].to_numpy(bool)
    if not contact.any():
        raise ValueError(f"the truth has no contact of the {side} foot")
    t = truth["time_s"].to_numpy()
    idx = np.flatnonzero(contact)
    return float(t[idx[0]]), float(t[idx[-1]])


def grf_metrics(grf: pd.DataFrame, truth: pd.DataFrame, side: str, mass_kg: float) -> dict:
    """Peak vertical GRF error (%), vertical GRF RMS error (BW) and COP RMS error (mm)."""
    bw = mass_kg * G_M_S2
    start, end = truth_stance(truth, side)
    t_truth = truth["time_s"].to_numpy()
    stance = (t_truth >= start - 1e-9) & (t_truth <= end + 1e-9)
    fz_truth = truth[f"{side}_grf_z_N"].to_numpy()
    t_est = grf["time_s"].to_numpy()
    fz_est = np.interp(t_truth, t_est, grf[f"{side}_grf_z_N"].to_numpy())
    peak_truth = float(fz_truth[stance].max())
    window = (t_est >= start - 0.02) & (t_est <= end + 0.02)
    peak_est = float(grf[f"{side}_grf_z_N"].to_numpy()[window].max())
    loaded = stance & (fz_truth > COP_MIN_FZ_BW * bw)
    cop_truth = truth[[f"{side}_cop_{a}_m" for a in "xy"]].to_numpy()[loaded]
    cop_est = np.stack(
        [np.interp(t_truth[loaded], t_est, grf[f"{side}_cop_{a}_m"].to_numpy()) for a in "xy"],
        axis=1,
    )
    has = np.interp(t_truth[loaded], t_est, grf[f"{side}_contact"].to_numpy(float)) > 0.5
    err = np.linalg.norm(cop_est - cop_truth, axis=1)[has & np.isfinite(cop_truth).all(axis=1)]
    t_contact = t_est[grf[f"{side}_contact"].to_numpy(bool)]
    runs = intervals(grf[f"{side}_contact"].to_numpy(bool))
    overlap = [
        (min(t_est[b - 1], end) - max(t_est[a], start), a, b) for a, b in runs
    ]  # fmt: skip
    best = max(overlap) if overlap else None
    stance_errors = (
        (1000.0 * (t_est[best[1]] - start), 1000.0 * (t_est[best[2] - 1] - end))
        if best is not None and best[0] > 0 and t_contact.size
        else (np.nan, np.nan)
    )
    within = [
        float(abs(e) <= STANCE_TOLERANCE_MS) if np.isfinite(e) else 0.0 for e in stance_errors
    ]
    return {
        "stance_start_error_ms": stance_errors[0],
        "stance_end_error_ms": stance_errors[1],
        "stance_start_within_20ms": within[0],
        "stance_end_within_20ms": within[1],
        "truth_peak_vertical_grf_N": peak_truth,
        "peak_vertical_grf_N": peak_est,
        "peak_vertical_grf_error_percent": 100.0 * (peak_est - peak_truth) / peak_truth,
        "vertical_grf_rms_error_BW": float(np.sqrt(np.mean((fz_est - fz_truth)[stance] ** 2))) / bw,
        "cop_rms_error_mm": 1000.0 * float(np.sqrt(np.mean(err**2))) if err.size else np.nan,
    }


def lowpass_truth(truth: pd.DataFrame, columns, cutoff_hz: float) -> pd.DataFrame:
    """The truth's ``columns`` low-passed with the analysis's zero-lag Butterworth."""
    t = truth["time_s"].to_numpy()
    rate = 1.0 / float(np.median(np.diff(t)))
    out = truth[["time_s"]].copy()
    for col in columns:
        out[col] = butterworth_zero_lag(truth[col].to_numpy(float), rate, cutoff_hz)
    return out


def moment_metrics(
    estimate: pd.DataFrame,
    truth: pd.DataFrame,
    side: str,
    mass_kg: float,
    height_m: float,
    cutoff_hz: float | None,
    *,
    column=lambda coord: f"{coord}_Nm",
) -> dict:
    """RMS and peak errors of the six knee and ankle moments over 0-150 ms after the truth's
    IC (see the module docstring). ``column(coord)`` names the moment column in both tables."""
    ic, _ = truth_stance(truth, side)
    coords = leg_coordinates(side)
    references = {"": truth}
    if cutoff_hz:
        references["_lowpass"] = lowpass_truth(truth, [column(c) for c in coords], cutoff_hz)
    t_e = estimate["time_s"].to_numpy() - ic
    scales = {"Nm": 1.0, "Nm_kg": 1.0 / mass_kg, "pct_BW_h": 100.0 / (mass_kg * G_M_S2 * height_m)}
    out = {}
    for suffix, ref in references.items():
        t_t = ref["time_s"].to_numpy() - ic
        for coord in coords:
            axis = coord.removeprefix(f"{side}_")
            e, t = estimate[column(coord)].to_numpy(), ref[column(coord)].to_numpy()
            rms, _ = rms_and_correlation(t_e, e, t_t, t, *MOMENT_WINDOW_S)
            own, _ = rms_and_correlation(t_e, np.zeros_like(e), t_t, t, *MOMENT_WINDOW_S)
            pe, te = peak(t_e, e, *MOMENT_WINDOW_S)
            pt, tt = peak(t_t, t, *MOMENT_WINDOW_S)
            for unit, scale in scales.items():
                out[f"{axis}_rms_error_{unit}{suffix}"] = rms * scale
                out[f"{axis}_peak_error_{unit}{suffix}"] = (pe - pt) * scale
                out[f"{axis}_truth_rms_{unit}{suffix}"] = own * scale
            out[f"{axis}_peak_timing_error_ms{suffix}"] = 1000.0 * (te - tt)
            out[f"{axis}_rms_error_to_truth_rms{suffix}"] = rms / own if own > 0 else np.nan
            out[f"{axis}_peak_sign_right{suffix}"] = (
                float(np.sign(pe) == np.sign(pt)) if np.isfinite(pe) and np.isfinite(pt) else np.nan
            )
    return out


def draw_metrics(
    grf: pd.DataFrame,
    moments: pd.DataFrame,
    truth: pd.DataFrame,
    *,
    side: str,
    mass_kg: float,
    height_m: float,
    cutoff_hz: float | None,
    column=lambda coord: f"{coord}_Nm",
) -> dict:
    """Every metric of one draw (GRF, COP and moments)."""
    return {
        **grf_metrics(grf, truth, side, mass_kg),
        **moment_metrics(moments, truth, side, mass_kg, height_m, cutoff_hz, column=column),
    }


def pooled_moment_rms(row: dict, joint: str, unit: str = "pct_BW_h", suffix: str = "") -> float:
    """RMS over the three axes of ``joint`` ('knee' or 'ankle') of the per-axis RMS errors."""
    values = [v for k, v in row.items() if k.startswith(f"{joint}_") and
              k.endswith(f"_rms_error_{unit}{suffix}")]  # fmt: skip
    return float(np.sqrt(np.mean(np.square(values)))) if values else float("nan")


def summarise_draws(draws: pd.DataFrame, keys=("design", "quality")) -> pd.DataFrame:
    """Mean and SD over draws of every numeric metric: one row per group and metric."""
    metrics = [c for c in draws.select_dtypes("number").columns if c not in ("draw", "seed")]
    rows = []
    for group, table in draws.groupby(list(keys), sort=True):
        for metric in metrics:
            values = table[metric].to_numpy(float)
            values = values[np.isfinite(values)]
            rows.append(
                {
                    **dict(zip(keys, group, strict=True)),
                    "metric": metric,
                    "n_draws": int(len(values)),
                    "mean": float(values.mean()) if values.size else np.nan,
                    "sd": float(values.std(ddof=1)) if values.size > 1 else np.nan,
                }
            )
    return pd.DataFrame(rows)


#: The moment estimates scored: source -> table key.
SOURCES = {"id": "newton_euler", "sim": "simulation"}


def analysis_cutoff_hz(kinematics_meta: dict) -> float | None:
    """The Butterworth cutoff a case's kinematics were smoothed at, as the kinematics stage
    recorded it (the case's own, the configured or Winter's choice); None for other filters."""
    info = kinematics_meta.get("smoothing_info") or {}
    if info.get("method") != "butterworth":
        return None
    return float(info["butterworth_cutoff_hz"])


def score_draws(draws: list[dict], tables: dict[str, list], cutoffs: list) -> pd.DataFrame:
    """One row per draw and moment source (``id``: inverse dynamics, ``sim``: simulation):
    the draw's fields and :func:`draw_metrics`, with the pooled knee and ankle RMS errors
    (% BW x height, raw and low-passed truth)."""
    rows = []
    for k, draw in enumerate(draws):
        truth = tables["truth"][k]
        for source, key in SOURCES.items():
            metrics = draw_metrics(
                tables["grf"][k],
                tables[key][k],
                truth,
                side=draw["injured_side"],
                mass_kg=float(draw["body_mass_kg"]),
                height_m=float(draw["height_m"]),
                cutoff_hz=cutoffs[k],
            )
            for joint in ("knee", "ankle"):
                for suffix in ("", "_lowpass"):
                    metrics[f"{joint}_rms_error_pct_BW_h{suffix}"] = pooled_moment_rms(
                        metrics, joint, "pct_BW_h", suffix
                    )
            rows.append({**draw, "source": source, "cutoff_hz": cutoffs[k], **metrics})
    return pd.DataFrame(rows)


#: Metrics shown in the Markdown summary (the full set is in the Parquet and CSV files).
SUMMARY_METRICS = (
    "stance_end_error_ms",
    "stance_end_within_20ms",
    "peak_vertical_grf_error_percent",
    "vertical_grf_rms_error_BW",
    "cop_rms_error_mm",
    "knee_rms_error_pct_BW_h",
    "ankle_rms_error_pct_BW_h",
    "knee_rms_error_pct_BW_h_lowpass",
    "ankle_rms_error_pct_BW_h_lowpass",
    "knee_valgus_rms_error_to_truth_rms",
    "knee_valgus_peak_sign_right",
)


def summary_markdown(summary: pd.DataFrame, metrics=SUMMARY_METRICS) -> str:
    """The summary as a Markdown table: one row per design, quality and source, mean +- SD
    of the main metrics (n draws)."""
    keys = [k for k in ("design", "quality", "source") if k in summary]
    lines = []
    header = keys + ["n"] + list(metrics)
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "---|" * len(header))
    for group, table in summary.groupby(keys, sort=True):
        values = table.set_index("metric")
        cells = list(group) + [str(int(values["n_draws"].max()))]
        for metric in metrics:
            if metric not in values.index:
                cells.append("")
                continue
            m, s = values.loc[metric, "mean"], values.loc[metric, "sd"]
            if metric.endswith(("_within_20ms", "_sign_right")):
                cells.append(f"{100.0 * m:.0f} %")
                continue
            scale = 100.0 if metric.startswith("vertical_grf_rms_error_BW") else 1.0
            cells.append(f"{m * scale:.3g} ± {s * scale:.2g}" if np.isfinite(s) else
                         f"{m * scale:.3g}")  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    caption = (
        "Accuracy over draws (mean ± SD): stance end error (ms, estimated - true) and the "
        "draws whose stance end is within 20 ms of the truth's (%), peak vertical "
        "GRF error (%), vertical GRF RMS error "
        "(% BW), COP RMS error (mm, where the truth's Fz > 0.1 BW), knee and ankle moment RMS "
        "error over 0-150 ms after IC pooled over the three axes (% BW x height), against the "
        "raw truth and against the truth low-passed at the analysis cutoff, and for the "
        "external knee abduction (valgus) moment its RMS error over the truth's own RMS in "
        "that window and the draws whose peak has the truth's sign (%). Sources: id = "
        "inverse dynamics, sim = tracking simulation. Made by the validation target."
    )
    return caption + "\n\n" + "\n".join(lines) + "\n"
