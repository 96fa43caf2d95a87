"""Calibrated error bands from the validation draws: the estimator's own error, measured.

The Monte-Carlo bands of :mod:`aclmoments.studies.uncertainty` perturb the inputs (pose error, body,
IC, COP, cutoff) and rerun the chain, so they show how far the moments move with the
inputs; they do not show the estimator's systematic error (a COP model, a smoothed impact),
which moves the median itself. The validation draws measure that error directly: every
draw of every design has a truth.

Residual curves
    For every validation draw, per knee and ankle axis of the injured leg: the published
    moment of the inverse dynamics minus the truth's, in % of body weight times height (so
    that one body's error transfers to another), on a common grid of time after the IC the
    estimator was given (:func:`residual_curves`), as the bands of a real case are timed.

Calibrated band
    For a case of input quality Q: the case's own moment minus each residual curve of the
    quality-Q draws (scaled by the case's body weight times height), and the percentiles of
    that set at every time, pooled over ``uncertainty.calibration_pool_s`` either side
    (:func:`calibrated_percentiles`): where the truth lies if the estimator errs on the case
    as it erred on the draws. For a truth case, the draws of
    its own design are left out (leave-one-design-out), so its coverage is measured on
    designs the calibration has not seen; a real case uses every design.

Widening for designs not seen
    The draws of one design err alike, so percentiles pooled over the designs hold the
    errors of those designs but not always of a new one. With ``calibration_widening:
    transfer`` the percentiles are spread about their median by the smallest factor (at
    least 1) with which every design of the calibration, held out in turn, has the band of
    the others hold ``coverage_target`` of its errors over ``coverage_window_s``
    (:func:`transfer_widening`); the check of :func:`leave_one_design_out_coverage` chooses
    it again without the design it scores (nested), so the coverage it reports is that of a
    design the whole calibration, widening included, has not seen.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..conventions import calibrated_column, moment_tag
from .accuracy import published_truth
from .comparison import leg_coordinates

log = logging.getLogger(__name__)

#: Grid of the residual curves: time after the given IC (s).
GRID_STEP_S = 0.005
#: The band that the widening is chosen for (percentiles of the errors).
BAND_PERCENTILES = (5.0, 95.0)
#: Largest widening :func:`transfer_widening` reports (a design no widening reaches).
MAX_WIDENING = 10.0


@dataclass(frozen=True)
class BandCalibration:
    """How the error curves make a case's calibrated band (config ``uncertainty``):
    ``pool_s`` (``calibration_pool_s``), ``widening`` (``calibration_widening``: a factor, or
    ``"transfer"``, see :func:`transfer_widening`), and the coverage that the widening is
    chosen for: ``window_s`` after IC (``coverage_window_s``) and ``target``
    (``coverage_target``)."""

    pool_s: float = 0.0
    widening: float | str = 1.0
    window_s: tuple[float, float] = (0.0, 0.15)
    target: float = 0.85

    @classmethod
    def from_config(cls, uncertainty: dict) -> BandCalibration:
        """From the ``uncertainty`` section of the workflow configuration."""
        widening = uncertainty.get("calibration_widening", 1.0)
        return cls(
            pool_s=float(uncertainty.get("calibration_pool_s", 0.0)),
            widening=widening if widening == "transfer" else float(widening),
            window_s=tuple(float(v) for v in uncertainty.get("coverage_window_s", (0.0, 0.15))),
            target=float(uncertainty.get("coverage_target", 0.85)),
        )


def residual_curves(
    moments: pd.DataFrame,
    truth: pd.DataFrame,
    ic_s: float,
    side: str,
    tag: str,
    window_s: tuple[float, float],
) -> pd.DataFrame:
    """Long table (axis, time_from_ic_s, residual_pct_BWh) of one draw.

    ``moments``: the draw's newton_euler.parquet (``time_s`` and ``{coord}_{tag}_pct_BWh``);
    ``truth``: the truth's published moments on its own ``time_s`` with the same columns.
    Both are interpolated on :data:`GRID_STEP_S` steps of ``window_s`` after ``ic_s``, the
    IC the estimator was given (only where both cover the time)."""
    grid = np.arange(window_s[0], window_s[1] + 1e-9, GRID_STEP_S)
    times = ic_s + grid
    t_est = moments["time_s"].to_numpy(float)
    t_true = truth["time_s"].to_numpy(float)
    inside = (times >= max(t_est[0], t_true[0]) - 1e-9) & (
        times <= min(t_est[-1], t_true[-1]) + 1e-9
    )
    rows = []
    for coord in leg_coordinates(side):
        col = f"{coord}_{tag}_pct_BWh"
        est = np.interp(times[inside], t_est, moments[col].to_numpy(float))
        true = np.interp(times[inside], t_true, truth[col].to_numpy(float))
        rows.append(
            pd.DataFrame(
                {
                    "axis": coord.removeprefix(f"{side}_"),
                    "time_from_ic_s": np.round(grid[inside], 6),
                    "residual_pct_BWh": est - true,
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def calibrated_percentiles(
    time_from_ic_s: np.ndarray,
    values_Nm: np.ndarray,
    residuals: pd.DataFrame,
    axis: str,
    bw_height_Nm: float,
    percentiles,
    pool_s: float = 0.0,
    widening: float = 1.0,
) -> np.ndarray | None:
    """Percentiles (P, T) of the case's moment ``values_Nm`` (T,) minus the residual curves
    (estimate minus truth) of ``axis`` in ``residuals`` (columns draw_id, axis,
    time_from_ic_s, residual_pct_BWh), scaled by ``bw_height_Nm / 100``: where the truth may
    lie, given the errors the estimator made on the validation draws.

    At each grid time the residual percentiles pool every curve's values within ``pool_s``
    of it (0: that time only), then are interpolated to ``time_from_ic_s``. Pooling over a
    few tens of milliseconds matters: the curves of one design are alike, so at one instant
    the draws show the spread of only a few error shapes, while another design's error runs
    a little earlier or later. ``widening`` spreads the error percentiles about their median
    by that factor (:func:`transfer_widening`). Outside the residuals' time span the
    percentiles are NaN. None without residual curves of the axis."""
    sub = residuals[residuals["axis"] == axis]
    if sub.empty:
        return None
    grid, wide = _wide(sub)
    # The truth is the estimate minus its error: its p-th percentile is the estimate minus
    # the error's (100 - p)-th.
    levels = [100.0 - p for p in percentiles]
    on_grid = pooled_error_percentiles(grid, wide, [*levels, 50.0], pool_s)
    median, on_grid = on_grid[-1], on_grid[:-1]
    on_grid = median + widening * (on_grid - median)
    t = np.asarray(time_from_ic_s, float)
    out = np.full((len(percentiles), len(t)), np.nan)
    ok = np.isfinite(on_grid[0])
    if ok.sum() < 2:
        return out
    inside = (t >= grid[ok][0] - 1e-9) & (t <= grid[ok][-1] + 1e-9)
    scale = bw_height_Nm / 100.0
    for i in range(len(percentiles)):
        error = np.interp(t[inside], grid[ok], on_grid[i, ok])
        out[i, inside] = np.asarray(values_Nm, float)[inside] - error * scale
    return out


def _wide(sub: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """The residual curves of one axis as (grid (G,), curves (D, G)), NaN where missing."""
    grid = np.sort(sub["time_from_ic_s"].unique())
    wide = sub.pivot_table(
        index="draw_id", columns="time_from_ic_s", values="residual_pct_BWh", aggfunc="first"
    ).reindex(columns=grid)
    return grid, wide.to_numpy(float)


def pooled_error_percentiles(grid, curves, percentiles, pool_s: float) -> np.ndarray:
    """Percentiles (P, G) of the error ``curves`` (D, G) at each ``grid`` time (sorted),
    pooling every curve's values within ``pool_s`` of it; NaN where fewer than two values are
    known. NumPy's default (linear) percentile of each pool, all pools in one sort: the pool
    of a grid time is a contiguous range of grid columns."""
    grid = np.asarray(grid, float)
    curves = np.asarray(curves, float)
    g = len(grid)
    first = np.searchsorted(grid, grid - pool_s - 1e-9, side="left")
    stop = np.searchsorted(grid, grid + pool_s + 1e-9, side="right")
    width = int(np.max(stop - first)) if g else 0
    # Each pool's columns (G, width), padded with a column of NaN past its end.
    cols = first[:, None] + np.arange(width)[None, :]
    padded = np.concatenate([curves, np.full((len(curves), 1), np.nan)], axis=1)
    pools = padded[:, np.where(cols < stop[:, None], cols, g)]  # (D, G, width)
    values = np.sort(np.moveaxis(pools, 0, 1).reshape(g, -1), axis=1)  # NaN sort last
    known = np.isfinite(values).sum(axis=1)
    out = np.full((len(percentiles), g), np.nan)
    rows = np.flatnonzero(known >= 2)
    if rows.size == 0:
        return out
    for k, q in enumerate(percentiles):
        position = (known[rows] - 1) * (float(q) / 100.0)
        low = np.floor(position).astype(int)
        high = np.minimum(low + 1, known[rows] - 1)
        frac = position - low
        a, b = values[rows, low], values[rows, high]
        # NumPy's linear interpolation (its _lerp): exact at both ends of the step.
        out[k, rows] = np.where(frac >= 0.5, b - (b - a) * (1.0 - frac), a + (b - a) * frac)
    return out


def _wide_designs(sub: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_wide` with each curve's design: (grid (G,), curves (D, G), designs (D,))."""
    grid, wide = _wide(sub)
    draw_ids = np.sort(sub["draw_id"].unique())
    design_of = sub.drop_duplicates("draw_id").set_index("draw_id")["design"]
    return grid, wide, design_of.reindex(draw_ids).to_numpy()


