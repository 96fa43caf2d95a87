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
    "post_takeoff_s": (
        0.05,
        "the record ends at least 50 ms after the last take-off (designs that end in flight)",
    ),
    "other_foot_clearance_m": (
        0.005,
        "the other foot stays at least 5 mm above the floor while no load acts on it (over the "
        "whole record without a second contact; more than 30 ms from its contact with one), "
        "so it does not touch or pierce the ground unloaded",
    ),
    "sole_penetration_m": (
        0.001,
        "no sole point of either foot goes more than 1 mm below the floor (a pitched foot "
        "rests on its heel's or toe's edge, a flat one on its whole sole)",
    ),
    "end_com_speed_m_s": (
        0.1,
        "a landing that ends standing (stick) ends with the COM at rest within 0.1 m/s",
    ),
    "end_vertical_grf_bw": (
        0.1,
        "a landing that ends standing carries its body weight at the end of the record "
        "(|sum of Fz / BW - 1| <= 0.1)",
    ),
}
#: Checks whose value must reach the limit (the others must stay below it).
_AT_LEAST = ("pre_ic_s", "post_takeoff_s", "other_foot_clearance_m")
#: Checks of designs that end in flight, and of designs that end standing.
_FLIGHT_END = ("post_takeoff_s",)
_STANDING_END = ("end_com_speed_m_s", "end_vertical_grf_bw")
#: A foot's clearance is checked this far from its contact (s).
CLEARANCE_GUARD_S = 0.03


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
    cols: dict[str, np.ndarray] = {"time_s": m.time_s}
    # Outside a foot's designed contact no contact exists: its wrench is zero there by
    # construction (what Newton-Euler gives from the solved motion in flight is the
    # integration's round-off, below 1e-6 N; it shows up as the truth's root residual).
    for foot in cv.SIDES:
        ft = loads.feet[foot]
        on = ft.in_contact
        # The complete wrench: its moment about the world origin (a plate's own moment output).
        plate_moment = ft.moment_com_Nm + np.cross(loads.com_m, ft.force_N)
        force = np.where(on[:, None], ft.force_N, 0.0)
        cop = np.where(on[:, None], ft.cop_m, np.nan)
        free = np.where(on, ft.free_moment_Nm, 0.0)
        moment_o = np.where(on[:, None], plate_moment, 0.0)
        for i, a in enumerate("xyz"):
            cols[f"{foot}_grf_{a}_N"] = force[:, i]
        for i, a in enumerate("xyz"):
            cols[f"{foot}_cop_{a}_m"] = cop[:, i]
        cols[f"{foot}_free_moment_Nm"] = free
        for i, a in enumerate("xyz"):
            cols[f"{foot}_plate_moment_{a}_Nm"] = moment_o[:, i]
        cols[f"{foot}_contact"] = ft.contact.copy()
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
    """Where the injured foot is in its designed contact (N,) bool."""
    return truth.motion.in_contact(truth.side)


def ends_in_contact(truth: Truth) -> bool:
    """Whether a foot is still down at the end of the record (a stick landing)."""
    last = truth.motion.time_s[-1]
    return any(end >= last - 1e-9 for _, end in truth.motion.contacts.values())


def table1_summary(truth: Truth) -> dict:
    """The reference paper's Table 1 quantities over the stance of the injured foot (knee
    angle ranges in degrees, the largest vertical GRF and the AP (anterior +) and ML (medial
    +) forces at its time, the injured foot's own force), plus the stance's timing, impulse
    and heading change (to the injured foot's take-off, or the record's end), and the other
    foot's contact times where it has one."""
    side = truth.side
    st = stance_mask(truth)
    t = truth.motion.time_s
    force = truth.loads.feet[side].force_N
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
    other = "left" if side == "right" else "right"
    if other in truth.motion.contacts:
        start, end = truth.motion.contacts[other]
        out["other_foot_touchdown_s"] = float(start)
        out["other_foot_liftoff_s"] = float(end)
        out["other_foot_max_vertical_grf_BW"] = float(
            truth.loads.feet[other].force_N[:, 2].max() / (mass * G_M_S2)
        )
    out["ends_in_contact"] = ends_in_contact(truth)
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


