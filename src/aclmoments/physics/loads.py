"""External loads on the feet: the ground reaction force of each foot as a wrench.

The load of one foot is a force ``F`` (world frame, N) acting at the centre of pressure ``p``
(world frame, m, on the ground) plus a free moment ``T`` about the world vertical (N m). Its
moment about any point ``o`` is ``(p - o) x F + T e_z``. These are the columns
``{side}_grf_{x,y,z}_N``, ``{side}_cop_{x,y,z}_m``, ``{side}_free_moment_Nm`` and
``{side}_contact`` of grf.parquet; the simulation, the inverse dynamics and the ground-truth
generator all exchange loads in this form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..columns import column_stack
from ..defaults import configured

SIDES = ("left", "right")


def intervals(mask: np.ndarray) -> list[tuple[int, int]]:
    """Runs of True as (start, stop) index pairs, stop exclusive."""
    padded = np.concatenate([[False], np.asarray(mask, bool), [False]])
    edges = np.flatnonzero(np.diff(padded.astype(int)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))


def with_totals(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with the totals ``grf_{x,y,z}_N`` of both feet's forces (in place)."""
    for a in "xyz":
        table[f"grf_{a}_N"] = table[f"left_grf_{a}_N"] + table[f"right_grf_{a}_N"]
    return table


def grf_columns(side: str) -> list[str]:
    """The columns of grf.parquet that make one foot's load."""
    return (
        [f"{side}_grf_{a}_N" for a in "xyz"]
        + [f"{side}_cop_{a}_m" for a in "xyz"]
        + [f"{side}_free_moment_Nm", f"{side}_contact"]
    )


@dataclass(frozen=True, eq=False)
class FootLoads:
    """Loads of both feet over time (arrays are world frame, SI units).

    ``force_N[side]`` (N, 3), ``cop_m[side]`` (N, 3), ``free_moment_Nm[side]`` (N,),
    ``contact[side]`` (N,) bool; ``time_s`` (N,).
    """

    time_s: np.ndarray
    force_N: dict[str, np.ndarray]
    cop_m: dict[str, np.ndarray]
    free_moment_Nm: dict[str, np.ndarray]
    contact: dict[str, np.ndarray]

    @classmethod
    def from_table(cls, table: pd.DataFrame) -> FootLoads:
        """Read the loads from a grf.parquet (or truth.parquet) table."""
        missing = [c for s in SIDES for c in grf_columns(s) if c not in table]
        if missing:
            raise ValueError(f"load table lacks columns {missing}")
        return cls(
            time_s=table["time_s"].to_numpy(float),
            force_N={s: column_stack(table, [f"{s}_grf_{a}_N" for a in "xyz"]) for s in SIDES},
            cop_m={s: column_stack(table, [f"{s}_cop_{a}_m" for a in "xyz"]) for s in SIDES},
            free_moment_Nm={s: table[f"{s}_free_moment_Nm"].to_numpy(float) for s in SIDES},
            contact={s: table[f"{s}_contact"].to_numpy(bool) for s in SIDES},
        )

    @classmethod
    def zero(cls, time_s: np.ndarray) -> FootLoads:
        """No load on either foot (flight)."""
        n = len(time_s)
        return cls(
            np.asarray(time_s, float),
            {s: np.zeros((n, 3)) for s in SIDES},
            {s: np.zeros((n, 3)) for s in SIDES},
            {s: np.zeros(n) for s in SIDES},
            {s: np.zeros(n, bool) for s in SIDES},
        )

    def at(self, t: float) -> dict[str, tuple[np.ndarray, np.ndarray, float]]:
        """Linear interpolation in time: side -> (force (3,), cop (3,), free moment)."""
        out = {}
        for s in SIDES:
            f = np.array([np.interp(t, self.time_s, self.force_N[s][:, k]) for k in range(3)])
            p = np.array([np.interp(t, self.time_s, self.cop_m[s][:, k]) for k in range(3)])
            out[s] = (f, p, float(np.interp(t, self.time_s, self.free_moment_Nm[s])))
        return out

    def moment_about(self, side: str, point: np.ndarray) -> np.ndarray:
        """Moment (N, 3) of one foot's load about ``point`` ((3,) or (N, 3), world, m)."""
        r = self.cop_m[side] - np.asarray(point, float)
        moment = np.cross(r, self.force_N[side])
        moment[:, 2] += self.free_moment_Nm[side]
        return moment

    def to_table(self) -> pd.DataFrame:
        """The per-foot columns of grf.parquet (with ``time_s`` first)."""
        return pd.DataFrame(self.columns())

    def columns(self) -> dict[str, np.ndarray]:
        """:meth:`to_table`'s columns, in its order, as arrays."""
        out = {"time_s": self.time_s}
        for s in SIDES:
            for k, a in enumerate("xyz"):
                out[f"{s}_grf_{a}_N"] = self.force_N[s][:, k]
            for k, a in enumerate("xyz"):
                out[f"{s}_cop_{a}_m"] = self.cop_m[s][:, k]
            out[f"{s}_free_moment_Nm"] = self.free_moment_Nm[s]
            out[f"{s}_contact"] = self.contact[s]
        return out