def _held_out_band(grid, curves, held_out, window_s, pool_s, band):
    """The errors (D, W) of the curves ``held_out`` (boolean, D) at the grid times in
    ``window_s``, and the band of the other curves' pooled percentiles there: lower, median,
    upper (W,) each, NaN where unknown."""
    lo, med, hi = pooled_error_percentiles(
        grid, curves[~held_out], [band[0], 50.0, band[1]], pool_s
    )
    inside = (grid >= window_s[0] - 1e-9) & (grid <= window_s[1] + 1e-9)
    return curves[held_out][:, inside], lo[inside], med[inside], hi[inside]


def _coverage(errors, lo, med, hi, widening: float) -> np.ndarray:
    """Per curve, the fraction of its known samples inside the band widened about its median
    by ``widening``."""
    known = np.isfinite(errors) & np.isfinite(lo) & np.isfinite(hi)
    inside = (errors >= med - widening * (med - lo)) & (errors <= med + widening * (hi - med))
    return (inside & known).sum(axis=1) / np.maximum(known.sum(axis=1), 1)


def needed_widening(errors, lo, med, hi, target: float) -> float:
    """The smallest factor by which the band (``lo``, ``med``, ``hi``, each (W,)) must be
    spread about its median so that the curves ``errors`` (D, W) have a mean coverage of
    ``target`` (the fraction of each curve's known samples inside, averaged over the curves);
    :data:`MAX_WIDENING` where none up to it does."""
    known = np.isfinite(errors) & np.isfinite(lo) & np.isfinite(hi)
    with np.errstate(divide="ignore", invalid="ignore"):
        half = np.where(errors < med, med - lo, hi - med)
        need = np.where(errors == med, 0.0, np.abs(errors - med) / half)
    counts = known.sum(axis=1, keepdims=True)
    weight = np.where(known, 1.0 / np.maximum(counts, 1), 0.0) / max(int((counts > 0).sum()), 1)
    order = np.argsort(np.where(known, need, np.inf), axis=None)
    reached = np.cumsum(weight.ravel()[order]) >= target - 1e-12
    if not reached.any():
        return MAX_WIDENING
    return float(min(need.ravel()[order][np.argmax(reached)], MAX_WIDENING))


