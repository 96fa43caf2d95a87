"""Stage 5 of a case: the loads. The Newton's-law estimate of the ground reaction force with
contact phases and centre of pressure, or a measured force with the estimate kept beside it;
and the loads the inverse dynamics applies (at the kinematics' bandwidth)."""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..estimation.grf import LOAD_COM_NOTE, GrfSettings, fit_start_state, load_com_table
from ..formats import io
from ..physics import engines
from ..physics.loads import FootLoads, load_bandwidth, matched_load_table, matched_loads
from .body import Body, Com, raw_com
from .dynamics import moments_table
from .settings import DynamicsSettings, LoadSettings
from .tables import Loads, StageTable, applied_loads

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class MeasuredForce:
    """A case's force-plate loads as read (:func:`aclmoments.formats.inputs.read_case_force`), its
    info, and the plate loads filtered onto the analysis grid."""

    loads: object
    info: dict
    plate: pd.DataFrame


def read_force(
    case: dict,
    files: dict,
    body: Body,
    kin: StageTable,
    settings: LoadSettings,
    *,
    base_dir: str = ".",
) -> MeasuredForce:
    """Read the case's measured force (``files``: ``force_file``, and ``external_loads_file``
    of an OpenSim .mot) and filter it onto the analysis grid at the kinematics' cutoff (or
    ``grf.measured_cutoff_hz``). A C3D without ``force_plate_feet`` gives each platform to
    the nearer ankle."""
    from ..formats.forceplate import prepare_measured_loads, raw_peaks
    from ..formats.inputs import read_case_force
    from ..physics.com import state_arrays

    measured = settings.measured
    time_s = kin.data["time_s"].to_numpy()
    ankles = None
    if str(files["force_file"]).lower().endswith(".c3d") and not case["force_plate_feet"]:
        q, _, _ = state_arrays(kin.data)
        sites, _ = engines.site_and_body_trajectories(
            body.mj, body.cmap, q, sites=tuple(f"{s}_ankle_centre" for s in cv.SIDES), bodies=()
        )
        ankles = {s: (time_s, sites[f"{s}_ankle_centre"]) for s in cv.SIDES}
    loads, info = read_case_force(
        {**case, **files},
        base_dir=base_dir,
        threshold_N=measured["contact_threshold_N"],
        foot_points=ankles,
    )
    smoothing_info = kin.meta.get("smoothing_info") or {}
    cutoff = measured["measured_cutoff_hz"] or smoothing_info.get(
        "butterworth_cutoff_hz", measured.get("butterworth_cutoff_hz")
    )
    plate = prepare_measured_loads(
        loads,
        time_s,
        cutoff_hz=cutoff,
        order=measured["butterworth_order"],
        threshold_N=measured["contact_threshold_N"],
    )
    info["cutoff_hz"] = cutoff
    # The plate's own peaks and stance starts over the analysis window, unfiltered (the
    # impact transient), reported beside the bandwidth-matched force.
    info["raw"] = raw_peaks(
        loads, float(time_s[0]), float(time_s[-1]), measured["contact_threshold_N"]
    )
    return MeasuredForce(loads, info, plate)


#: The plate's own stance start is taken as IC when it lies this close before the filtered
#: force's (s): a zero-lag filter spreads a landing's onset earlier, never by more.
PLATE_ONSET_LEAD_S = 0.05


def plate_ic(stance_s: tuple[float, float], raw: dict) -> tuple[float, str]:
    """IC (s) from a measured force and how it was found: the plate's own first sample above
    the contact threshold (``raw["stance_start_s"]``, unfiltered, :func:`raw_peaks`) where it
    belongs to the filtered force's first stance ``stance_s`` (start, end), else that stance's
    start. The filtered force crosses the threshold before the plate does (the filter spreads
    the impact), by tens of milliseconds for a sharp landing."""
    start = raw.get("stance_start_s")
    if start is not None and stance_s[0] - PLATE_ONSET_LEAD_S <= start <= stance_s[1]:
        return float(start), (
            "measured force (the plate's own first sample above the contact threshold, unfiltered)"
        )
    return float(stance_s[0]), "measured force (first measured contact of the injured foot)"


