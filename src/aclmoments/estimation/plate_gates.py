"""Consistency gates of a measured force against the motion it is to load.

A force file that does not belong to the motion as the sheet pairs them gives moments that
look plausible: a file in another clock gives zero force, swapped ExternalLoads bodies put the
force on the other foot. Before any output of the loads stage (the case is refused at a
failed gate, with one line naming the case, the file and the plate):

``plate_time_overlap``
    The force file's time span overlaps the analysed window (fail otherwise; a warning when it
    covers only part of it: the rest has no measured force).
``plate_cop_under_foot``
    Each foot's measured centre of pressure lies under that foot's sole while loaded: the
    force-weighted mean horizontal distance from the COP to the sole's outline (the polygon of
    its sole points, zero inside) is within ``plate_cop_distance_m``. Beyond it the case fails
    naming the plate(s), the distance to both soles and, when the other sole is nearer, the
    swap. Measured on ``bmc_running``: 0.3 mm under the left sole (0.45 m from the right).
``plate_injured_stance``
    The injured foot has a measured stance in the window (else its moments would have no
    force, and the IC would silently fall back to the detected one).
``plate_impulse``
    The total measured impulse agrees with the motion's momentum change: over the injured
    foot's measured stance (``IMPULSE_MARGIN_S`` either side, inside the window),
    ``|int (F + M g) dt - M (v_end - v_start)| / int |F| dt`` (F: both feet's measured force,
    v: the COM velocity of the kinematics). A wrong body mass, a force in other units or a
    time shift shows here. Measured on ``bmc_running``: 2 % (warning at
    ``impulse_warn_fraction``, default 10 %; failure at ``impulse_fail_fraction``, 30 %).
    ``not available`` when the estimate sees a contact that no plate measured in that
    interval (a step beside the plates breaks the balance).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..conventions import GRAVITY_M_S2
from ..physics.loads import SIDES, intervals
from ..physics.sole import SOLE_POINTS
from .contact_gates import ContactGateError, _row

#: The impulse balance runs over the measured stance and this long either side (s).
IMPULSE_MARGIN_S = 0.02


class PlateGateError(ContactGateError):
    """A measured force that contradicts the motion it is to load."""


def overlap_gate(case_id: str, force_time_s: np.ndarray, time_s: np.ndarray) -> dict:
    """The force file's time span against the analysed window (``time_s``)."""
    f0, f1 = float(force_time_s[0]), float(force_time_s[-1])
    t0, t1 = float(time_s[0]), float(time_s[-1])
    covered = max(0.0, min(f1, t1) - max(f0, t0)) / max(t1 - t0, 1e-12)
    message = (
        f"the force file spans {f0:.4g} to {f1:.4g} s, the motion's window {t0:.4g} to "
        f"{t1:.4g} s ({100 * covered:.3g} % covered)"
    )
    status = "pass" if covered >= 1.0 - 1e-6 else "warn" if covered > 0 else "fail"
    if status == "fail":
        message += (
            ": no overlap, the force would be zero; are both in the same clock (the force "
            "file's time column, the window)?"
        )
    elif status == "warn":
        message += "; the motion outside the force file's span has no measured force"
    return _row(case_id, "plate_time_overlap", status, covered, "fraction", message, fail_at=0.0)


def distance_to_sole(points_m: np.ndarray, polygon_m: np.ndarray) -> np.ndarray:
    """Horizontal distance (N,) of ``points_m`` (N, 2) to the convex polygons ``polygon_m``
    (N, P, 2) (the sole points in order), zero inside, m."""
    a = polygon_m
    b = np.roll(polygon_m, -1, axis=1)
    edge = b - a
    rel = points_m[:, None, :] - a
    cross = edge[..., 0] * rel[..., 1] - edge[..., 1] * rel[..., 0]
    inside = np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)
    s = np.clip(np.sum(rel * edge, axis=2) / np.maximum(np.sum(edge * edge, axis=2), 1e-12), 0, 1)
    dist = np.linalg.norm(rel - s[..., None] * edge, axis=2).min(axis=1)
    return np.where(inside, 0.0, dist)