def transfer_widening(
    residuals: pd.DataFrame,
    window_s: tuple[float, float],
    pool_s: float,
    target: float,
    band=BAND_PERCENTILES,
) -> tuple[float, dict[str, float]]:
    """The widening of the calibrated band of one input quality and axis (``residuals``: its
    error curves, several designs) that transfers to a design it has not seen: each design
    held out in turn, the factor that spreads the others' band to a mean coverage of
    ``target`` of its errors over ``window_s`` (:func:`needed_widening`);
    the largest of these, at least 1 (the band is never narrowed), and each design's. 1 with
    fewer than two designs (nothing to transfer between)."""
    return _transfer_widening(*_wide_designs(residuals), window_s, pool_s, target, band)


def _transfer_widening(grid, curves, designs, window_s, pool_s, target, band):
    """:func:`transfer_widening` of the curves (D, G) on ``grid`` of the ``designs`` (D,)."""
    per_design = {}
    if len(set(designs)) < 2:
        return 1.0, per_design
    for design in sorted(set(designs)):
        held = designs == design
        errors, lo, med, hi = _held_out_band(grid, curves, held, window_s, pool_s, band)
        per_design[str(design)] = needed_widening(errors, lo, med, hi, target)
    return max(1.0, *per_design.values()), per_design