def estimate_grf(
    time_s: np.ndarray,
    com_table: pd.DataFrame,
    sole: dict,
    mass_kg: float,
    injured_side: str,
    grf_settings,
    *,
    ic_time_s: float | None,
    contact_end_s: float | None,
    raw_com: tuple | None,
    pose_frame_s: float | None = None,
) -> tuple[pd.DataFrame, dict]:
    """The Newton's-law estimate of the loads (:func:`aclmoments.estimation.grf.compute_grf`):
    the grf table and its diagnostics."""
    from ..estimation.grf import compute_grf

    return compute_grf(
        time_s,
        com_table,
        sole,
        mass_kg,
        injured_side,
        grf_settings,
        ic_time_s=ic_time_s,
        contact_end_s=contact_end_s,
        raw_com=raw_com,
        pose_frame_s=pose_frame_s,
    )


def estimate_loads(
    time_s: np.ndarray,
    com_table: pd.DataFrame,
    sole: dict,
    mass_kg: float,
    injured_side: str,
    grf_settings,
    *,
    ic_time_s: float | None,
    contact_end_s: float | None,
    raw_com: tuple | None,
    smoothing_info: dict,
) -> tuple[pd.DataFrame, dict, FootLoads]:
    """:func:`estimate_grf` and the loads the inverse dynamics applies: the estimate at the
    kinematics' bandwidth (:func:`aclmoments.physics.loads.matched_loads`; as estimated when
    the kinematics' filter has no load equivalent). Returns (grf table, diagnostics, applied
    loads): the loads of a draw, without the tables of the loads stage."""
    grf, info = estimate_grf(
        time_s, com_table, sole, mass_kg, injured_side, grf_settings,
        ic_time_s=ic_time_s, contact_end_s=contact_end_s, raw_com=raw_com,
    )  # fmt: skip
    applied = matched_loads(grf, load_bandwidth(smoothing_info), mass_kg * cv.G_M_S2)
    return grf, info, FootLoads.from_table(grf) if applied is None else applied


def consistency(
    case: dict,
    kin: StageTable,
    com: Com,
    body: Body,
    raw: tuple | None,
    grf: pd.DataFrame,
    info: dict,
    settings: LoadSettings,
    rows: list[dict],
) -> dict:
    """The consistency gates of the loads (:mod:`aclmoments.estimation.contact_gates`; the
    measured force's ``rows`` of :mod:`aclmoments.estimation.plate_gates` before them),
    raising at a failed one: the diagnostics they add (``consistency_gates``, the rows for the
    QC table; ``no_ic_message`` without an IC; ``flight_parabola_com_acc_z_m_s2``)."""
    from ..estimation.contact_gates import (
        body_gate,
        flight_parabola,
        ic_gates,
        no_ic_message,
        raise_failed,
    )

    cid, side = case["case_id"], case["injured_side"]
    time_s = kin.data["time_s"].to_numpy()
    window = tuple(kin.params.get("window_s") or (None, None))
    rows = [*rows, body_gate(cid, body.mass_kg, case["height_m"])]
    rows += ic_gates(cid, time_s, com.sole, side, info, settings.gates, window=window)
    raise_failed(cid, rows, "the cases sheet against the pose track")
    out = {"consistency_gates": rows}
    if info.get("ic_time_s") is None:
        out["no_ic_message"] = no_ic_message(cid, time_s, side, window, info)
    out["flight_parabola_com_acc_z_m_s2"] = flight_parabola(raw, grf)
    return out


def _with_load_com(com: Com, time_s, grf: pd.DataFrame, body: Body, start) -> tuple:
    """com.parquet's table with the COM path of ``grf``'s force beside the pose's COM, and the
    momentum balance of each contact (:func:`aclmoments.estimation.grf.load_com_table`;
    ``start``: the consistent fit's start state, None for a measured force)."""
    path, rows = load_com_table(time_s, grf, body.mass_kg, com.table.data, start)
    table = com.table
    extra = {**table.extra, "load_com": LOAD_COM_NOTE}
    data = pd.concat([table.data, path.set_axis(table.data.index)], axis=1)
    return StageTable(data, table.stage, table.frame, table.params, extra), rows


