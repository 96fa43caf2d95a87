"""Physics gates of a case (after the GRF, inverse-dynamics and simulation stages) and its qc
table (rule ``qc_case``, :func:`case_table`). The rows, statuses and thresholds with their
sources: :mod:`aclmoments.outputs.qc`."""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from ..conventions import G_M_S2
from .qc import (
    END_LOADED_BW,
    END_REST_WARN_BW,
    END_REST_WINDOW_S,
    FLIGHT_ACC_FAIL_M_S2,
    FLIGHT_ACC_WARN_M_S2,
    FLIGHT_FORCE_FAIL_BW,
    FLIGHT_FORCE_WARN_BW,
    FRACTION_FAIL,
    FRACTION_WARN,
    PEAK_GRF_FAIL_BW,
    PEAK_GRF_WARN_BW,
    RESIDUAL_FAIL_FACTOR,
    TRACKING_FAIL_DEG,
    TRACKING_WARN_DEG,
    QcGateFailed,
    _grade,
    case_gates,
    failed,
    gate_row,
    worst_status,
)

log = logging.getLogger(__name__)


def _finite(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _na(cid, gate, unit, why):
    return gate_row(cid, "physics", gate, "not available", unit=unit, message=why)


def contact_gate(cid: str, diagnostics: dict) -> dict:
    ic = diagnostics.get("ic_time_s")
    if "ic_time_s" not in diagnostics:
        return _na(cid, "initial_contact", "s", "the GRF metadata has no ic_time_s")
    if ic is None:
        message = diagnostics.get("no_ic_message") or (
            "no initial contact of the injured foot found "
            f"({diagnostics.get('ic_source', 'not detected')}); give ic_time_s in the sheet or "
            "check the grf contact thresholds, metres_per_unit and the frame rate"
        )
        return gate_row(
            cid, "physics", "initial_contact", "fail", unit="s",
            message=message.removeprefix(f"case {cid}: "),
        )  # fmt: skip
    return gate_row(
        cid,
        "physics",
        "initial_contact",
        "pass",
        ic,
        unit="s",
        message=f"initial contact at {ic:.4g} s ({diagnostics.get('ic_source', '')})",
    )


def time_base_hint(acc: float, parabola: float | None) -> str:
    """What a flight acceleration ``acc`` off -g suggests: the time base's factor from the
    parabola fitted to the raw COM over the flights (``parabola``, m/s^2;
    :func:`aclmoments.estimation.contact_gates.flight_parabola`), which the filter's leak of
    the contact impulse does not bias, else from ``acc``."""
    source, value = "the parabola of the raw COM in flight", parabola
    if not _finite(value) or value >= 0:
        source, value = "the mean acceleration", acc
    if not value < 0:
        return "; check the frame rate and the length unit"
    ratio = math.sqrt(G_M_S2 / -value)
    if abs(ratio - 1.0) < 0.05:
        return (
            f"; {source} gives {value:.3g} m/s^2, a right time base: the filter spreads the "
            "contact's impulse into the flight (a lower smoothing cutoff, a short flight)"
        )
    slower = "slower" if ratio > 1 else "faster"
    return (
        f"; {source} gives {value:.3g} m/s^2: a time base off by a factor {ratio:.3g} (the "
        f"track runs {slower} than real time): check the frame rate (frame_rate_hz, Frame Time)"
    )


def flight_gates(cid: str, diagnostics: dict) -> list[dict]:
    """Vertical COM acceleration in flight against -g, and the flight force RMS (BW)."""
    n = diagnostics.get("flight_samples")
    if not n:
        why = "no flight phase in the trial" if n == 0 else "the GRF metadata has no flight check"
        return [
            _na(cid, "flight_com_acceleration", "m/s^2", why),
            _na(cid, "flight_force_rms", "BW", why),
        ]
    acc = diagnostics.get("flight_core_mean_com_acc_z_m_s2")
    which = "flight core (contact edges trimmed)"
    if not _finite(acc):
        acc, which = diagnostics.get("flight_mean_com_acc_z_m_s2"), "whole flight"
    rows = []
    if _finite(acc):
        err = abs(acc + G_M_S2)
        status = _grade(err, FLIGHT_ACC_WARN_M_S2, FLIGHT_ACC_FAIL_M_S2)
        message = (
            f"mean vertical COM acceleration {acc:.3g} m/s^2 over the {which}, physics "
            f"says -{G_M_S2} (off by {err:.3g})"
        )
        if status != "pass":
            message += time_base_hint(acc, diagnostics.get("flight_parabola_com_acc_z_m_s2"))
        rows.append(
            gate_row(
                cid,
                "physics",
                "flight_com_acceleration",
                status,
                acc,
                warn_at=FLIGHT_ACC_WARN_M_S2,
                fail_at=FLIGHT_ACC_FAIL_M_S2,
                unit="m/s^2",
                message=message,
            )
        )
    else:
        rows.append(_na(cid, "flight_com_acceleration", "m/s^2", "no flight COM acceleration"))
    rms = diagnostics.get("flight_rms_force_BW")
    if _finite(rms):
        rows.append(
            gate_row(
                cid,
                "physics",
                "flight_force_rms",
                _grade(rms, FLIGHT_FORCE_WARN_BW, FLIGHT_FORCE_FAIL_BW),
                rms,
                warn_at=FLIGHT_FORCE_WARN_BW,
                fail_at=FLIGHT_FORCE_FAIL_BW,
                unit="BW",
                message="RMS of M (a_com - g) in flight (zero in a "
                "ballistic flight): kinematic error",
            )
        )
    else:
        rows.append(_na(cid, "flight_force_rms", "BW", "no flight force RMS in the metadata"))
    return rows


def peak_grf_gate(cid: str, grf: pd.DataFrame) -> dict:
    cols = [f"grf_{a}_BW" for a in "xyz"]
    if not all(c in grf for c in cols):
        return _na(cid, "peak_grf", "BW", "grf.parquet has no grf_{x,y,z}_BW columns")
    peak = float(np.max(np.linalg.norm(grf[cols].to_numpy(float), axis=1))) if len(grf) else 0.0
    return gate_row(
        cid,
        "physics",
        "peak_grf",
        _grade(peak, PEAK_GRF_WARN_BW, PEAK_GRF_FAIL_BW),
        peak,
        warn_at=PEAK_GRF_WARN_BW,
        fail_at=PEAK_GRF_FAIL_BW,
        unit="BW",
        message=f"peak total ground reaction force {peak:.3g} BW",
    )


def record_end_gate(cid: str, grf: pd.DataFrame) -> dict:
    """Whether a stance lasts to the record's last sample with the body not at rest there
    (warn; never fail): the fitted force of those samples is then the fit's extrapolation."""
    cols = ["time_s", "grf_z_BW", "left_contact", "right_contact"]
    if not all(c in grf for c in cols) or not len(grf):
        return _na(cid, "stance_at_record_end", "BW", f"grf.parquet lacks one of {cols}")
    down = [side for side in ("left", "right") if bool(grf[f"{side}_contact"].iloc[-1])]
    if not down or float(grf["grf_z_BW"].iloc[-1]) <= END_LOADED_BW:
        return gate_row(cid, "physics", "stance_at_record_end", "pass", unit="BW",
                        message="no foot carries the body at the record's end")  # fmt: skip
    t = grf["time_s"].to_numpy(float)
    last = t >= t[-1] - END_REST_WINDOW_S - 1e-9
    off = float(np.mean(np.abs(grf["grf_z_BW"].to_numpy(float)[last] - 1.0)))
    at_rest = off <= END_REST_WARN_BW
    message = (
        f"the record ends in a stance ({' and '.join(down)} foot down); mean |F_z - BW| "
        f"{off:.2g} BW over its last "
        f"{END_REST_WINDOW_S * 1000:.0f} ms"
        + (
            ""
            if at_rest
            else ": the body is not at rest, so the last force is the fit's extrapolation, "
            "not what the COM path shows (record to standing, or read the loads before the end)"
        )
    )
    return gate_row(
        cid, "physics", "stance_at_record_end", "pass" if at_rest else "warn", off,
        warn_at=END_REST_WARN_BW, fail_at=math.inf, unit="BW", message=message,
    )  # fmt: skip


def residual_gates(cid: str, residuals: dict | None) -> list[dict]:
    """Root residual force and moment against Hicks et al. (2015)."""
    rows = []
    for gate, key, limit_key, unit in (
        ("root_residual_force", "residual_f_peak_N", "force_threshold_N", "N"),
        ("root_residual_moment", "residual_m_rms_Nm", "moment_threshold_Nm", "N m"),
    ):
        value = (residuals or {}).get(key)
        limit = (residuals or {}).get(limit_key)
        if not (_finite(value) and _finite(limit)) or not residuals.get("contact_samples"):
            rows.append(_na(cid, gate, unit, "no residuals over contact in the metadata"))
            continue
        status = _grade(value, limit, RESIDUAL_FAIL_FACTOR * limit)
        rows.append(
            gate_row(
                cid,
                "physics",
                gate,
                status,
                value,
                warn_at=limit,
                fail_at=RESIDUAL_FAIL_FACTOR * limit,
                unit=unit,
                message=(f"{key} over contact against Hicks et al. (2015)"),
            )
        )
    return rows


def tracking_gate(cid: str, tracking_rows: list[dict] | None) -> dict:
    values = [
        (r.get("rms_contact_deg"), r.get("coordinate"))
        for r in (tracking_rows or [])
        if _finite(r.get("rms_contact_deg"))
    ]
    if not values:
        values = [
            (r.get("rms_run_deg"), r.get("coordinate"))
            for r in (tracking_rows or [])
            if _finite(r.get("rms_run_deg"))
        ]
    if not values:
        return _na(cid, "tracking_rms", "deg", "no tracking RMS in the simulation metadata")
    worst, coord = max(values)
    return gate_row(
        cid,
        "physics",
        "tracking_rms",
        _grade(worst, TRACKING_WARN_DEG, TRACKING_FAIL_DEG),
        worst,
        warn_at=TRACKING_WARN_DEG,
        fail_at=TRACKING_FAIL_DEG,
        unit="deg",
        message=f"worst knee/ankle tracking RMS over contact: {coord}",
    )


def _contact_samples(grf: pd.DataFrame) -> int:
    cols = [c for c in ("left_contact", "right_contact") if c in grf]
    return int(grf[cols].any(axis=1).sum()) if cols else 0


#: The share of contact samples whose angular-momentum COP lay outside the sole above which
#: the cop_bound_or_fallback gate warns (it never fails).
COP_BOUND_WARN = 0.5


def fraction_gate(
    cid: str,
    gate: str,
    samples,
    contact: int,
    what: str,
    warn_at: float | None = None,
    fail_at: float | None = None,
) -> dict:
    if not (_finite(samples) or isinstance(samples, int)) or isinstance(samples, bool):
        return _na(cid, gate, "fraction", f"the GRF metadata does not report {what}")
    if contact == 0:
        return _na(cid, gate, "fraction", "no contact samples")
    frac = float(samples) / contact
    warn_at = FRACTION_WARN if warn_at is None else warn_at
    fail_at = FRACTION_FAIL if fail_at is None else fail_at
    return gate_row(
        cid,
        "physics",
        gate,
        _grade(frac, warn_at, fail_at),
        frac,
        warn_at=warn_at,
        fail_at=fail_at,
        unit="fraction",
        message=f"{int(samples)} of {contact} contact samples: {what}",
    )


def _friction_samples(diagnostics: dict):
    for key in ("friction_clipped_samples", "friction_clipping_samples", "friction_clip_samples"):
        if key in diagnostics:
            return diagnostics[key]
    for key, value in diagnostics.items():
        if "friction" in key and key.endswith("samples"):
            return value
    return None


def physics_gates(
    case_id: str,
    grf: pd.DataFrame,
    grf_meta: dict,
    ne_meta: dict | None = None,
    sim_meta: dict | None = None,
) -> list[dict]:
    """Every physics gate of a case from its grf.parquet (table and metadata), the
    newton_euler.parquet metadata (residuals) and the simulation.parquet metadata (tracking);
    a missing key gives a ``not available`` row, never an error."""
    diagnostics = (grf_meta or {}).get("diagnostics") or {}
    contact = _contact_samples(grf)
    rows = [contact_gate(case_id, diagnostics)]
    # The consistency gates of the loads stage that let the case through (pass or warn).
    rows += [dict(r) for r in diagnostics.get("consistency_gates") or []]
    rows += flight_gates(case_id, diagnostics)
    rows.append(peak_grf_gate(case_id, grf))
    rows.append(record_end_gate(case_id, grf))
    rows += residual_gates(case_id, (ne_meta or {}).get("residuals"))
    rows.append(tracking_gate(case_id, (sim_meta or {}).get("tracking_rms")))
    bound = diagnostics.get("cop_bound_active_samples")
    fallback = diagnostics.get("cop_fallback_samples")
    either = None if bound is None and fallback is None else (bound or 0) + (fallback or 0)
    # Informational: the angular-momentum method's COP outside the sole says how far the rate
    # of angular momentum pulls it; the method then takes the sole's nearest point and leans
    # on the foot point (grf.cop_offset_prior_sd_m, grf.cop_prior_sd_m), so it warns but
    # never fails.
    rows.append(
        fraction_gate(
            case_id,
            "cop_bound_or_fallback",
            either,
            contact,
            "angular-momentum COP outside the sole (moved into it) or fallen back to the foot "
            "point",
            warn_at=COP_BOUND_WARN,
            fail_at=math.inf,
        )
    )
    rows.append(
        fraction_gate(
            case_id,
            "friction_clipping",
            _friction_samples(diagnostics),
            contact,
            "tangential force clipped to the friction cone",
        )
    )
    neg = diagnostics.get("negative_vertical_in_contact_samples")
    rows.append(
        fraction_gate(
            case_id,
            "pull_from_ground",
            neg,
            contact,
            "Newton's-law vertical force negative in contact",
        )
    )
    return rows


def case_table(
    case_id: str,
    pose_meta: dict,
    grf: pd.DataFrame,
    grf_meta: dict,
    ne_meta: dict | None,
    sim_meta: dict | None,
    *,
    strict: bool = False,
) -> pd.DataFrame:
    """qc.parquet of one case: the import gates that pose.parquet's metadata holds (a ``not
    available`` row when it holds none), then the physics gates (:func:`physics_gates`).
    Warnings and failures are logged; with ``strict`` (``qc.strict``) a failed gate raises
    :class:`~aclmoments.outputs.qc.QcGateFailed`."""
    import_rows = (pose_meta.get("quality") or {}).get("gates")
    if import_rows is None:
        import_rows = [
            gate_row(case_id, "import", "import_gates", "not available",
                     message="pose.parquet holds no import gates")
        ]  # fmt: skip
    table = case_gates(import_rows, physics_gates(case_id, grf, grf_meta, ne_meta, sim_meta))
    rows = table.to_dict("records")
    for row in rows:
        if row["status"] in ("warn", "fail"):
            log.warning("case %s: gate %s %s: %s", case_id, row["gate"], row["status"],
                        row["message"])  # fmt: skip
    log.info("case %s: quality gates %s", case_id, worst_status(rows))
    bad = failed(rows)
    if strict and bad:
        raise QcGateFailed(
            f"case {case_id}: gate {bad[0]['gate']} failed ({bad[0]['message']}); qc.strict is "
            "on, the run stops here (results/tables/qc.md lists every gate once qc.strict is off)"
        )
    return table