def cop_distances(plate: pd.DataFrame, sole: dict, side: str) -> dict[str, float] | None:
    """Force-weighted mean distance (m) of the side's measured COP to each foot's sole while
    loaded (``plate``: the measured loads on the analysis grid; ``sole``: the sole points on
    the same grid), or None when the side is never loaded."""
    on = plate[f"{side}_contact"].to_numpy(bool)
    if not on.any():
        return None
    cop = plate[[f"{side}_cop_{a}_m" for a in "xy"]].to_numpy(float)[on]
    fz = np.clip(plate[f"{side}_grf_z_N"].to_numpy(float)[on], 0.0, None)
    weight = fz / fz.sum() if fz.sum() > 0 else np.full(len(fz), 1.0 / len(fz))
    out = {}
    for foot in SIDES:
        polygon = np.stack([sole[foot][p][on, :2] for p in SOLE_POINTS], axis=1)
        out[foot] = float(np.sum(weight * distance_to_sole(cop, polygon)))
    return out


def cop_gates(
    case_id: str, plate: pd.DataFrame, sole: dict, plates: dict, limit_m: float
) -> list[dict]:
    """One ``plate_cop_under_foot`` row per foot loaded in the window (``plates``: the force
    info's ExternalForce or platform name -> ``{"side": ...}``)."""
    rows = []
    for side in SIDES:
        dist = cop_distances(plate, sole, side)
        if dist is None:
            continue
        other = "left" if side == "right" else "right"
        names = [name for name, spec in plates.items() if spec.get("side") == side] or ["?"]
        ok = dist[side] <= limit_m
        message = (
            f"plate {', '.join(map(repr, names))} (assigned to the {side} foot): its COP lies "
            f"{dist[side]:.3f} m from the {side} sole and {dist[other]:.3f} m from the {other} "
            "sole while loaded (force-weighted mean)"
        )
        if not ok:
            message += (
                f"; it is under the {other} foot: the feet of the plates are swapped (the "
                "ExternalLoads applied_to_body, or force_plate_feet)"
                if dist[other] <= limit_m
                else f"; under neither foot (beyond {limit_m:g} m): check the force file's "
                "frame and the plates' assignment"
            )
        rows.append(_row(case_id, "plate_cop_under_foot", "pass" if ok else "fail",
                         dist[side], "m", message, fail_at=limit_m))  # fmt: skip
    return rows


def stance_gate(case_id: str, plate: pd.DataFrame, side: str) -> dict:
    """A measured stance of the injured foot in the window."""
    runs = intervals(plate[f"{side}_contact"].to_numpy(bool))
    t = plate["time_s"].to_numpy(float)
    if not runs:
        loaded = [s for s in SIDES if plate[f"{s}_contact"].any()]
        return _row(
            case_id, "plate_injured_stance", "fail", 0.0, "s",
            f"no plate measures the {side} (injured) foot in the window {t[0]:.4g} to "
            f"{t[-1]:.4g} s (loaded: {', '.join(loaded) or 'none'}); check injured_side, the "
            "window and the plates' feet",
        )  # fmt: skip
    a, b = runs[0]
    message = f"the {side} foot's first measured stance {t[a]:.4g} to {t[b - 1]:.4g} s"
    return _row(case_id, "plate_injured_stance", "pass", float(t[b - 1] - t[a]), "s", message)


