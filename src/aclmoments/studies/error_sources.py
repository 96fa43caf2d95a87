"""Where the accuracy error of a ground-truth case comes from: a swap analysis.

The moments of a case are wrong for several reasons at once: the estimated force, the estimated
centre of pressure (COP) and free moment, the pose error of the kinematics, and the analysis
body (de Leva's tables), which differs from the truth body. Each *variant* here changes one
input from estimated to true and recomputes the inverse dynamics with the pipeline's own code;
the change of the error between variants is the share of that input.

Variants (:data:`VARIANTS`):

* ``estimate``: the case's own loads (grf.parquet) and kinematics (kinematics.parquet),
  recomputed here so that every variant goes through identical code;
* ``true_loads``: the truth's per-foot loads resampled onto the analysis grid, estimated
  kinematics;
* ``true_cop``: the estimated force with the truth's COP and free moment where the truth's foot
  is loaded (vertical force above :data:`LOADED_FZ_BW` body weights, where the truth defines its
  COP); the estimate elsewhere;
* ``true_force``: the truth's force with the estimated COP and free moment; where the estimate
  has no contact of that foot (so no COP) but the truth has force, the estimated COP of the
  nearest sample in contact is held (the truth's COP if the estimate never touches with it),
  with no free moment;
* ``exact_kinematics_true_loads``: the truth's coordinates, velocities and accelerations
  (resampled onto the analysis grid) through the analysis body with the truth's loads: the
  error floor that the body parameters alone leave;
* ``exact_kinematics_estimated_loads``: the truth's coordinates through the analysis body with
  the loads the project's estimator (:func:`aclmoments.estimation.grf.compute_grf`) finds from
  them: the
  estimator's error without pose noise.

The loads of the variants with the case's kinematics go through the pipeline's bandwidth step
(:func:`aclmoments.physics.loads.matched_load_table` at
:func:`aclmoments.physics.loads.load_bandwidth` of the
case's kinematics) before :func:`aclmoments.physics.inverse_dynamics.joint_moments_table`, as in the
dynamics rule: loads and kinematics of one bandwidth (Kristianslund et al. 2012). The
exact-kinematics variants keep the truth's full bandwidth in their coordinates, so their loads
are not filtered either (:data:`EXACT_BANDWIDTH`): filtered loads against unfiltered
coordinates would add the mismatch artefact that the bandwidth step exists to prevent (on the
lab validation draws it was about two thirds of what the floor showed before, knee / ankle
1.14 / 1.04 against 0.51 / 0.55 % BW x height without it; the truth body itself, with exact
kinematics and true loads, gives zero).

Scoring is :func:`aclmoments.studies.validation.draw_metrics` of the variant's loads (as given,
before
the bandwidth step, as grf.parquet is scored) and moments against the truth, with the knee and
ankle moment RMS errors pooled over the three axes (:func:`aclmoments.studies.validation.
pooled_moment_rms`, % BW x height, against the raw and the low-passed truth).

Each row also holds what the rate of angular momentum of the variant's kinematics (through the
analysis body) can tell the COP (:func:`angular_momentum_rate_metrics`): its error where the
truth is in flight and its RMS over the truth's stance.

Truth loads are resampled as wrenches: each foot's force and its moment about the world origin
(``{side}_plate_moment_{x,y,z}_Nm``) are interpolated linearly and turned back into a COP on the
ground and a free moment wherever the vertical force is positive
(:func:`aclmoments.groundtruth.plate.truth_foot_loads`), so the wrench is kept even where the
truth's own COP column is empty (below 0.05 BW).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..estimation.grf import GrfSettings
from ..formats.pose import coordinate_columns
from ..groundtruth.plate import truth_foot_loads
from ..physics.com import state_arrays
from ..physics.loads import (
    SIDES,
    FootLoads,
    grf_columns,
    load_bandwidth,
    matched_load_table,
    with_totals,
)
from ..pipeline.body import Body, com_and_sole
from ..pipeline.dynamics import hinge_moments
from ..pipeline.loads import estimate_grf
from ..pipeline.tables import StageTable
from .validation import G_M_S2, analysis_cutoff_hz, draw_metrics, pooled_moment_rms

log = logging.getLogger(__name__)

#: Variant -> what it swaps (caption text).
VARIANTS = {
    "estimate": "nothing: the case's estimated loads and kinematics",
    "true_loads": "all loads (force, COP, free moment) true; estimated kinematics",
    "true_cop": "COP and free moment true where the truth's foot is loaded; estimated force "
    "and kinematics",
    "true_force": "force true; estimated COP, free moment and kinematics",
    "exact_kinematics_true_loads": "exact coordinates through the analysis body, true loads, "
    "neither filtered (the body-parameter floor)",
    "exact_kinematics_estimated_loads": "exact coordinates through the analysis body, loads "
    "estimated from them by the project's estimator",
}
#: The load bandwidth of the exact-kinematics variants: none, as their coordinates have none.
EXACT_BANDWIDTH = {"method": "none", "reason": "exact kinematics: the coordinates are not filtered"}
#: The truth defines its COP above this vertical force (body weights): "loaded".
LOADED_FZ_BW = 0.05
#: Metrics of the Markdown table: column, header, scale.
SUMMARY = (
    ("peak_vertical_grf_error_percent", "peak Fz error (%)", 1.0),
    ("vertical_grf_rms_error_BW", "Fz RMS (% BW)", 100.0),
    ("cop_rms_error_mm", "COP RMS (mm)", 1.0),
    ("knee_rms_error_pct_BW_h", "knee RMS (% BW h)", 1.0),
    ("ankle_rms_error_pct_BW_h", "ankle RMS (% BW h)", 1.0),
    ("knee_rms_error_pct_BW_h_lowpass", "knee RMS, low-passed truth (% BW h)", 1.0),
    ("ankle_rms_error_pct_BW_h_lowpass", "ankle RMS, low-passed truth (% BW h)", 1.0),
)


@dataclass(frozen=True)
class Case:
    """What the analysis of one truth case needs besides its tables (sheet values)."""

    case_id: str
    injured_side: str
    body_mass_kg: float
    height_m: float
    ic_time_s: float | None = None
    contact_end_s: float | None = None
    frame_rate_hz: float | None = None

    @classmethod
    def from_fields(cls, fields: dict) -> Case:
        def opt(key):
            value = fields.get(key)
            return None if value is None else float(value)

        return cls(
            case_id=str(fields["case_id"]),
            injured_side=str(fields["injured_side"]),
            body_mass_kg=float(fields["body_mass_kg"]),
            height_m=float(fields["height_m"]),
            ic_time_s=opt("ic_time_s"),
            contact_end_s=opt("contact_end_s"),
            frame_rate_hz=opt("frame_rate_hz"),
        )


def load_columns(table: pd.DataFrame) -> pd.DataFrame:
    """``time_s``, the per-foot load columns and the totals of a grf.parquet-like table."""
    cols = ["time_s"] + [c for s in SIDES for c in grf_columns(s)]
    out = table[cols].copy()
    for s in SIDES:
        out[f"{s}_contact"] = out[f"{s}_contact"].astype(bool)
    return with_totals(out)


def truth_loads_on(truth: pd.DataFrame, time_s: np.ndarray) -> pd.DataFrame:
    """The truth's per-foot loads on ``time_s``: each foot's force and moment about the world
    origin interpolated linearly (zero outside the truth's span), then COP and free moment
    recomputed from that wrench wherever the vertical force is positive
    (:func:`aclmoments.groundtruth.plate.truth_foot_loads`)."""
    time_s = np.asarray(time_s, float)
    t = truth["time_s"].to_numpy(float)
    columns = [f"{s}_{q}_{a}_{u}" for s in SIDES for q, u in (("grf", "N"), ("plate_moment", "Nm"))
               for a in "xyz"]  # fmt: skip
    resampled = pd.DataFrame(
        {"time_s": time_s}
        | {c: np.interp(time_s, t, truth[c].to_numpy(float), 0.0, 0.0) for c in columns}
    )
    return with_totals(truth_foot_loads(resampled).to_table())


def truth_kinematics_on(truth: pd.DataFrame, time_s: np.ndarray) -> pd.DataFrame:
    """The truth's coordinates and their first and second derivatives on ``time_s`` (linear
    interpolation), with the columns of kinematics.parquet."""
    time_s = np.asarray(time_s, float)
    t = truth["time_s"].to_numpy(float)
    out = {"time_s": time_s}
    for col in coordinate_columns():
        for suffix in ("", "_s", "_s2"):
            out[col + suffix] = np.interp(time_s, t, truth[col + suffix].to_numpy(float))
    return pd.DataFrame(out)


def _held_cop(table: pd.DataFrame, side: str) -> tuple[np.ndarray, bool]:
    """The COP of ``side`` with every sample out of contact given the COP of the nearest
    sample in contact; and whether the foot is ever in contact."""
    cop = table[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy(float).copy()
    on = table[f"{side}_contact"].to_numpy(bool)
    if not on.any():
        return cop, False
    idx = np.flatnonzero(on)
    samples = np.arange(len(on))
    after = np.clip(np.searchsorted(idx, samples), 0, len(idx) - 1)
    before = np.clip(after - 1, 0, len(idx) - 1)
    closer_before = np.abs(idx[before] - samples) < np.abs(idx[after] - samples)
    use = np.where(closer_before, idx[before], idx[after])
    cop[~on] = cop[use[~on]]
    return cop, True


def swapped_loads(
    estimate: pd.DataFrame, truth: pd.DataFrame, variant: str, body_weight_N: float
) -> pd.DataFrame:
    """The load table of a load variant on the estimate's grid.

    ``estimate``: the case's load table (grf.parquet columns); ``truth``: the truth's loads on
    the same grid (:func:`truth_loads_on`). ``variant``: ``estimate``, ``true_loads``,
    ``true_cop`` or ``true_force`` (see the module docstring)."""
    est = load_columns(estimate)
    true = load_columns(truth)
    if len(est) != len(true) or not np.allclose(est["time_s"], true["time_s"], atol=1e-9):
        raise ValueError("the estimate and the truth's loads are not on the same grid")
    if variant == "estimate":
        return est
    if variant == "true_loads":
        return true
    out = est.copy()
    for s in SIDES:
        force = [f"{s}_grf_{a}_N" for a in "xyz"]
        cop = [f"{s}_cop_{a}_m" for a in "xyz"]
        free = f"{s}_free_moment_Nm"
        true_on = true[f"{s}_grf_z_N"].to_numpy(float) > LOADED_FZ_BW * body_weight_N
        if variant == "true_cop":
            out.loc[true_on, cop] = true.loc[true_on, cop].to_numpy()
            out.loc[true_on, free] = true.loc[true_on, free].to_numpy()
        elif variant == "true_force":
            est_on = est[f"{s}_contact"].to_numpy(bool)
            held, ever = _held_cop(est, s)
            need = true[f"{s}_contact"].to_numpy(bool) & ~est_on
            if ever:
                out.loc[need, cop] = held[need]
            else:
                out.loc[need, cop] = true.loc[need, cop].to_numpy()
            out.loc[need, free] = 0.0
            out[force] = true[force].to_numpy()
            out[f"{s}_contact"] = est_on | true[f"{s}_contact"].to_numpy(bool)
        else:
            raise ValueError(f"unknown load variant {variant!r}")
    return with_totals(out)


def inverse_dynamics(
    model,
    kinematics: pd.DataFrame,
    loads: pd.DataFrame,
    bandwidth: dict,
    body_weight_N: float,
    tolerance: float,
) -> pd.DataFrame:
    """The joint moments (newton_euler.parquet's ``{coordinate}_Nm`` and residuals) of
    ``kinematics`` with ``loads`` brought to ``bandwidth`` first, as the dynamics stage does
    (:func:`aclmoments.pipeline.dynamics.hinge_moments`). ``model``: (MuJoCo model, Pinocchio
    model, coordinate map) of :func:`aclmoments.physics.engines.load_model`."""
    applied = FootLoads.from_table(matched_load_table(loads, bandwidth, body_weight_N))
    return hinge_moments(Body.of_model(*model), kinematics, applied, tolerance)[0]


def estimated_loads(
    model, kinematics: pd.DataFrame, case: Case, settings: GrfSettings
) -> pd.DataFrame:
    """The loads the project's estimator finds from ``kinematics`` through ``model``: the
    COM pass and sole points of the COM stage and the estimate of the loads stage
    (:func:`aclmoments.pipeline.body.com_and_sole`, :func:`aclmoments.pipeline.loads.
    estimate_grf`), with the case's IC and contact end, fitting the COM of ``kinematics``
    itself (no raw pose frames)."""
    body = Body.of_model(*model)
    time_s = kinematics["time_s"].to_numpy(float)
    q, v, a = state_arrays(kinematics)
    com, sole = com_and_sole(body, time_s, q, v, a)
    grf, _ = estimate_grf(
        time_s,
        com,
        sole,
        body.mass_kg,
        case.injured_side,
        settings,
        ic_time_s=case.ic_time_s,
        contact_end_s=case.contact_end_s,
        raw_com=None,
        # The IC lead of the pipeline: one pose frame of the case, not one analysis sample.
        pose_frame_s=1.0 / case.frame_rate_hz if case.frame_rate_hz else None,
    )
    return grf


def score(
    loads: pd.DataFrame,
    moments: pd.DataFrame,
    truth: pd.DataFrame,
    case: Case,
    cutoff_hz: float | None,
) -> dict:
    """:func:`aclmoments.studies.validation.draw_metrics` with the pooled knee and ankle moment RMS
    errors (% BW x height, raw and low-passed truth)."""
    metrics = draw_metrics(
        loads,
        moments,
        truth,
        side=case.injured_side,
        mass_kg=case.body_mass_kg,
        height_m=case.height_m,
        cutoff_hz=cutoff_hz,
    )
    for joint in ("knee", "ankle"):
        for suffix in ("", "_lowpass"):
            metrics[f"{joint}_rms_error_pct_BW_h{suffix}"] = pooled_moment_rms(
                metrics, joint, "pct_BW_h", suffix
            )
    return metrics


def angular_momentum_rate_metrics(
    model, kinematics: pd.DataFrame, true_loads: pd.DataFrame, body_weight_N: float
) -> dict:
    """What the rate of angular momentum about the COM of ``kinematics`` through ``model``
    can tell the COP: ``flight_hdot_noise_Nm``, its horizontal components' robust SD where
    the truth is in flight (where the true rate is zero: the kinematics' error alone,
    :func:`aclmoments.estimation.cop.flight_hdot_noise`), and ``stance_hdot_rms_Nm``, their
    RMS where the truth's vertical force is above :data:`LOADED_FZ_BW` body weights (for exact
    kinematics, the signal an angular-momentum COP reads). ``true_loads``: the truth's loads on
    the kinematics' grid (:func:`truth_loads_on`). NaN where the truth has no such samples."""
    from ..estimation.cop import flight_hdot_noise

    body = Body.of_model(*model)
    time_s = kinematics["time_s"].to_numpy(float)
    com, _ = com_and_sole(body, time_s, *state_arrays(kinematics))
    hdot = com[[f"angular_momentum_rate_{a}_Nm" for a in "xyz"]].to_numpy(float)
    fz = sum(true_loads[f"{s}_grf_z_N"].to_numpy(float) for s in SIDES)
    flight = np.all([true_loads[f"{s}_grf_z_N"].to_numpy(float) <= 0.0 for s in SIDES], axis=0)
    stance = fz > LOADED_FZ_BW * body_weight_N
    noise = flight_hdot_noise(hdot, flight)
    return {
        "flight_hdot_noise_Nm": np.nan if noise is None else noise,
        "stance_hdot_rms_Nm": float(np.sqrt(np.mean(hdot[stance, :2] ** 2)))
        if stance.any()
        else np.nan,
    }


