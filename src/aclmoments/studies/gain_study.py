"""The gain study: the tracking simulation of a case over a grid of Kp and Kv.

For every gain pair: the largest tracking RMS over the knee and ankle coordinates, whether the
run stayed finite, and, for a case with a ground truth, the RMS error of the simulated knee and
ankle moments against the truth over 0-150 ms after IC.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable

import numpy as np
import pandas as pd

from ..physics.simulation import TrackingGains, simulate_case, tracking_rms_deg
from ..pipeline.tables import StageTable, applied_loads
from .comparison import truth_moment_rms

log = logging.getLogger(__name__)


def gain_sweep(
    mj,
    cmap,
    case_id: str,
    side: str,
    kinematics: pd.DataFrame,
    grf: pd.DataFrame,
    ic_time_s: float | None,
    *,
    kp_per_s: list[float],
    kv_Nm_s_per_rad: list[float],
    damping_Nm_s_per_rad: float,
    timestep_s: float,
    truth: pd.DataFrame | None = None,
) -> list[dict]:
    """One row per (Kp, Kv) pair of the case; an unstable pair is a result, not an error."""
    rows = []
    for kp in kp_per_s:
        for kv in kv_Nm_s_per_rad:
            gains = TrackingGains(
                kp_per_s=kp, kv_Nm_s_per_rad=kv, damping_Nm_s_per_rad=damping_Nm_s_per_rad
            )
            row = {"case_id": case_id, "kp_per_s": kp, "kv_Nm_s_per_rad": kv}
            try:
                result, keep = simulate_case(
                    mj, cmap, kinematics, grf, ic_time_s, gains, timestep_s
                )
            except Exception as exc:  # an unstable pair is a result of the study
                log.warning("case %s: Kp %s Kv %s failed: %s", case_id, kp, kv, exc)
                row.update(max_rms_deg=float("nan"), stable=False)
                rows.append(row)
                continue
            rms = tracking_rms_deg(result, keep)
            row.update(
                max_rms_deg=float(rms.max()),
                worst_coordinate=str(rms.idxmax()),
                stable=bool(np.isfinite(result.net_Nm).all()),
            )
            if truth is not None and ic_time_s is not None:
                table = result.to_table()
                row["truth_moment_rms_Nm"] = truth_moment_rms(
                    table["time_s"].to_numpy()[keep], table.loc[keep], truth, ic_time_s, side
                )
            rows.append(row)
    return rows


def gain_study(cases: list[dict], per_case: Iterable[dict], simulation: dict) -> pd.DataFrame:
    """The sweep (:func:`gain_sweep`) of every case: ``cases`` the sheet's ``case_id`` and
    ``injured_side``; ``per_case`` each case's ``model``
    (:func:`aclmoments.physics.engines.load_model`),
    ``kinematics`` and ``grf`` tables (the GRF's metadata gives the IC and the bandwidth of the
    applied loads, :func:`aclmoments.pipeline.tables.applied_loads`), and its ``truth``
    table or None; ``simulation`` the sweep's gains, damping and time step
    (``sweep_kp_per_s``, ``sweep_kv_Nm_s_per_rad``, ``damping_Nm_s_per_rad``, ``timestep_s``
    of config.yaml's ``simulation``)."""
    rows = []
    for case, tables in zip(cases, per_case, strict=True):
        mj, _, cmap = tables["model"]
        grf, grf_meta = tables["grf"]
        # The loads as the simulate stage applies them: at the kinematics' bandwidth.
        applied = applied_loads(StageTable(grf, "grf", "", extra=grf_meta))
        rows += gain_sweep(
            mj,
            cmap,
            case["case_id"],
            case["injured_side"],
            tables["kinematics"],
            applied,
            grf_meta["diagnostics"].get("ic_time_s"),
            kp_per_s=simulation["sweep_kp_per_s"],
            kv_Nm_s_per_rad=simulation["sweep_kv_Nm_s_per_rad"],
            damping_Nm_s_per_rad=simulation["damping_Nm_s_per_rad"],
            timestep_s=simulation["timestep_s"],
            truth=tables["truth"],
        )
    return pd.DataFrame(rows)