def leave_one_design_out_coverage(
    residuals: pd.DataFrame,
    window_s: tuple[float, float],
    pool_s: float,
    target: float,
    band=BAND_PERCENTILES,
    widening: float | str = 1.0,
) -> pd.DataFrame:
    """How well the calibrated band transfers to a design it has not seen, on every
    validation draw: per input quality, axis and design, the band of the other designs'
    error curves (:func:`pooled_error_percentiles`) against each draw of the design. A draw's
    coverage is the fraction of its grid times in ``window_s`` (after IC) whose error lies
    inside the band, which is where its truth lies inside its calibrated band; the table has
    the draws' mean coverage and the fraction of draws whose coverage reaches ``target``.

    ``widening``: a factor, or ``"transfer"``: the band is widened as a case's would be
    (:func:`transfer_widening`), chosen on the other designs alone; ``unwidened_coverage``
    is the mean coverage of the band as the percentiles give it."""
    rows = []
    for (quality, axis), sub in residuals.groupby(["quality", "axis"], sort=True):
        grid, curves, designs = _wide_designs(sub)
        for design in sorted(set(designs)):
            held = designs == design
            if held.all():
                continue
            if widening == "transfer":
                factor, _ = _transfer_widening(
                    grid, curves[~held], designs[~held], window_s, pool_s, target, band
                )
            else:
                factor = float(widening)
            errors, lo, med, hi = _held_out_band(grid, curves, held, window_s, pool_s, band)
            per_draw = _coverage(errors, lo, med, hi, factor)
            rows.append(
                {
                    "quality": quality,
                    "axis": axis,
                    "design": design,
                    "draws": int(held.sum()),
                    "training_draws": int((~held).sum()),
                    "widening": factor,
                    "mean_coverage": float(per_draw.mean()),
                    "min_coverage": float(per_draw.min()),
                    "draws_at_target_fraction": float(np.mean(per_draw >= target - 1e-12)),
                    "unwidened_coverage": float(_coverage(errors, lo, med, hi, 1.0).mean()),
                    "band_width_pct_BWh": float(np.nanmean(factor * (hi - lo))),
                }
            )
    return pd.DataFrame(rows)