def case_variants(
    model,
    kinematics: pd.DataFrame,
    kinematics_meta: dict,
    grf: pd.DataFrame,
    truth: pd.DataFrame,
    case: Case,
    settings: GrfSettings,
    *,
    tolerance: float,
    variants=tuple(VARIANTS),
) -> tuple[list[dict], dict[str, pd.DataFrame]]:
    """Every variant of one case: one row of metrics per variant (with ``case_id``,
    ``variant`` and ``swapped``), and the variants' moment tables (``{coordinate}_Nm``)."""
    mj = model[0]
    weight = float(sum(mj.body_mass)) * G_M_S2
    bandwidth = load_bandwidth(kinematics_meta.get("smoothing_info") or {})
    cutoff = analysis_cutoff_hz(kinematics_meta)
    time_s = kinematics["time_s"].to_numpy(float)
    true_loads = truth_loads_on(truth, time_s)
    exact = None
    rows, moments, rates = [], {}, {}
    for variant in variants:
        band = bandwidth
        if variant.startswith("exact_kinematics"):
            exact = truth_kinematics_on(truth, time_s) if exact is None else exact
            kin, band = exact, EXACT_BANDWIDTH
            if variant == "exact_kinematics_true_loads":
                loads = true_loads
            elif variant == "exact_kinematics_estimated_loads":
                loads = load_columns(estimated_loads(model, exact, case, settings))
            else:
                raise ValueError(f"unknown variant {variant!r}")
        else:
            kin = kinematics
            loads = swapped_loads(grf, true_loads, variant, weight)
        table = inverse_dynamics(model, kin, loads, band, weight, tolerance)
        moments[variant] = table
        which = "exact" if kin is exact else "estimated"
        if which not in rates:
            rates[which] = angular_momentum_rate_metrics(model, kin, true_loads, weight)
        rows.append(
            {
                "case_id": case.case_id,
                "variant": variant,
                "swapped": VARIANTS[variant],
                "cutoff_hz": cutoff if cutoff is not None else np.nan,
                **score(loads, table, truth, case, cutoff),
                **rates[which],
            }
        )
    return rows, moments