def loads(
    case: dict,
    body: Body,
    kin: StageTable,
    com: Com,
    pose: StageTable,
    settings: LoadSettings,
    dynamics: DynamicsSettings,
    *,
    measured: MeasuredForce | None = None,
) -> Loads:
    """Ground reaction force, contact phases and centre of pressure.

    Without a measured force: the Newton's-law estimate (:func:`estimate_loads`). With one
    (``measured``, from :func:`read_force`): the measured force is the load of the moments
    (its first contact of the injured foot is the IC unless the sheet gives one); the
    estimate is kept beside it with its own moments (``grf_estimated``,
    ``newton_euler_estimated``) to be scored against it.
    """
    from ..estimation.measured import measured_grf_table, measured_stance

    cid, side = case["case_id"], case["injured_side"]
    grf_settings = GrfSettings.from_config(settings.grf, case["cop_method"])
    frame = kin.meta.get("frame", io.WORLD_FRAME)
    time_s = kin.data["time_s"].to_numpy()
    ic, stance = case["ic_time_s"], None
    if measured is not None:
        stance = measured_stance(measured.plate, side)
        ic_source = None
        if ic is None and stance is not None:
            ic, ic_source = plate_ic(stance, (measured.info.get("raw") or {}).get(side) or {})
        log.info("case %s: measured force %s, %s stance %s s", cid, measured.info, side, stance)
    smoothing_info = kin.meta.get("smoothing_info") or {}
    raw = raw_com(body, pose.data)
    grf, info = estimate_grf(
        time_s,
        com.table.data,
        com.sole,
        body.mass_kg,
        side,
        grf_settings,
        ic_time_s=ic,
        contact_end_s=case["contact_end_s"],
        raw_com=raw,
    )
    log.info("case %s: GRF diagnostics %s", cid, info)
    start = fit_start_state(info)
    gate_rows = []
    if measured is not None:
        from ..estimation.plate_gates import plate_gates

        estimated_contact = {s: grf[f"{s}_contact"].to_numpy(bool) for s in cv.SIDES}
        gate_rows = plate_gates(
            cid, measured, com.sole, com.table.data, estimated_contact, body.mass_kg, side,
            settings.gates,
        )  # fmt: skip
    # The loads of inverse dynamics and simulation get the kinematics' bandwidth (a measured
    # force was filtered at the kinematics' cutoff when it was read).
    bandwidth = load_bandwidth(
        smoothing_info,
        already_matched="the measured force was filtered when read" if measured else None,
    )
    log.info("case %s: loads of inverse dynamics and simulation: %s", cid, bandwidth)
    params = {"settings": grf_settings.__dict__, "case": case}
    estimated = {}
    if measured is not None:
        if case["ic_time_s"] is None and stance is not None:
            info["ic_source"] = ic_source
        _, info["momentum_consistency"] = load_com_table(
            time_s, grf, body.mass_kg, com.table.data, start
        )
        estimate_bandwidth = load_bandwidth(smoothing_info)
        matched = matched_load_table(grf, estimate_bandwidth, body.weight_N)
        moments, agreement = moments_table(body, kin, FootLoads.from_table(matched), dynamics)
        note = "; the Newton's-law estimate of the GRF (not the measured force)"
        estimated = {
            "grf_estimated": StageTable(
                grf, "grf_estimated", frame + note, params,
                {"diagnostics": info, "body_mass_kg": body.mass_kg,
                 "load_bandwidth": estimate_bandwidth},
            ),
            "newton_euler_estimated": StageTable(
                moments, "newton_euler_estimated", frame + note, params,
                {"engine_agreement": agreement},
            ),
        }  # fmt: skip
        grf, info = measured_grf_table(
            grf, info, measured.plate, mass_kg=body.mass_kg, injured_side=side
        )
        start = None  # the measured force's path: from the state nearest the pose COM
        info["measured_force"] = measured.info
        log.info("case %s: grf.parquet from the measured force", cid)
    info = {**info, **consistency(case, kin, com, body, raw, grf, info, settings, gate_rows)}
    if info.get("ic_time_s") is None:
        # Without the injured foot's initial contact the loads have no stance to belong to:
        # the case stops here, before any moment is written.
        from ..errors import NoContactError

        raise NoContactError(info["no_ic_message"])
    com_table, info["momentum_consistency"] = _with_load_com(com, time_s, grf, body, start)
    table = StageTable(
        grf,
        "grf",
        frame,
        params,
        {"diagnostics": info, "body_mass_kg": body.mass_kg, "load_bandwidth": bandwidth},
    )
    # The loads as every later stage applies them (pipeline.tables.applied_loads of grf).
    applied_table = applied_loads(table)
    return Loads(
        table, FootLoads.from_table(applied_table), applied_table, bandwidth, estimated, com_table
    )