def calibration_subset(
    residuals: pd.DataFrame, quality: str, leave_out_design: str | None
) -> pd.DataFrame:
    """The residual curves of one input quality, without those of ``leave_out_design``."""
    keep = residuals["quality"] == quality
    if leave_out_design is not None:
        keep &= residuals["design"] != leave_out_design
    return residuals[keep]


def add_calibrated_bands(
    band: pd.DataFrame,
    residuals: pd.DataFrame,
    side: str,
    tag: str,
    bw_height_Nm: float,
    percentiles,
    settings: BandCalibration = BandCalibration(),
) -> tuple[pd.DataFrame, dict]:
    """``band`` (uncertainty.parquet: ``time_from_ic_s`` and the deterministic chain's
    ``{coord}_{tag}_Nm``) with the calibrated percentiles of the injured leg's knee and ankle
    moments (:func:`calibrated_column`), and what they were made of: the draws and the
    widening per axis (``settings.widening``, or chosen by :func:`transfer_widening`)."""
    out = band.copy()
    t = out["time_from_ic_s"].to_numpy(float)
    draws, widening = {}, {}
    for coord in leg_coordinates(side):
        col = f"{coord}_{tag}_Nm"
        axis = coord.removeprefix(f"{side}_")
        sub = residuals[residuals["axis"] == axis]
        if sub.empty:
            continue
        factor = settings.widening
        if factor == "transfer":
            factor, _ = transfer_widening(sub, settings.window_s, settings.pool_s, settings.target)
        pct = calibrated_percentiles(
            t, out[col].to_numpy(float), sub, axis, bw_height_Nm, percentiles, settings.pool_s,
            factor,
        )  # fmt: skip
        draws[axis] = int(sub["draw_id"].nunique())
        widening[axis] = round(float(factor), 4)
        for i, p in enumerate(percentiles):
            out[calibrated_column(col, p)] = pct[i]
    return out, {
        "calibration_draws": draws,
        "calibration_pool_s": float(settings.pool_s),
        "calibration_widening": widening,
        "calibration_widening_rule": str(settings.widening),
    }


# --------------------------------------------------------------------------------------------
# The error curves of the validation draws (rule estimator_residuals) and their check (rule
# calibration_check)
# --------------------------------------------------------------------------------------------


def estimator_residuals(
    draws: list[dict],
    moments: Iterable[pd.DataFrame],
    truths: Iterable[pd.DataFrame],
    conventions: dict,
    window_s: tuple[float, float],
) -> pd.DataFrame:
    """The error curves (:func:`residual_curves`) of every validation draw, one long table
    with the draw's ``draw_id``, ``design``, ``quality`` and ``draw``.

    ``draws``: per draw its ``case_id``, ``design``, ``quality``, ``draw``, ``injured_side``,
    ``body_mass_kg``, ``height_m`` and ``ic_time_s`` (the IC the estimator was given, from
    which the curves are timed, as the bands of a real case are); ``moments``: each draw's
    newton_euler.parquet table; ``truths``: each draw's truth table. A truth table that draws
    share (the same object) is published once (``conventions``), with the mass and height of
    its first draw."""
    tag = moment_tag(conventions["moment_convention"])
    published: dict[tuple[int, str], pd.DataFrame] = {}
    curves = []
    for draw, table, truth in zip(draws, moments, truths, strict=True):
        side = draw["injured_side"]
        key = (id(truth), side)
        if key not in published:
            published[key] = published_truth(
                truth, side, conventions, draw["body_mass_kg"], draw["height_m"]
            )
        curve = residual_curves(
            table, published[key], float(draw["ic_time_s"]), side, tag, tuple(window_s)
        )
        for k in ("case_id", "design", "quality", "draw"):
            curve[k] = draw[k]
        curves.append(curve)
    return pd.concat(curves, ignore_index=True).rename(columns={"case_id": "draw_id"})