def caption() -> str:
    """The caption of the error-source table."""
    swaps = "; ".join(f"{name}: {text}" for name, text in VARIANTS.items())
    return (
        "Error sources of the ground-truth cases: each variant replaces one input of the "
        "inverse dynamics by its true value and is scored against the truth like the "
        f"validation draws. Variants: {swaps}. The loads of the variants with the estimated "
        "kinematics get the kinematics' bandwidth before inverse dynamics, as in the "
        "pipeline; those with exact kinematics are not filtered, as their coordinates are "
        "not (loads and kinematics of one bandwidth). Columns: peak vertical GRF "
        "error (% of the true peak), vertical GRF RMS error over the truth's stance (% BW), "
        "horizontal COP RMS error where the truth's Fz > 0.1 BW (mm), knee and ankle moment "
        "RMS error over 0-150 ms after IC pooled over the three axes (% BW x height), "
        "against the raw truth and against the truth low-passed at the analysis cutoff. "
        "Load errors are those of the variant's loads before the bandwidth step."
    )


def variants_markdown(rows: pd.DataFrame, summary, text: str) -> str:
    """``text`` (a caption) and a Markdown table of the columns of ``summary`` ((column,
    header, scale) each), one row per case and variant of ``rows``."""
    header = ["case", "variant"] + [h for _, h, _ in summary]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for _, row in rows.iterrows():
        cells = [str(row["case_id"]), str(row["variant"])]
        for col, _, scale in summary:
            # Round-off (1e-14 of a swapped input) shows as 0.
            value = round(float(row[col]) * scale, 6) + 0.0
            cells.append(f"{value:.3g}" if np.isfinite(value) else "")
        lines.append("| " + " | ".join(cells) + " |")
    return text + "\n\n" + "\n".join(lines) + "\n"