#: Loads below this vertical force (fraction of body weight) after the bandwidth match carry
#: no COP and are set to zero (the COP of a near-zero force is undefined).
MATCHED_MIN_FZ_BW = 0.01


def load_bandwidth(smoothing_info: dict, already_matched: str | None = None) -> dict:
    """How the loads are brought to the kinematics' bandwidth before inverse dynamics and
    simulation (Kristianslund et al. 2012: forces and segment kinematics filtered alike, so
    no impact artefact appears where a sharp force meets smoothed segment accelerations).

    ``smoothing_info``: what the kinematics stage recorded. The loads get the same filter:
    the zero-lag Butterworth of the same cutoff and order, or the same weighted moving
    average; for a GCV spline or no smoothing there is no equivalent filter, and the loads
    are used as estimated (``method: none`` with the reason). ``already_matched``: a reason
    the loads already have that bandwidth (a measured force filtered when read).
    """
    method = smoothing_info.get("method")
    if already_matched:
        return {"method": "none", "reason": already_matched}
    if method == "butterworth":
        return {
            "method": "butterworth",
            "cutoff_hz": float(smoothing_info["butterworth_cutoff_hz"]),
            "order": int(smoothing_info["butterworth_order"]),
        }
    if method == "wma":
        return {
            "method": "wma",
            "window_s": float(smoothing_info["wma_window_s"]),
            "weights": str(smoothing_info["wma_weights"]),
        }
    return {
        "method": "none",
        "reason": f"the kinematics smoothing {method!r} has no equivalent load filter",
    }


def matched_load_table(table: pd.DataFrame, bandwidth: dict, body_weight_N: float) -> pd.DataFrame:
    """``table`` (grf.parquet) with each foot's load filtered as :func:`load_bandwidth` says.

    Each foot's force and moment about the world origin are filtered (so the COP is never
    averaged where the force is small) and turned back into COP and free moment; where the
    filtered vertical force is below ``MATCHED_MIN_FZ_BW`` body weights the load is zero and
    the foot is not in contact. The totals ``grf_{x,y,z}_N`` follow; other columns are kept.
    """
    loads = matched_loads(table, bandwidth, body_weight_N)
    result = table.copy()
    if loads is None:
        return result
    matched = with_totals(loads.to_table())
    for col in matched.columns:
        if col in result.columns and col != "time_s":
            result[col] = matched[col].to_numpy()
    return result


def matched_loads(table: pd.DataFrame, bandwidth: dict, body_weight_N: float) -> FootLoads | None:
    """The loads of :func:`matched_load_table` as :class:`FootLoads` (no table built); None
    when ``bandwidth`` filters nothing."""
    if bandwidth.get("method", "none") == "none":
        return None
    from ..estimation.smoothing import (
        butterworth_zero_lag,
        weighted_moving_average,
        window_samples_from_seconds,
    )

    t = table["time_s"].to_numpy(float)
    rate = 1.0 / float(np.median(np.diff(t)))
    if bandwidth["method"] == "butterworth":

        def filt(sig):
            return butterworth_zero_lag(sig, rate, bandwidth["cutoff_hz"], bandwidth["order"])
    elif bandwidth["method"] == "wma":
        width = window_samples_from_seconds(bandwidth["window_s"], rate)

        def filt(sig):
            return weighted_moving_average(sig, width, bandwidth["weights"])
    else:
        raise ValueError(f"unknown load bandwidth method {bandwidth['method']!r}")
    out_f, out_m, height = filtered_wrenches(table, filt)
    return wrench_loads(t, out_f, out_m, height, MATCHED_MIN_FZ_BW * body_weight_N)