def impulse_gate(
    case_id: str,
    plate: pd.DataFrame,
    com: pd.DataFrame,
    estimated_contact: dict[str, np.ndarray],
    mass_kg: float,
    side: str,
    warn_at: float,
    fail_at: float,
) -> dict:
    """The impulse balance of the module notes (``com``: com.parquet on the grid of
    ``plate``; ``estimated_contact``: the estimate's contact masks by side)."""
    t = plate["time_s"].to_numpy(float)
    runs = intervals(plate[f"{side}_contact"].to_numpy(bool))
    gate = "plate_impulse"
    if not runs:
        return _row(case_id, gate, "not available", None, "fraction", "no measured stance")
    dt = float(np.median(np.diff(t)))
    pad = int(round(IMPULSE_MARGIN_S / dt))
    a, b = max(0, runs[0][0] - pad), min(len(t), runs[0][1] + pad)
    measured = {s: plate[f"{s}_contact"].to_numpy(bool)[a:b] for s in SIDES}
    # A foot no plate loads in the interval but the estimate puts on the ground (a step
    # beside the plates): its force is missing from the balance.
    unmeasured = [s for s in SIDES if not measured[s].any() and estimated_contact[s][a:b].any()]
    if unmeasured:
        return _row(case_id, gate, "not available", None, "fraction",
                    f"the {', '.join(unmeasured)} foot touches the ground off the plates "
                    f"between {t[a]:.4g} and {t[b - 1]:.4g} s")  # fmt: skip
    force = sum(plate[[f"{s}_grf_{x}_N" for x in "xyz"]].to_numpy(float)[a:b] for s in SIDES)
    vel = com[[f"com_{x}_m_s" for x in "xyz"]].to_numpy(float)
    span = t[b - 1] - t[a]
    impulse = np.trapezoid(force, t[a:b], axis=0) + mass_kg * GRAVITY_M_S2 * span
    change = mass_kg * (vel[b - 1] - vel[a])
    total = float(np.trapezoid(np.linalg.norm(force, axis=1), t[a:b]))
    ratio = float(np.linalg.norm(impulse - change) / total) if total > 0 else float("inf")
    from ..outputs.qc import _grade

    status = _grade(ratio, warn_at, fail_at)
    message = (
        f"over {t[a]:.4g} to {t[b - 1]:.4g} s the measured impulse with gravity "
        f"{np.round(impulse, 1).tolist()} N s against the momentum change M dv "
        f"{np.round(change, 1).tolist()} N s (M {mass_kg:.4g} kg): off by "
        f"{100 * ratio:.3g} % of the measured impulse"
    )
    if status != "pass":
        message += "; check body_mass_kg, the force file's unit and its clock against the motion's"
    return _row(case_id, gate, status, ratio, "fraction", message, warn_at=warn_at, fail_at=fail_at)


def plate_gates(
    case_id: str,
    measured,
    sole: dict,
    com: pd.DataFrame,
    estimated_contact: dict[str, np.ndarray],
    mass_kg: float,
    side: str,
    gates: dict,
) -> list[dict]:
    """Every gate of the module notes on a read measured force (``measured``:
    :class:`aclmoments.pipeline.loads.MeasuredForce`), in order, raising
    :class:`PlateGateError` at the first failed one."""
    plate, info = measured.plate, measured.info
    source = info.get("data_file") or info.get("file") or "the force file"
    rows = [
        overlap_gate(case_id, measured.loads["time_s"].to_numpy(float), plate["time_s"].to_numpy())
    ]
    _raise(case_id, rows, source)
    rows += cop_gates(case_id, plate, sole, info.get("forces") or info.get("plates") or {},
                      float(gates["plate_cop_distance_m"]))  # fmt: skip
    _raise(case_id, rows, source)
    rows.append(stance_gate(case_id, plate, side))
    rows.append(
        impulse_gate(case_id, plate, com, estimated_contact, mass_kg, side,
                     float(gates["impulse_warn_fraction"]), float(gates["impulse_fail_fraction"]))
    )  # fmt: skip
    _raise(case_id, rows, source)
    return rows


def _raise(case_id: str, rows: list[dict], source: str) -> None:
    for row in rows:
        if row["status"] == "fail":
            raise PlateGateError(f"case {case_id}: {source}: gate {row['gate']}: {row['message']}")