def markdown(rows: pd.DataFrame) -> str:
    """The caption and a Markdown table of the main metrics, one row per case and variant."""
    return variants_markdown(rows, SUMMARY, caption())


def case_inputs(inputs, count: int):
    """The tables of :func:`error_sources_table` per case, read one case at a time from a
    rule's ``inputs`` (``model``, ``kinematics``, ``grf``, ``truth``, ``newton_euler``: one
    path per case, ``count`` cases)."""
    from ..formats import io
    from ..physics import engines

    for k in range(count):
        yield {
            "model": engines.load_model(inputs["model"][k]),
            "kinematics": io.read_table(inputs["kinematics"][k]),
            **{key: io.read_table(inputs[key][k])[0] for key in ("grf", "truth", "newton_euler")},
        }


def error_sources_table(
    cases: list[dict],
    grf_params: list[dict],
    per_case: Iterable[dict],
    *,
    tolerance: float,
) -> StageTable:
    """error_sources.parquet: the variants (:func:`case_variants`) of every truth case.

    ``cases``: each case's sheet fields (:meth:`Case.from_fields`, and ``cop_method``);
    ``grf_params``: each case's ``grf`` rule parameters; ``per_case``: each case's ``model``
    (:func:`aclmoments.physics.engines.load_model`), ``kinematics`` (table, metadata), ``grf``,
    ``truth`` and ``newton_euler`` tables. The metadata records, per case, the largest
    difference of the recomputed estimate from the pipeline's own inverse dynamics
    (newton_euler.parquet; zero when they are one chain)."""
    rows, reproduction = [], {}
    for fields, grf_config, tables in zip(cases, grf_params, per_case, strict=True):
        case = Case.from_fields(fields)
        kin, kin_meta = tables["kinematics"]
        settings = GrfSettings.from_config(grf_config, fields["cop_method"])
        case_rows, moments = case_variants(
            tables["model"], kin, kin_meta, tables["grf"], tables["truth"], case, settings,
            tolerance=tolerance,
        )  # fmt: skip
        rows += case_rows
        published = tables["newton_euler"]
        cols = [c for c in moments["estimate"] if c.endswith("_Nm") and c in published]
        diff = np.abs(moments["estimate"][cols].to_numpy() - published[cols].to_numpy())
        reproduction[case.case_id] = float(diff.max())
        log.info("case %s: %d variants; estimate vs newton_euler.parquet: max |diff| %.3g N m",
                 case.case_id, len(case_rows), reproduction[case.case_id])  # fmt: skip
    extra = {"caption": caption(), "estimate_vs_newton_euler_max_abs_Nm": reproduction}
    params = {"cases": cases, "grf": grf_params}
    return StageTable(pd.DataFrame(rows), "error_sources", "", params, extra, allow_nan=True)