def sole_heights(truth: Truth) -> dict:
    """Side -> height (N,) of the lowest sole point of each foot over the record (m)."""
    from ..physics.engines import load_model_text
    from ..physics.sole import SOLE_POINTS, sole_trajectories

    mj, _, cmap = load_model_text(truth.body.mjcf)
    sole, _, _ = sole_trajectories(mj, cmap, truth.motion.q)
    return {s: np.min([sole[s][p][:, 2] for p in SOLE_POINTS], axis=0) for s in cv.SIDES}


def other_foot_clearance_m(truth: Truth, heights: dict | None = None) -> float:
    """Lowest height (m) of the sole points of the other foot while no load acts on it: the
    whole record without a second contact, else more than :data:`CLEARANCE_GUARD_S` from
    its contact."""
    heights = sole_heights(truth) if heights is None else heights
    other = "left" if truth.side == "right" else "right"
    t = truth.motion.time_s
    free = np.ones(len(t), bool)
    if other in truth.motion.contacts:
        start, end = truth.motion.contacts[other]
        free = (t < start - CLEARANCE_GUARD_S) | (t > end + CLEARANCE_GUARD_S)
    return float(heights[other][free].min()) if free.any() else np.inf


def _contact_values(truth: Truth) -> dict:
    """Free moment and friction ratios over both feet where loaded, and the end state."""
    bw = truth.mass_kg * G_M_S2
    free_ratio, friction = 0.0, 0.0
    for foot in truth.loads.feet.values():
        fz = foot.force_N[:, 2]
        loaded = foot.in_contact & (fz > COP_MIN_FZ_BW * bw)
        if not loaded.any():
            continue
        horizontal = np.hypot(foot.force_N[:, 0], foot.force_N[:, 1])
        free_ratio = max(
            free_ratio, float(np.max(np.abs(foot.free_moment_Nm[loaded]) / fz[loaded]))
        )
        friction = max(friction, float(np.max(horizontal[loaded] / fz[loaded])))
    fz_end = sum(f.force_N[-1, 2] for f in truth.loads.feet.values() if f.in_contact[-1])
    return {
        "free_moment_per_fz_m": free_ratio,
        "friction_ratio": friction,
        "end_com_speed_m_s": float(np.linalg.norm(truth.loads.com_m_s[-1])),
        "end_vertical_grf_bw": float(abs(fz_end / bw - 1.0)),
    }


def realism_checks(truth: Truth) -> list[dict]:
    """One row per limit of :data:`LIMITS` that applies to the design (the end-state checks
    of a landing that ends standing, or the post-take-off time of one that ends in flight):
    value, limit, pass."""
    heights = sole_heights(truth)
    last_off = max(end for _, end in truth.motion.contacts.values())
    values = {
        **_contact_values(truth),
        **external_moment_peaks(truth),
        "pre_ic_s": float(truth.motion.ic_s - truth.motion.time_s[0]),
        "post_takeoff_s": float(truth.motion.time_s[-1] - last_off),
        "other_foot_clearance_m": other_foot_clearance_m(truth, heights),
        "sole_penetration_m": float(max(0.0, -min(h.min() for h in heights.values()))),
    }
    skip = _FLIGHT_END if ends_in_contact(truth) else _STANDING_END
    rows = []
    for key, (limit, source) in LIMITS.items():
        if key in skip:
            continue
        value = values[key]
        if isinstance(limit, tuple):
            ok = limit[0] <= value <= limit[1]
        elif key in _AT_LEAST:
            ok = value >= limit - 1e-9
        else:
            ok = value <= limit
        rows.append({"check": key, "value": value, "limit": limit, "pass": bool(ok),
                     "source": source})  # fmt: skip
    return rows