def residuals_caption(conventions: dict) -> str:
    """The caption of estimator_residuals (its metadata and Markdown)."""
    return (
        "Error curves of the estimator: every validation draw's published knee and ankle moment "
        f"({conventions['moment_convention']}, inverse dynamics) minus the truth's, in % of body "
        "weight times height, on 5 ms steps of time after the given IC "
        "(aclmoments.studies.calibration). Copied to uncertainty.calibration_file, they give the "
        "calibrated bands."
    )


def residuals_markdown(table: pd.DataFrame, caption: str) -> str:
    """estimator_residuals.md: the caption and the mean, SD, 5th and 95th percentile of the
    residuals per quality, axis and window after IC (before IC, 0-100, 100-150 ms, later)."""
    summary = (
        table.assign(window=pd.cut(table["time_from_ic_s"], [-1, 0, 0.1, 0.15, 10]))
        .groupby(["quality", "axis", "window"], observed=True)["residual_pct_BWh"]
        .agg(mean="mean", sd="std", p05=lambda s: s.quantile(0.05), p95=lambda s: s.quantile(0.95))
        .reset_index()
    )
    log.info("%d draws, %d residual samples", table["draw_id"].nunique(), len(table))
    return f"{caption}\n\n{summary.to_markdown(index=False, floatfmt='.3g')}\n"


def calibration_check(
    residuals: pd.DataFrame,
    source: str,
    coverage_window_s: tuple[float, float],
    pool_s: float,
    target: float,
    widening: float | str = 1.0,
) -> tuple[pd.DataFrame, str, str]:
    """The leave-one-design-out check (:func:`leave_one_design_out_coverage`) of the error
    curves ``residuals`` (read from ``source``, named in the caption): the table, its caption
    and its Markdown (caption, table, how many triples reach ``target``, those below)."""
    table = leave_one_design_out_coverage(
        residuals, tuple(coverage_window_s), pool_s, target, widening=widening
    )
    w0, w1 = (1000 * t for t in coverage_window_s)
    caption = (
        "Leave-one-design-out check of the calibrated bands (aclmoments.studies.calibration) "
        "on every "
        f"validation draw of {source}: per input quality, knee or ankle axis and "
        "design, the 90 % band made of the other designs' error curves (percentiles pooled over "
        f"+-{1000 * pool_s:g} ms, uncertainty.calibration_pool_s) against each draw of the "
        f"design; a draw's coverage is the fraction of its samples {w0:g}-{w1:g} ms after IC "
        "whose error lies inside the band. "
        + (
            "The band is widened about its median as a case's is (uncertainty."
            "calibration_widening: transfer): by the smallest factor, at least 1, with which "
            "every other design, held out in turn, reaches the target; chosen without the "
            "design scored. "
            if widening == "transfer"
            else f"The band is widened about its median by {float(widening):g}. "
        )
        + "Columns: the widening, the draws' mean and lowest coverage, the "
        f"fraction of draws with coverage >= {target:g}, the mean coverage of the band not "
        "widened, the mean band width (% body weight x height)."
    )
    meets = table["mean_coverage"] >= target
    unwidened = table["unwidened_coverage"] >= target
    summary = (
        f"**{int(meets.sum())} of {len(table)}** quality-axis-design triples reach a mean "
        f"coverage of {target:g} (median {table['mean_coverage'].median():.0%}; "
        f"mean band width {table['band_width_pct_BWh'].mean():.2f} % BW x h); not widened, "
        f"{int(unwidened.sum())} (median {table['unwidened_coverage'].median():.0%})."
    )
    log.info("calibration check: %s", summary)
    short = table[~meets].sort_values("mean_coverage")
    lines = [
        f"- {r.quality} {r.axis}, {r.design}: {r.mean_coverage:.0%}" for r in short.itertuples()
    ]
    md = table.to_markdown(index=False, floatfmt=".3g")
    below = "\n".join(["**Below the target:**", *lines]) if lines else "Every triple meets it."
    return table, caption, f"{caption}\n\n{md}\n\n{summary}\n\n{below}\n"