#: Keys of a validation draw that group the error sources over draws.
DRAW_KEYS = ("design", "quality")


def error_sources_over_draws(table: pd.DataFrame, draws: list[dict]) -> pd.DataFrame:
    """Mean and SD over the validation draws of every metric of ``table`` (the per-draw rows of
    :func:`error_sources_table`), per design, input quality and variant: one row per group
    and metric (``n_draws``, ``mean``, ``sd``). ``draws``: each draw's ``case_id``, ``design``,
    ``quality`` and ``draw``."""
    from .validation import summarise_draws

    keys = pd.DataFrame(draws)[["case_id", *DRAW_KEYS, "draw"]]
    joined = table.merge(keys, on="case_id", how="left", validate="many_to_one")
    missing = joined["design"].isna()
    if missing.any():
        raise ValueError(f"error sources of cases that are no validation draw: "
                         f"{sorted(joined.loc[missing, 'case_id'].unique())}")  # fmt: skip
    metrics = [c for c in joined.select_dtypes("number").columns if c not in ("draw",)]
    return summarise_draws(joined[[*DRAW_KEYS, "variant", "draw", *metrics]],
                           keys=(*DRAW_KEYS, "variant"))  # fmt: skip


def markdown_over_draws(summary: pd.DataFrame) -> str:
    """A Markdown table of the mean over draws of the main metrics: one row per design,
    quality and variant (the number of draws in the caption)."""
    header = ["design", "quality", "variant"] + [h for _, h, _ in SUMMARY]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    means = summary.pivot_table(index=[*DRAW_KEYS, "variant"], columns="metric",
                                values="mean", sort=True)  # fmt: skip
    order = {v: k for k, v in enumerate(VARIANTS)}
    rows = sorted(means.index, key=lambda i: (i[0], i[1], order.get(i[2], len(order))))
    for index in rows:
        cells = list(index)
        for col, _, scale in SUMMARY:
            value = means.loc[index, col] if col in means.columns else np.nan
            value = round(float(value) * scale, 6) + 0.0
            cells.append(f"{value:.3g}" if np.isfinite(value) else "")
        lines.append("| " + " | ".join(cells) + " |")
    n = summary.groupby(list(DRAW_KEYS))["n_draws"].max()
    counts = ", ".join(f"{d} {q}: {int(k)}" for (d, q), k in n.items())
    text = (
        caption().replace("of the ground-truth cases", "of the validation draws, mean over the "
                          "draws of each design and input quality,", 1)
        + f" Draws: {counts}."
    )  # fmt: skip
    return text + "\n\n" + "\n".join(lines) + "\n"