# --------------------------------------------------------------------------------------------
# Wrench <-> centre of pressure
# --------------------------------------------------------------------------------------------


def moment_about_origin(force: np.ndarray, point: np.ndarray, torque: np.ndarray) -> np.ndarray:
    """``M0 = p x F + T`` (N, 3)."""
    return np.cross(point, force) + torque


def centre_of_pressure(
    force: np.ndarray, moment0: np.ndarray, height_m: np.ndarray | float, threshold_N: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """COP (N, 3) on the plane z = height and free moment (N,) of the wrench (F, M0 about the
    origin); and the contact mask (Fz > threshold). Both are zero without contact."""
    force = np.asarray(force, float)
    m = np.asarray(moment0, float)
    h = np.broadcast_to(np.asarray(height_m, float), force.shape[:1])
    on = force[:, 2] > threshold_N
    cop = np.zeros_like(force)
    free = np.zeros(len(force))
    fz = np.where(on, force[:, 2], 1.0)
    cop[:, 0] = (h * force[:, 0] - m[:, 1]) / fz
    cop[:, 1] = (m[:, 0] + h * force[:, 1]) / fz
    cop[:, 2] = h
    free = m[:, 2] - (cop[:, 0] * force[:, 1] - cop[:, 1] * force[:, 0])
    cop[~on] = 0.0
    free[~on] = 0.0
    return cop, free, on


def wrench_loads(
    time_s: np.ndarray,
    force: dict[str, np.ndarray],
    moment0: dict[str, np.ndarray],
    height: dict[str, np.ndarray],
    threshold_N: float | None = None,
) -> FootLoads:
    """Each foot's load (COP, free moment, contact) from its force and moment about the
    origin (world frame); below ``threshold_N`` of vertical force the foot is unloaded."""
    if threshold_N is None:
        threshold_N = configured("grf", "contact_threshold_N")
    forces, cops, frees, contact = {}, {}, {}, {}
    for side in SIDES:
        f = np.asarray(force[side], float).copy()
        cops[side], frees[side], contact[side] = centre_of_pressure(
            f, moment0[side], height[side], threshold_N
        )
        f[~contact[side]] = 0.0
        forces[side] = f
    return FootLoads(np.asarray(time_s, float), forces, cops, frees, contact)


def load_table(
    time_s: np.ndarray,
    force: dict[str, np.ndarray],
    moment0: dict[str, np.ndarray],
    height: dict[str, np.ndarray],
    threshold_N: float | None = None,
) -> pd.DataFrame:
    """A load table (:meth:`FootLoads.to_table` and the totals ``grf_{x,y,z}_N``) from each
    foot's force and moment about the origin (world frame): :func:`wrench_loads`."""
    if threshold_N is None:
        threshold_N = configured("grf", "contact_threshold_N")
    return with_totals(wrench_loads(time_s, force, moment0, height, threshold_N).to_table())


def _wrenches(table: pd.DataFrame) -> tuple[dict, dict, dict]:
    force, moment, height = {}, {}, {}
    for side in SIDES:
        # force (3), COP (3), free moment, contact
        cols = [f"{side}_grf_{a}_N" for a in "xyz"] + [f"{side}_cop_{a}_m" for a in "xyz"]
        values = column_stack(table, [*cols, f"{side}_free_moment_Nm"])
        f, p = values[:, :3], values[:, 3:6]
        t = np.zeros_like(f)
        t[:, 2] = values[:, 6]
        force[side], moment[side] = f, moment_about_origin(f, p, t)
        on = table[f"{side}_contact"].to_numpy(bool)
        height[side] = float(np.median(p[on, 2])) if on.any() else 0.0
    return force, moment, height


def filtered_wrenches(table: pd.DataFrame, filt) -> tuple[dict, dict, dict]:
    """Each foot's force and moment about the origin (N, 3) with ``filt`` applied to the six
    columns together ((N, 6) -> (N, 6)), and the contact height per foot (see
    :func:`load_table`): filtering the wrench, not the COP, keeps the COP defined where the
    force is small."""
    force, moment, height = _wrenches(table)
    out_f, out_m = {}, {}
    for side in SIDES:
        sig = filt(np.concatenate([force[side], moment[side]], axis=1))
        out_f[side], out_m[side] = sig[:, :3], sig[:, 3:]
    return out_f, out_m, height
