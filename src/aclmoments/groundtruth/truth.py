"""A ground-truth case: the solved motion, its loads, their summary and the checks they pass.

:func:`make_truth` builds the truth body of a design, solves its motion and derives its loads.
:func:`truth_table` lays them out as ``truth.parquet`` (1 kHz, the time base of the pose files
made from it), :func:`table1_summary` gives the reference paper's Table 1 quantities and
:func:`realism_checks` the limits of physiological contact and loads (:data:`LIMITS`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import conventions as cv
from .body import TruthBody, truth_body
from .design import Design
from .motion import Motion
from .plate import COP_MIN_FZ_BW, TruthLoads, truth_loads
from .solver import solve_motion

G_M_S2 = cv.G_M_S2

#: Limits of a truth's loads, with their sources. Peaks are over 0-150 ms after IC, moments
#: external (the load on the joint; ``-`` the generalised force), per body mass.
LIMITS = {
    "free_moment_per_fz_m": (
        0.005,
        "free moment of a shoe on a force plate |Tz| <= 0.005 m x Fz (the issue's bound; shod "
        "cutting and landing show free moments of some 5-20 N m)",
    ),
    "friction_ratio": (1.0, "horizontal over vertical force in stance (Coulomb, mu <= 1.0)"),
    "knee_extension_Nm_kg": (
        4.0,
        "peak internal knee extension moment in cutting and landing, about 2-3.5 N m/kg "
        "(e.g. Besier et al. 2001, Med Sci Sports Exerc 33:1168; Kristianslund et al. 2012, "
        "J Biomech 45:666)",
    ),
    "knee_abduction_ext_Nm_kg": (
        (0.3, 2.0),
        "peak external knee abduction (valgus) moment in cutting, about 0.3-1.5 N m/kg "
        "(Besier et al. 2001; Kristianslund et al. 2012; Hewett et al. 2005, Am J Sports Med "
        "33:492 for landings)",
    ),
    "knee_rotation_Nm_kg": (0.6, "peak knee axial moment, |M| <= 0.6 N m/kg (Besier 2001)"),
    "ankle_plantarflexion_Nm_kg": (
        3.5,
        "peak internal ankle plantarflexion moment in running and cutting, <= 3.5 N m/kg "
        "(e.g. Hamner and Delp 2013, J Biomech 46:780)",
    ),
    "ankle_rotation_Nm_kg": (0.5, "peak ankle axial moment, |M| <= 0.5 N m/kg"),
    "pre_ic_s": (0.1, "the record starts at least 100 ms before IC"),
    "post_takeoff_s": (0.05, "the record ends at least 50 ms after take-off"),
    "other_foot_clearance_m": (
        0.005,
        "the foot without contact stays at least 5 mm above the floor over the whole record "
        "(no load acts on it, so it must not touch or pierce the ground)",
    ),
}


@dataclass(frozen=True, eq=False)
class Truth:
    """A solved design: its body, motion and loads."""

    design: Design
    body: TruthBody
    motion: Motion
    loads: TruthLoads

    @property
    def side(self) -> str:
        return self.design.injured_side

    @property
    def mass_kg(self) -> float:
        return self.body.mass_kg

    def column(self, coord: str) -> np.ndarray:
        return self.motion.q[:, cv.COORDINATES.index(coord)]

    def moment(self, coord: str) -> np.ndarray:
        """Generalised force of a hinge (internal moment, N m)."""
        return self.loads.tau_Nm[:, cv.COORDINATES.index(coord)]


def make_truth(design: Design) -> Truth:
    body = truth_body(
        body_mass_kg=design.body_mass_kg,
        height_m=design.height_m,
        sex=design.sex,
        mass_mismatch_percent=design.mass_mismatch_percent,
        length_mismatch_m=design.length_mismatch_m,
        seed=design.body_seed,
        name=design.name,
    )
    motion = solve_motion(design, body)
    return Truth(design, body, motion, truth_loads(motion, body, design.injured_side))


def coordinate_column(coord: str, suffix: str = "") -> str:
    return f"{coord}_{cv.coordinate_unit(coord)}{suffix}"


def truth_table(truth: Truth) -> pd.DataFrame:
    """The truth as a wide table (see the README's ground-truth section for the columns)."""
    m, loads = truth.motion, truth.loads
    side = truth.side
    n = len(m.time_s)
    cols: dict[str, np.ndarray] = {"time_s": m.time_s}
    # Outside the stance no contact exists: the contact wrench is zero there by construction
    # (what Newton-Euler gives from the solved motion is the integration's round-off, below
    # 1e-6 N; it shows up as the truth's root residual).
    stance = stance_mask(truth)
    # The complete wrench: its moment about the world origin (a plate's own moment output).
    plate_moment = loads.moment_com_Nm + np.cross(loads.com_m, loads.force_N)
    for foot in cv.SIDES:
        on = foot == side
        force = np.where(stance[:, None], loads.force_N, 0.0) if on else np.zeros((n, 3))
        cop = np.where(stance[:, None], loads.cop_m, np.nan) if on else np.full((n, 3), np.nan)
        free = np.where(stance, loads.free_moment_Nm, 0.0) if on else np.zeros(n)
        moment_o = np.where(stance[:, None], plate_moment, 0.0) if on else np.zeros((n, 3))
        for i, a in enumerate("xyz"):
            cols[f"{foot}_grf_{a}_N"] = force[:, i]
        for i, a in enumerate("xyz"):
            cols[f"{foot}_cop_{a}_m"] = cop[:, i]
        cols[f"{foot}_free_moment_Nm"] = free
        for i, a in enumerate("xyz"):
            cols[f"{foot}_plate_moment_{a}_Nm"] = moment_o[:, i]
        cols[f"{foot}_contact"] = (loads.contact & stance) if on else np.zeros(n, bool)
    for a in "xyz":
        cols[f"grf_{a}_N"] = cols[f"left_grf_{a}_N"] + cols[f"right_grf_{a}_N"]
    for k, coord in enumerate(cv.COORDINATES):
        if coord in cv.ROOT_TRANSLATIONS or coord in dict(cv.ROOT_ROTATIONS):
            continue
        cols[f"{coord}_Nm"] = loads.tau_Nm[:, k]
    for i, a in enumerate("xyz"):
        cols[f"com_{a}_m"] = loads.com_m[:, i]
        cols[f"com_{a}_m_s"] = loads.com_m_s[:, i]
        cols[f"com_{a}_m_s2"] = loads.com_m_s2[:, i]
    for i, a in enumerate("xyz"):
        cols[f"angular_momentum_rate_{a}_Nm"] = loads.moment_com_Nm[:, i]
    for k, coord in enumerate(cv.COORDINATES):
        cols[coordinate_column(coord)] = m.q[:, k]
        cols[coordinate_column(coord, "_s")] = m.v[:, k]
        cols[coordinate_column(coord, "_s2")] = m.a[:, k]
    return pd.DataFrame(cols)


def heading(truth: Truth) -> tuple[np.ndarray, np.ndarray]:
    """Anterior and medial unit vectors (3,) of the heading frame at IC (the COM's horizontal
    velocity at IC; medial from the injured foot toward the midline)."""
    k = int(np.searchsorted(truth.motion.time_s, truth.motion.ic_s - 1e-9))
    vel = truth.loads.com_m_s[k]
    anterior = np.array([vel[0], vel[1], 0.0])
    anterior /= np.linalg.norm(anterior)
    left = np.cross([0.0, 0.0, 1.0], anterior)
    return anterior, (left if truth.side == "right" else -left)


def stance_mask(truth: Truth) -> np.ndarray:
    t = truth.motion.time_s
    return (t >= truth.motion.ic_s - 1e-9) & (t <= truth.motion.takeoff_s + 1e-9)


def table1_summary(truth: Truth) -> dict:
    """The reference paper's Table 1 quantities over the stance of the injured foot (knee
    angle ranges in degrees, the largest vertical GRF and the AP (anterior +) and ML (medial
    +) forces at its time), plus the stance's timing, impulse and heading change."""
    side = truth.side
    st = stance_mask(truth)
    t = truth.motion.time_s
    force = truth.loads.force_N
    anterior, medial = heading(truth)
    k = int(np.argmax(np.where(st, force[:, 2], -np.inf)))
    mass = truth.mass_kg
    v_ic = truth.loads.com_m_s[np.flatnonzero(st)[0]]
    v_to = truth.loads.com_m_s[np.flatnonzero(st)[-1]]
    turn = np.arctan2(v_to[:2] @ medial[:2], v_to[:2] @ anterior[:2])
    out = {
        "ic_time_s": float(truth.motion.ic_s),
        "takeoff_time_s": float(truth.motion.takeoff_s),
        "contact_duration_s": float(truth.motion.takeoff_s - truth.motion.ic_s),
        "max_vertical_grf_N": float(force[k, 2]),
        "max_vertical_grf_BW": float(force[k, 2] / (mass * G_M_S2)),
        "time_of_max_from_ic_s": float(t[k] - truth.motion.ic_s),
        "ap_grf_at_max_N": float(force[k] @ anterior),
        "ml_grf_at_max_N": float(force[k] @ medial),
        "vertical_impulse_N_s": float(np.trapezoid(force[st, 2], t[st])),
        "com_speed_ic_m_s": float(np.linalg.norm(v_ic[:2])),
        "com_speed_takeoff_m_s": float(np.linalg.norm(v_to[:2])),
        "heading_change_deg": float(np.rad2deg(turn)),
    }
    for axis in ("flexion", "valgus", "int_rotation"):
        angle = np.rad2deg(truth.column(f"{side}_knee_{axis}")[st])
        out[f"knee_{axis}_min_deg"] = float(angle.min())
        out[f"knee_{axis}_max_deg"] = float(angle.max())
    return out


def external_moment_peaks(truth: Truth, window_s=(0.0, 0.15)) -> dict:
    """Peaks of the external knee and ankle moments (N m/kg) over ``window_s`` after IC:
    largest positive value for the one-sided quantities, largest magnitude otherwise."""
    t = truth.motion.time_s - truth.motion.ic_s
    w = (t >= window_s[0] - 1e-9) & (t <= window_s[1] + 1e-9)
    side, mass = truth.side, truth.mass_kg

    def ext(axis: str) -> np.ndarray:
        return -truth.moment(f"{side}_{axis}")[w] / mass

    return {
        # Internal extensor moment = external flexion moment = -(flexion generalised force).
        "knee_extension_Nm_kg": float(ext("knee_flexion").max()),
        "knee_abduction_ext_Nm_kg": float(ext("knee_valgus").max()),
        "knee_rotation_Nm_kg": float(np.abs(ext("knee_int_rotation")).max()),
        "ankle_plantarflexion_Nm_kg": float(ext("ankle_dorsiflexion").max()),
        "ankle_rotation_Nm_kg": float(np.abs(ext("ankle_int_rotation")).max()),
    }


def other_foot_clearance_m(truth: Truth) -> float:
    """Lowest height (m) of the sole points of the foot without contact over the record."""
    from ..physics.engines import load_model_text
    from ..physics.sole import SOLE_POINTS, sole_trajectories

    mj, _, cmap = load_model_text(truth.body.mjcf)
    sole, _, _ = sole_trajectories(mj, cmap, truth.motion.q)
    other = "left" if truth.side == "right" else "right"
    return float(np.min([sole[other][p][:, 2] for p in SOLE_POINTS]))


def realism_checks(truth: Truth) -> list[dict]:
    """One row per limit of :data:`LIMITS`: value, limit, pass."""
    loads = truth.loads
    st = stance_mask(truth)
    bw = truth.mass_kg * G_M_S2
    fz = loads.force_N[:, 2]
    loaded = st & (fz > COP_MIN_FZ_BW * bw)
    horizontal = np.hypot(loads.force_N[:, 0], loads.force_N[:, 1])
    values = {
        "free_moment_per_fz_m": float(np.max(np.abs(loads.free_moment_Nm[loaded]) / fz[loaded])),
        "friction_ratio": float(np.max(horizontal[loaded] / fz[loaded])),
        **external_moment_peaks(truth),
        "pre_ic_s": float(truth.motion.ic_s - truth.motion.time_s[0]),
        "post_takeoff_s": float(truth.motion.time_s[-1] - truth.motion.takeoff_s),
        "other_foot_clearance_m": other_foot_clearance_m(truth),
    }
    rows = []
    for key, (limit, source) in LIMITS.items():
        value = values[key]
        if isinstance(limit, tuple):
            ok = limit[0] <= value <= limit[1]
        elif key in ("pre_ic_s", "post_takeoff_s", "other_foot_clearance_m"):
            ok = value >= limit - 1e-9
        else:
            ok = value <= limit
        rows.append({"check": key, "value": value, "limit": limit, "pass": bool(ok),
                     "source": source})  # fmt: skip
    return rows
