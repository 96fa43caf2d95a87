"""Where the load error of a case with a measured force comes from: the swap analysis of
:mod:`aclmoments.studies.error_sources` on real force plates.

A case with a force file has two load tables on the same kinematics: the plate's
(grf.parquet) and the Newton's-law estimate (grf_estimated.parquet). Each *variant* swaps one
part of the estimate for the plate's and recomputes the inverse dynamics with the pipeline's
own code (:func:`aclmoments.studies.error_sources.swapped_loads` and
:func:`aclmoments.studies.error_sources.inverse_dynamics`), both load tables at the kinematics'
bandwidth as the loads stage applies them (the plate's force filtered when it was read, the
estimate by :func:`aclmoments.physics.loads.matched_load_table`); the moments of every variant are
scored against those of the plate's loads through the same code, so the plate's own row is
zero by construction and a variant's error is what its estimated part alone costs.

Variants (:data:`VARIANTS`): ``estimate`` (nothing swapped), ``measured_cop`` (the plate's COP
and free moment where the plate loads the foot, the estimated force), ``measured_force`` (the
plate's force, the estimated COP and free moment).

The COM variants (:data:`COM_VARIANTS`) take the estimator's input apart instead of its output:
the project's estimator (:func:`aclmoments.pipeline.loads.estimate_grf`, the case's own
settings and the IC the pipeline's estimate used) run again on the analysis grid, on the pose's
COM (``pose_com``) or on the COM path that the plate's force drives (``plate_com``:
com.parquet's ``load_com_*``, from the state nearest the pose's COM), with the configured
roughness weight or with the weight chosen by generalised cross-validation (``_gcv``). Their
difference is what the pose's COM costs against what the estimator itself does with a COM
whose only error is the plate's: on ``bmc_running`` the configured weight costs about as much
from the plate's COM path as from the pose's, and cross-validation recovers the plate's force
from its own path, which it cannot from the pose's.

Scores (:func:`case_rows`): per knee and ankle axis of the injured leg the RMS difference of
the variant's moments from the plate-load moments over :data:`MOMENT_WINDOW_S` after the
plate's stance start (N m and % BW x height), pooled over each joint's three axes; the
vertical force's RMS difference over the plate's stance (% BW) and the horizontal COP's where
the variant's foot is in contact and the plate loads it above
:data:`aclmoments.studies.validation.COP_MIN_FZ_BW` body weights (mm), as ``grf_vs_measured``
scores it.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from ..conventions import G_M_S2
from ..estimation.measured import measured_stance
from ..physics.loads import load_bandwidth, matched_load_table
from ..pipeline.tables import StageTable
from .comparison import leg_coordinates, window_mask
from .error_sources import inverse_dynamics, load_columns, swapped_loads, variants_markdown
from .validation import COP_MIN_FZ_BW

log = logging.getLogger(__name__)

#: Variant -> (the swap of :func:`aclmoments.studies.error_sources.swapped_loads`, caption).
VARIANTS = {
    "estimate": ("estimate", "nothing: the Newton's-law estimate (grf_estimated.parquet)"),
    "measured_cop": (
        "true_cop",
        "the plate's COP and free moment where the plate loads the foot; the estimated force",
    ),
    "measured_force": ("true_force", "the plate's force; the estimated COP and free moment"),
}
#: COM variant -> (the COM it fits, the roughness weight, caption).
COM_VARIANTS = {
    "pose_com": ("pose", None, "the estimator run again on the pose's COM (analysis grid)"),
    "pose_com_gcv": (
        "pose",
        "gcv",
        "the same with the roughness weight chosen by generalised cross-validation",
    ),
    "plate_com": ("plate", None, "the estimator on the COM path the plate's force drives"),
    "plate_com_gcv": (
        "plate",
        "gcv",
        "the same with the roughness weight chosen by generalised cross-validation",
    ),
}
#: The moments are scored over this window after the plate's stance start (s): the window
#: of ACL injury and of the estimator's targets.
MOMENT_WINDOW_S = (0.0, 0.15)


def _rms(x: np.ndarray) -> float:
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean(x**2))) if x.size else float("nan")


def com_variant_loads(
    model,
    kinematics: pd.DataFrame,
    com: pd.DataFrame,
    case: dict,
    settings,
    ic_time_s: float | None,
) -> dict[str, pd.DataFrame]:
    """The loads of every COM variant (:data:`COM_VARIANTS`) of one case: the project's
    estimator on the pose's COM of ``kinematics`` through ``model``, or on the plate-driven
    COM path ``load_com_*`` of ``com`` (com.parquet; its own derivatives), on the analysis grid
    (no raw pose frames), with ``settings`` (:class:`aclmoments.estimation.grf.GrfSettings`)
    or their roughness weight chosen by generalised cross-validation, from ``ic_time_s``."""
    from dataclasses import replace

    from ..physics.com import state_arrays
    from ..pipeline.body import Body, com_and_sole
    from ..pipeline.loads import estimate_grf

    body = Body.of_model(*model)
    time_s = kinematics["time_s"].to_numpy(float)
    pose_com, sole = com_and_sole(body, time_s, *state_arrays(kinematics))
    if not np.allclose(com["time_s"].to_numpy(float), time_s, atol=1e-9):
        raise ValueError(f"case {case['case_id']}: com.parquet is not on the kinematics' grid")
    plate_com = pose_com.copy()
    for a in "xyz":
        for unit in ("m", "m_s", "m_s2"):
            plate_com[f"com_{a}_{unit}"] = com[f"load_com_{a}_{unit}"].to_numpy(float)
    paths = {"pose": pose_com, "plate": plate_com}
    out = {}
    for name, (path, weight, _) in COM_VARIANTS.items():
        chosen = settings if weight is None else replace(settings, consistent_smoothing=weight)
        out[name], _ = estimate_grf(
            time_s, paths[path], sole, body.mass_kg, str(case["injured_side"]), chosen,
            ic_time_s=ic_time_s, contact_end_s=case.get("contact_end_s"), raw_com=None,
        )  # fmt: skip
    return out


def case_rows(
    case: dict,
    model,
    kinematics: pd.DataFrame,
    kinematics_meta: dict,
    measured: pd.DataFrame,
    estimated: pd.DataFrame,
    *,
    tolerance: float,
    com_variants: dict[str, pd.DataFrame] | None = None,
) -> tuple[list[dict], float]:
    """One row per variant of one case (``case``: case_id, injured_side, height_m), and the
    largest difference (N m) of the plate-load moments recomputed here from the estimate's
    own chain's reference: the variants' loads through the bandwidth of ``kinematics_meta``
    and the inverse dynamics of ``model`` (:func:`aclmoments.physics.engines.load_model`).
    ``com_variants``: the loads of the COM variants (:func:`com_variant_loads`), scored like
    the estimate."""
    side = str(case["injured_side"])
    weight = float(sum(model[0].body_mass)) * G_M_S2
    bw_height = weight * float(case["height_m"])
    # As in the loads stage: the plate's force was filtered to the kinematics' bandwidth when
    # it was read, the estimate is brought to it here; the parts are swapped at that bandwidth
    # and go into the inverse dynamics as they are.
    bandwidth = load_bandwidth(kinematics_meta.get("smoothing_info") or {})
    as_is = load_bandwidth({}, already_matched="swapped at the kinematics' bandwidth")
    plate = load_columns(measured)
    matched = load_columns(matched_load_table(estimated, bandwidth, weight))
    stance = measured_stance(measured, side)
    if stance is None:
        raise ValueError(f"case {case['case_id']}: the plate never loads the {side} foot")
    reference = inverse_dynamics(model, kinematics, plate, as_is, weight, tolerance)
    t = reference["time_s"].to_numpy(float)
    window = window_mask(t - stance[0], *MOMENT_WINDOW_S)
    on_plate = (t >= stance[0]) & (t <= stance[1])
    loaded = plate[f"{side}_grf_z_N"].to_numpy(float) > COP_MIN_FZ_BW * weight
    rows = []
    variants = [(name, swap, text, matched) for name, (swap, text) in VARIANTS.items()]
    for name, loads in (com_variants or {}).items():
        own = load_columns(matched_load_table(loads, bandwidth, weight))
        variants.append((name, "estimate", COM_VARIANTS[name][2], own))
    for name, swap, text, base in variants:
        loads = swapped_loads(base, plate, swap, weight)
        moments = inverse_dynamics(model, kinematics, loads, as_is, weight, tolerance)
        row = {"case_id": case["case_id"], "variant": name, "swapped": text}
        dz = loads[f"{side}_grf_z_N"].to_numpy(float) - plate[f"{side}_grf_z_N"].to_numpy(float)
        row["vertical_grf_rms_difference_BW"] = _rms(dz[on_plate]) / weight
        cop = [f"{side}_cop_{a}_m" for a in "xy"]
        both = loaded & loads[f"{side}_contact"].to_numpy(bool)
        dc = loads[cop].to_numpy(float)[both] - plate[cop].to_numpy(float)[both]
        dc = dc[np.isfinite(dc).all(axis=1)]
        row["cop_rms_difference_mm"] = 1000.0 * _rms(np.linalg.norm(dc, axis=1))
        pooled: dict[str, list[float]] = {"knee": [], "ankle": []}
        for coord in leg_coordinates(side):
            axis = coord.removeprefix(f"{side}_")
            d = moments[f"{coord}_Nm"].to_numpy(float) - reference[f"{coord}_Nm"].to_numpy(float)
            rms = _rms(d[window])
            row[f"{axis}_rms_difference_Nm"] = rms
            row[f"{axis}_rms_difference_pct_BW_h"] = 100.0 * rms / bw_height
            pooled[axis.split("_")[0]].append(100.0 * rms / bw_height)
        for joint, values in pooled.items():
            row[f"{joint}_rms_difference_pct_BW_h"] = float(np.sqrt(np.mean(np.square(values))))
        rows.append(row)
    return rows, reference


def caption() -> str:
    """The caption of the table."""
    swaps = "; ".join(
        [f"{name}: {text}" for name, (_, text) in VARIANTS.items()]
        + [f"{name}: {text}" for name, (_, _, text) in COM_VARIANTS.items()]
    )
    return (
        "Error sources on real force plates: the Newton's-law estimate of each case with a "
        "measured force, with one part of it swapped for the plate's, through the pipeline's "
        "bandwidth step and inverse dynamics on the case's own kinematics, against the moments "
        f"of the plate's loads through the same code. Variants: {swaps}. Columns: vertical GRF "
        "RMS difference over the plate's stance (% BW), horizontal COP RMS difference where "
        "the foot is in contact and the plate loads it above 0.1 BW (mm), knee and ankle "
        "moment RMS difference over 0-150 ms after the plate's stance start, per axis and "
        "pooled over each joint's three axes (% BW x height); all at the kinematics' "
        "bandwidth (the estimate filtered as the loads stage filters it)."
    )


#: Columns of the Markdown table: column, header, scale.
SUMMARY = (
    ("vertical_grf_rms_difference_BW", "Fz RMS (% BW)", 100.0),
    ("cop_rms_difference_mm", "COP RMS (mm)", 1.0),
    ("knee_rms_difference_pct_BW_h", "knee (% BW h)", 1.0),
    ("ankle_rms_difference_pct_BW_h", "ankle (% BW h)", 1.0),
    ("knee_flexion_rms_difference_pct_BW_h", "knee flexion", 1.0),
    ("knee_valgus_rms_difference_pct_BW_h", "knee valgus", 1.0),
    ("ankle_dorsiflexion_rms_difference_pct_BW_h", "ankle dorsiflexion", 1.0),
)


def markdown(table: pd.DataFrame) -> str:
    """The caption and a Markdown table of the main columns."""
    return variants_markdown(table, SUMMARY, caption())


def measured_error_sources_table(
    cases: list[dict], per_case, *, tolerance: float, grf_params: list[dict] | None = None
) -> StageTable:
    """measured_error_sources.parquet: the variants (:func:`case_rows`) of every case with a
    measured force. ``per_case``: each case's ``model``, ``kinematics`` (table, metadata),
    ``grf`` (the plate's loads) and ``grf_estimated`` tables, and for the COM variants
    (with ``grf_params``, each case's ``grf`` rule parameters) ``com`` (com.parquet) and
    ``grf_estimated_meta`` (whose diagnostics hold the IC the estimate used). The metadata
    records per case the largest difference of the plate-load moments recomputed here from
    newton_euler.parquet."""
    from ..estimation.grf import GrfSettings

    rows, reproduction = [], {}
    grf_params = [None] * len(cases) if grf_params is None else grf_params
    for case, grf_config, tables in zip(cases, grf_params, per_case, strict=True):
        kin, kin_meta = tables["kinematics"]
        com_variants = None
        if grf_config is not None:
            settings = GrfSettings.from_config(grf_config, case.get("cop_method"))
            ic = (tables["grf_estimated_meta"].get("diagnostics") or {}).get("ic_time_s")
            com_variants = com_variant_loads(
                tables["model"], kin, tables["com"], case, settings, ic
            )
        case_table, reference = case_rows(
            case, tables["model"], kin, kin_meta, tables["grf"], tables["grf_estimated"],
            tolerance=tolerance, com_variants=com_variants,
        )  # fmt: skip
        rows += case_table
        published = tables["newton_euler"]
        cols = [c for c in reference if c.endswith("_Nm") and c in published]
        diff = np.abs(reference[cols].to_numpy() - published[cols].to_numpy())
        reproduction[case["case_id"]] = float(np.nanmax(diff)) if diff.size else float("nan")
        log.info("case %s: plate-load moments recomputed vs newton_euler.parquet: max |diff| "
                 "%.3g N m", case["case_id"], reproduction[case["case_id"]])  # fmt: skip
    extra = {"caption": caption(), "reference_vs_newton_euler_max_abs_Nm": reproduction}
    params = {"cases": cases, "grf": grf_params}
    return StageTable(
        pd.DataFrame(rows), "measured_error_sources", "", params, extra, allow_nan=True
    )
