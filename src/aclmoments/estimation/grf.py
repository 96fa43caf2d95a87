"""Ground reaction force and centre of pressure from whole-body kinematics (Newton's second law).

Total force
    ``estimator: consistent`` (default): :func:`consistent_grf`, a fit of the COM of the raw
    pose frames under the laws of motion (ballistic in flight, ``F_z >= 0``, no step at IC),
    its roughness weight configured or chosen by generalised cross-validation, relieved over
    the first ``consistent_impact_s`` of each contact (the impact transient), and the
    horizontal force drawn toward the lean prior (a force from the support point through the
    COM) with ``lean_weight``; the injured foot's stance ends by force and height, refined on
    the fitted force, or (``takeoff: fit``, and wherever force and height leave the stance
    open to the end of the record) where the COM path turns ballistic
    (:func:`consistent_takeoff`).
    ``estimator: newton_filtered`` (the paper's):
    ``F = M (a_G - g)`` with the whole-body COM acceleration ``a_G`` and ``g = (0, 0, -9.81)``
    m/s^2. In flight the same expression is the kinematic error (a perfect flight phase gives
    zero); it is reported by :func:`flight_check`, and the force applied in flight is zero.

Contact phases
    Per foot, from its four sole points (heel, toe, medial and lateral forefoot): the foot is in
    contact where at least one of them is both within ``height_threshold_m`` of the ground and
    slower than ``speed_threshold_m_s`` (a heel strike touches with the heel, a push-off ends
    on the toe); contact intervals shorter than ``min_contact_s`` are dropped, gaps shorter than
    ``min_gap_s`` filled. The ground height is ``ground_height_m`` or, when not given, the
    ``GROUND_PERCENTILE`` th percentile over the trial of the lowest sole point of both feet.
    For the injured foot, a given initial contact (IC) time starts its first contact and a given end
    time ends it (else the end is detected: while the other foot is down or about to land, only
    where the injured foot leaves the ground, :func:`takeoff_candidates`; a force-rule end that
    the foot's next contact disputes before the other foot lands is searched on the fit,
    :func:`aclmoments.estimation.stance.force_end_disputed`). IC is the start of the injured
    foot's first contact. IC is known to a pose frame (the first frame with the foot down), so
    the stance starts ``ic_lead_frames`` pose frames before it: the contact began after the
    last frame seen in flight, and the consistent fit places the onset of force inside that
    interval. Times after IC stay relative to the given IC.

Double support
    ``double_support: contact_points`` (the workflow's default): the total force is split per
    instant over the sole points of both feet by non-negative least squares, each point's
    force inside its friction pyramid, balancing the rate of angular momentum to its flight
    noise, a point taking load by its height above the lowest sole point in contact
    (:func:`aclmoments.estimation.contact_points.split_over_sole_points`), each loaded foot's
    COP held to the ``foot_point`` heel-to-toe progression with SD ``contact_cop_prior_sd_m``
    where the angular momentum does not decide it; each foot's COP and free moment come from
    its points' forces.
    ``double_support: lever``: each foot's weight is its contact
    envelope (rising and falling over ``share_ramp_s`` at the ends of its contact) over its
    horizontal distance to the COM, and its share of the total force is its weight over the
    sum: the lever rule of a body on two supports, entered and left without a step. A swing
    foot that passes near the ground far from the COM takes little.
    ``double_support: ramp``: over each double-support interval the share of the foot that
    was in contact before falls from 1 to 0 and the other foot's share rises from 0 to 1
    (both shares 0.5 if both feet touched down together); a foot that touches down briefly
    while the other stays takes a share rising and falling as ``0.5 sin(pi s)``.
    Both in :func:`share_forces`; samples are flagged ``double_support``.

Centre of pressure and free moment (per case)
    The COP lies at the height of the contact's ground: the lowest height the foot's sole
    reaches during that contact interval.
    ``foot_point``: the COP moves from a point of the heel-to-toe line at
    ``cop_start_fraction`` to one at ``cop_end_fraction`` (0 = heel, 1 = toe), linearly in time
    over each contact interval; no free moment. As the prior of the other methods a contact
    open at the record's end bears at mid-sole and one begun with the heel ``forefoot_lift_m``
    up on the forefoot until the heel is down (:func:`progression_prior`).
    ``angular_momentum`` (the workflow's default): in single support the COP on the ground
    plane and the free moment solve ``dH_G/dt = (r_cop - r_G) x F + T e_z`` (three equations,
    three unknowns); when the vertical force is below ``min_vertical_force_bw`` body weights
    the method falls back to ``foot_point`` (flag ``cop_fallback``). The COP is then kept
    inside the foot's support region (the quadrilateral of its sole points projected on the
    ground): outside it is moved to the nearest point of the region (flag
    ``cop_bound_active``). With ``cop_offset_order`` (the default, 2) the COP path of each
    contact is the ``foot_point`` progression plus a polynomial offset in time fitted to the
    angular-momentum COP over the contact (:func:`fit_cop_offset`; precision ``F_z^2`` over
    the noise of ``dH_G/dt`` squared, that noise measured in flight, where the rate is zero:
    :func:`flight_hdot_noise`; prior SD ``cop_offset_prior_sd_m`` on each coefficient), then
    kept inside the support region. With ``cop_offset_order: null`` and ``cop_prior_sd_m >
    0`` it is instead averaged per sample with the ``foot_point`` COP by precision
    (:func:`fuse_cop`). Either way a noisy pose leans on the foot point and a clean one on
    the balance of angular momentum; without flight samples to measure the noise, the
    angular-momentum COP stands alone. The free moment is recomputed with that
    COP and kept within ``free_moment_limit_m F_z`` (the torsional friction of a sole; flag
    ``free_moment_clipped``). Double support uses ``foot_point`` for each foot (with the
    ``lever`` and ``ramp`` rules; ``contact_points`` solves the COPs with the split).
    ``contact_points``: the split over the sole points in single support too.
    ``sole_weighted``: the mean of the sole points weighted by nearness to the ground and
    rest (:func:`cop_sole_weighted`); no free moment.

Heading frame
    Vertical is world z; anterior the horizontal COM velocity direction at IC (the mean
    horizontal COM velocity when the case has no IC); medial points from the injured foot
    toward the midline: ``e_z x anterior`` (the body's left) for a right injured leg, its
    opposite for a left one.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..columns import column_stack
from ..conventions import G_M_S2
from ..physics.loads import SIDES, FootLoads, intervals
from ..physics.sole import SOLE_POINTS, lowest_sole_height
from .consistent_fit import (  # noqa: F401 (the fit's names, importable from here)
    GCV_GRID,
    NORMAL_EQUATIONS_MIN_WEIGHT,
    _penalised_solve,
    consistent_grf,
    consistent_takeoff,
    gcv_smoothing,
)
from .contact import (  # noqa: F401 (the contact phases' names, importable from here)
    GROUND_PERCENTILE,
    GROUND_STANCE_S,
    clean_mask,
    contact_phases,
    detect_contact,
    refine_stance_end,
    stance_end,
)
from .cop import (  # noqa: F401 (the COP methods' names, importable from here)
    MIN_FLIGHT_SAMPLES,
    clamp_to_support,
    contact_ground_heights,
    cop_angular_momentum,
    cop_foot_point,
    cop_sole_weighted,
    fit_cop_offset,
    flight_hdot_noise,
    flight_hdot_noise_axes,
    forefoot_landing_times,
    fuse_cop,
    progression_prior,
    runs_within,
)
from .force_sharing import (  # noqa: F401 (the force sharing's names, importable from here)
    LEVER_MIN_DISTANCE_M,
    contact_envelope,
    foot_midpoints,
    friction_clip,
    share_forces,
    support_point,
)
from .grf_settings import GrfSettings
from .stance import (  # noqa: F401 (the stance's names, importable from here)
    NEXT_STEP_GAP_S,
    TAKEOFF_COARSE,
    consistent_total,
    lead_stance,
    takeoff_candidates,
)

GRAVITY = cv.GRAVITY_M_S2
log = logging.getLogger(__name__)
#: GRF estimators: the paper's M (a_G - g) of the filtered kinematics, and the dynamically
#: consistent fit of the COM trajectory (:func:`consistent_grf`).
ESTIMATORS = ("newton_filtered", "consistent")
COP_METHODS = ("foot_point", "angular_momentum", "sole_weighted", "contact_points")
#: How double support shares the total force (:func:`share_forces`).
DOUBLE_SUPPORT_RULES = ("contact_points", "lever", "ramp")
#: The split over the sole points flags a sample as friction-limited where it leaves more
#: than this much of the total force (body weights) uncarried.
FRICTION_RESIDUAL_BW = 1e-3


# --------------------------------------------------------------------------------------------
# Forces
# --------------------------------------------------------------------------------------------


def total_grf(mass_kg: float, com_acc_m_s2: np.ndarray) -> np.ndarray:
    """``M (a_G - g)`` (N, 3), newtons, world frame."""
    return mass_kg * (np.asarray(com_acc_m_s2, float) - GRAVITY)


def heading_frame(
    com_vel_m_s: np.ndarray, ic_index: int | None, injured_side: str
) -> tuple[np.ndarray, np.ndarray, str]:
    """Unit anterior and medial vectors (3,) of the heading frame, and how anterior was set."""
    horizontal = com_vel_m_s[:, :2]
    if ic_index is not None:
        v, source = horizontal[ic_index], "COM velocity at IC"
    else:
        v, source = horizontal.mean(axis=0), "mean COM velocity (no IC)"
    if np.linalg.norm(v) < 1e-6:
        v, source = np.array([1.0, 0.0]), "world x (the COM does not move horizontally)"
    anterior = np.array([*(v / np.linalg.norm(v)), 0.0])
    left = np.cross([0.0, 0.0, 1.0], anterior)
    medial = left if injured_side == "right" else -left
    return anterior, medial, source


def flight_check(
    flight: np.ndarray,
    com_acc_m_s2: np.ndarray,
    mass_kg: float,
    dt_s: float,
    margin_s: float = 0.03,
) -> dict:
    """Kinematic error in flight: mean and RMS of ``a_G - g`` and the implied force.

    Also the mean vertical COM acceleration in the flight core, ``margin_s`` away from every
    contact, where the smoothing of the landing and take-off transients matters least.
    """
    if not flight.any():
        return {"flight_samples": 0}
    err = com_acc_m_s2[flight] - GRAVITY
    bw = mass_kg * G_M_S2
    mean = err.mean(axis=0)
    rms = float(np.sqrt(np.mean(np.sum(err**2, axis=1))))
    margin = int(round(margin_s / dt_s))
    core = flight.copy()
    for start, stop in intervals(flight):
        core[start : min(start + margin, stop)] = False
        core[max(stop - margin, start) : stop] = False
    core_mean = float(com_acc_m_s2[core, 2].mean()) if core.any() else float("nan")
    return {
        "flight_samples": int(flight.sum()),
        "flight_core_samples": int(core.sum()),
        "flight_core_mean_com_acc_z_m_s2": core_mean,
        "flight_mean_error_x_m_s2": float(mean[0]),
        "flight_mean_error_y_m_s2": float(mean[1]),
        "flight_mean_error_z_m_s2": float(mean[2]),
        "flight_mean_com_acc_z_m_s2": float(com_acc_m_s2[flight, 2].mean()),
        "flight_rms_error_m_s2": rms,
        "flight_rms_force_N": mass_kg * rms,
        "flight_rms_force_BW": mass_kg * rms / bw,
    }


# --------------------------------------------------------------------------------------------
# The stage
# --------------------------------------------------------------------------------------------


def _foot_forces(
    total: np.ndarray,
    contact: dict[str, np.ndarray],
    sole: dict[str, dict[str, np.ndarray]],
    pos: np.ndarray,
    settings: GrfSettings,
    dt: float,
) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """Each foot's force (N, 3), N: the total force ``total`` (N, 3) shared by the
    double-support rule (:func:`share_forces`; the lever arms from the sole points and the COM
    ``pos`` (N, 3), m) and kept inside the friction cone (:func:`friction_clip`). Returns the
    forces by side, the double-support flags (N,) and the flags (N,) of the samples the
    friction cone changed in contact."""
    if settings.double_support == "contact_points":
        # Single support: the foot down carries the total force; double support is split
        # over the sole points afterwards (:func:`_contact_point_loads`).
        double = contact["left"] & contact["right"]
        forces = {s: total * (contact[s] & ~double)[:, None] for s in SIDES}
    else:
        lever = None
        if settings.double_support == "lever":
            lever = {s: dist for s, (_, dist) in foot_midpoints(sole, pos).items()}
        ramp = int(round(settings.share_ramp_s / dt)) if lever is not None else 1
        forces, double = share_forces(total, contact, lever, ramp)
    friction = np.zeros(len(total), bool)
    for s in SIDES:
        forces[s], clipped = friction_clip(forces[s], settings.friction_mu)
        friction |= clipped & contact[s]
    return forces, double, friction


def _contact_point_loads(
    time_s: np.ndarray,
    total: np.ndarray,
    hdot: np.ndarray,
    pos: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    contact: dict[str, np.ndarray],
    double: np.ndarray,
    forces: dict[str, np.ndarray],
    cop: dict[str, np.ndarray],
    free: dict[str, np.ndarray],
    mass_kg: float,
    settings: GrfSettings,
    info: dict,
) -> tuple[np.ndarray, np.ndarray]:
    """The loads of the split over the sole points (:func:`split_over_sole_points`): on
    every contact sample for ``cop_method: contact_points``, else on the double-support
    samples ``double`` (N,) of ``double_support: contact_points``. Writes each foot's force,
    COP and free moment into ``forces``, ``cop`` and ``free`` (by side) in place and the
    split's diagnostics into ``info``; returns the flags (N,) of the samples it solved and of
    those where the friction cone kept part of the total force ``total`` (N, 3), N, from the
    feet."""
    from .contact_points import split_over_sole_points

    bw = mass_kg * G_M_S2
    flight = ~(contact["left"] | contact["right"])
    noise = flight_hdot_noise_axes(hdot, flight)
    lowest = {s: lowest_sole_height(sole[s]) for s in SIDES}
    floor = {s: contact_ground_heights(contact[s], lowest[s]) for s in SIDES}
    everywhere = settings.cop_method == "contact_points"
    samples = ~flight if everywhere else np.asarray(double, bool)
    prior_sd = float(settings.contact_cop_prior_sd_m or 0.0)
    prior = _foot_point_cops(time_s, contact, sole, settings)[0] if prior_sd > 0 else None
    split = split_over_sole_points(
        total, hdot, pos, sole, contact, floor, bw, settings.friction_mu,
        settings.contact_height_scale_m, noise, samples=samples, cop_prior_m=prior,
        cop_prior_sd_m=prior_sd,
    )  # fmt: skip
    for s in SIDES:
        forces[s][samples] = split["force"][s][samples]
        cop[s][samples] = split["cop"][s][samples]
        free[s][samples] = split["free_moment"][s][samples]
    residual = split["residual_force_N"]
    info["contact_points_samples"] = int(samples.sum())
    info["contact_points_hdot_noise_Nm"] = None if noise is None else noise.tolist()
    info["contact_points_max_residual_force_N"] = float(residual.max(initial=0.0))
    info["contact_points_fallback_samples"] = int(split["fallback"].sum())
    if split["fallback"].any():
        log.warning(
            "the split over the sole points did not converge at %d samples; their vertical "
            "force is split by the height prior alone (contact_points_fallback_samples)",
            int(split["fallback"].sum()),
        )
    return samples, samples & (residual > FRICTION_RESIDUAL_BW * bw)


def _foot_point_cops(
    time_s: np.ndarray,
    contact: dict[str, np.ndarray],
    sole: dict[str, dict[str, np.ndarray]],
    settings: GrfSettings,
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Each foot's COP (N, 3), m, of ``cop_method: foot_point`` or ``sole_weighted``, else the
    progression as the other methods' prior (:func:`progression_prior`), and the height (N,)
    of each contact's ground (:func:`contact_ground_heights`), m, by side."""
    lowest = {s: lowest_sole_height(sole[s]) for s in SIDES}
    floor = {s: contact_ground_heights(contact[s], lowest[s]) for s in SIDES}
    fractions = (settings.cop_start_fraction, settings.cop_end_fraction)
    cop = {
        s: cop_foot_point(time_s, contact[s], sole[s]["heel"], sole[s]["toe"], floor[s], *fractions)
        for s in SIDES
    }
    if settings.cop_method == "sole_weighted":
        dt = float(np.median(np.diff(time_s)))
        cop = {s: cop_sole_weighted(contact[s], sole[s], floor[s], dt) for s in SIDES}
    # foot_point: the paper's method as it is, when chosen; sole_weighted: already so.
    if settings.cop_method not in ("foot_point", "sole_weighted"):
        lift = (settings.forefoot_lift_m, time_s, settings.cop_end_fraction)
        cop = {s: progression_prior(cop[s], contact[s], sole[s], floor[s], *lift) for s in SIDES}
    return cop, floor


def _angular_momentum_cops(
    cop: dict[str, np.ndarray],
    floor: dict[str, np.ndarray],
    forces: dict[str, np.ndarray],
    contact: dict[str, np.ndarray],
    double: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    pos: np.ndarray,
    hdot: np.ndarray,
    mass_kg: float,
    settings: GrfSettings,
    hdot_noise: float | None,
) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
    """The COP and free moment of ``cop_method: angular_momentum`` in single support
    (:func:`cop_angular_momentum` from the rate of angular momentum ``hdot`` (N, 3), N m,
    and the COM ``pos`` (N, 3), m), combined with the foot point ``cop`` where ``hdot_noise``
    (N m) is given: fitted over each contact (:func:`fit_cop_offset`) or averaged per sample
    (:func:`fuse_cop`), kept inside the foot's support region (:func:`clamp_to_support`), and
    the free moment bounded by the sole's torsional friction.
    Writes the COP into ``cop[side]`` (N, 3) in place; returns the free moments (N,), N m, by
    side and the flags (N,) ``cop_bound_active``, ``cop_fallback``, ``free_moment_clipped``."""
    n = len(pos)
    free = {s: np.zeros(n) for s in SIDES}
    bound = np.zeros(n, bool)
    fallback = np.zeros(n, bool)
    free_clipped = np.zeros(n, bool)
    bw = mass_kg * G_M_S2
    for s in SIDES:
        single = contact[s] & ~double
        ok = single & (forces[s][:, 2] > settings.min_vertical_force_bw * bw)
        fallback |= single & ~ok
        if not ok.any():
            continue
        p, t_free = cop_angular_momentum(forces[s][ok], hdot[ok], pos[ok], floor[s][ok])
        polygons = np.stack([sole[s][name][ok][:, :2] for name in SOLE_POINTS], axis=1)
        p_clamped, active = clamp_to_support(p, polygons, np.ones(len(p), bool))
        if settings.cop_offset_order is not None:
            # The foot point plus an offset fitted over each contact to the angular-momentum
            # COP; without measured noise, or none (exact kinematics), that COP as it is.
            if hdot_noise is not None and hdot_noise > 0.0:
                weight = (forces[s][ok, 2] / hdot_noise) ** 2
                fitted = fit_cop_offset(
                    cop[s][ok], p, weight, runs_within(ok), settings.cop_offset_order,
                    settings.cop_offset_prior_sd_m,
                )  # fmt: skip
                p_clamped, active = clamp_to_support(fitted, polygons, np.ones(len(p), bool))
        elif hdot_noise is not None:
            # Precision-weighted mean of the foot point (prior SD cop_prior_sd_m) and the
            # angular-momentum COP (SD: the flight noise of dH/dt over F_z).
            sd_am = hdot_noise / forces[s][ok, 2]
            p_clamped = fuse_cop(cop[s][ok], p_clamped, settings.cop_prior_sd_m, sd_am)
        # Free moment with the (possibly moved) COP: the vertical moment balance.
        r = p_clamped - pos[ok]
        t_free = hdot[ok, 2] - (r[:, 0] * forces[s][ok, 1] - r[:, 1] * forces[s][ok, 0])
        cop[s][ok] = p_clamped
        # The rate of vertical angular momentum of pose data is mostly noise; a sole's
        # torsional friction bounds the free moment to free_moment_limit_m x F_z.
        limit = settings.free_moment_limit_m * forces[s][ok, 2]
        free_clipped[np.flatnonzero(ok)[np.abs(t_free) > limit]] = True
        free[s][ok] = np.clip(t_free, -limit, limit)
        bound[np.flatnonzero(ok)[active]] = True
    return free, bound, fallback, free_clipped


def _cops_and_free_moments(
    time_s: np.ndarray,
    contact: dict[str, np.ndarray],
    double: np.ndarray,
    forces: dict[str, np.ndarray],
    sole: dict[str, dict[str, np.ndarray]],
    pos: np.ndarray,
    hdot: np.ndarray,
    mass_kg: float,
    settings: GrfSettings,
    info: dict,
) -> tuple[dict, dict, np.ndarray, np.ndarray, np.ndarray]:
    """Each foot's COP (N, 3), m, and free moment (N,), N m, by the configured COP method
    (:func:`_foot_point_cops`, then :func:`_angular_momentum_cops` for ``angular_momentum``,
    with the flight noise of the rate of angular momentum ``hdot`` (N, 3), N m, in
    ``info["flight_hdot_noise_Nm"]`` when the COP prior is on), and the flags (N,) bool
    ``cop_bound_active``, ``cop_fallback`` and ``free_moment_clipped``."""
    free = {s: np.zeros(len(time_s)) for s in SIDES}
    bound, fallback, free_clipped = (np.zeros(len(time_s), bool) for _ in range(3))
    info["forefoot_landings_s"] = forefoot_landing_times(time_s, contact, sole, settings)
    if settings.cop_method == "contact_points":  # solved with the split over the sole points
        cop = {s: np.zeros((len(time_s), 3)) for s in SIDES}
        return cop, free, bound, fallback, free_clipped
    cop, floor = _foot_point_cops(time_s, contact, sole, settings)
    hdot_noise = None
    if settings.cop_method == "angular_momentum" and (
        settings.cop_offset_order is not None or settings.cop_prior_sd_m > 0
    ):
        hdot_noise = flight_hdot_noise(hdot, ~(contact["left"] | contact["right"]))
        info["flight_hdot_noise_Nm"] = hdot_noise
    if settings.cop_method == "angular_momentum":
        free, bound, fallback, free_clipped = _angular_momentum_cops(
            cop, floor, forces, contact, double, sole, pos, hdot, mass_kg, settings, hdot_noise
        )
    return cop, free, bound, fallback, free_clipped


def _grf_table(
    time_s: np.ndarray,
    forces: dict[str, np.ndarray],
    cop: dict[str, np.ndarray],
    free: dict[str, np.ndarray],
    contact: dict[str, np.ndarray],
    injured_side: str,
    vel: np.ndarray,
    info: dict,
    mass_kg: float,
    newton: np.ndarray,
    settings: GrfSettings,
    flags: dict[str, np.ndarray],
) -> tuple[pd.DataFrame, np.ndarray, np.ndarray, str]:
    """The grf.parquet table: both feet's loads (:class:`FootLoads` columns), the applied total
    force, the injured foot's COP, free moment and force in the heading frame
    (:func:`heading_frame`, from the COM velocity ``vel`` (N, 3), m/s), in newtons and body
    weights, the Newton vertical force ``newton`` (N, 3), N, and the flags (N,) bool of
    ``flags`` (``friction_clipped``, ``double_support``, ``flight``, ``cop_bound_active``,
    ``cop_fallback``, ``free_moment_clipped``). Returns the table and the heading frame's
    anterior and medial unit vectors (3,) and how anterior was set."""
    loads = FootLoads(np.asarray(time_s, float), forces, cop, free, contact)
    # One DataFrame from all columns (column by column costs pandas a copy per column).
    table = loads.columns()
    total_applied = forces["left"] + forces["right"]
    for k, a in enumerate("xyz"):
        table[f"grf_{a}_N"] = total_applied[:, k]
    inj = injured_side
    for k, a in enumerate("xyz"):
        table[f"cop_{a}_m"] = cop[inj][:, k]
    table["free_moment_Nm"] = free[inj]
    anterior, medial, heading_source = heading_frame(vel, info["ic_index"], injured_side)
    table["grf_vertical_N"] = forces[inj][:, 2]
    table["grf_ap_N"] = forces[inj] @ anterior
    table["grf_ml_N"] = forces[inj] @ medial
    bw = mass_kg * G_M_S2
    for name in ("grf_vertical", "grf_ap", "grf_ml", "grf_x", "grf_y", "grf_z"):
        table[f"{name}_BW"] = table[f"{name}_N"] / bw
    table["newton_grf_z_N"] = newton[:, 2]
    table["friction_clipped"] = flags["friction_clipped"]
    table["free_moment_estimated"] = np.full(len(time_s), settings.cop_method == "angular_momentum")
    if info["ic_time_s"] is not None:
        table["time_from_ic_s"] = time_s - info["ic_time_s"]
    for name in (
        "double_support",
        "flight",
        "cop_bound_active",
        "cop_fallback",
        "free_moment_clipped",
    ):
        table[name] = flags[name]
    return pd.DataFrame(table), anterior, medial, heading_source


def load_com_path(
    time_s: np.ndarray,
    force_N: np.ndarray,
    mass_kg: float,
    start_m: np.ndarray,
    start_m_s: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The COM path (N, 3) position (m), velocity (m/s) and acceleration (m/s^2) that the
    applied ground force ``force_N`` (N, 3) on ``time_s`` (N,) drives from the state
    ``start_m``, ``start_m_s`` (3,) at ``time_s[0]``: ``M a = F + M g``, integrated by the
    trapezoidal rule (the rule of :func:`momentum_consistency`, so the path's momentum change
    over a contact is its impulse to round-off)."""
    t = np.asarray(time_s, float)
    acc = np.asarray(force_N, float) / mass_kg + GRAVITY[None, :]
    step = np.diff(t)[:, None]
    vel = np.empty_like(acc)
    vel[0] = start_m_s
    vel[1:] = start_m_s + np.cumsum(0.5 * (acc[1:] + acc[:-1]) * step, axis=0)
    pos = np.empty_like(acc)
    pos[0] = start_m
    pos[1:] = start_m + np.cumsum(0.5 * (vel[1:] + vel[:-1]) * step, axis=0)
    return pos, vel, acc


def start_state_fit(
    time_s: np.ndarray, force_N: np.ndarray, mass_kg: float, com_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The COM state (position m, velocity m/s, (3,) each) at ``time_s[0]`` from which the
    force ``force_N`` (N, 3) drives the path (:func:`load_com_path`) nearest the COM positions
    ``com_m`` (N, 3) in least squares: the two constants of integration per axis."""
    zero = np.zeros(3)
    drift, _, _ = load_com_path(time_s, force_N, mass_kg, zero, zero)
    t = np.asarray(time_s, float) - float(time_s[0])
    basis = np.column_stack([np.ones_like(t), t])
    coef, *_ = np.linalg.lstsq(basis, np.asarray(com_m, float) - drift, rcond=None)
    return coef[0], coef[1]


def fit_start_state(info: dict) -> tuple[np.ndarray, np.ndarray] | None:
    """The COM state at the first sample that the consistent fit found with its force
    (position m, velocity m/s, (3,) each, from the GRF diagnostics ``info``), None for an
    estimate without that fit."""
    if "consistent_start_com_m" not in info:
        return None
    return (
        np.asarray(info["consistent_start_com_m"], float),
        np.asarray(info["consistent_start_com_m_s"], float),
    )


#: The columns of com.parquet that hold the COM path of the published ground force.
LOAD_COM_COLUMNS = [f"load_com_{a}_{u}" for u in ("m", "m_s", "m_s2") for a in "xyz"]
#: What com.parquet's metadata says of them.
LOAD_COM_NOTE = (
    "load_com_*: the COM path that grf.parquet's total force drives (M a = F + M g, "
    "trapezoidal rule) from the consistent fit's start state (estimated force) or from the "
    "state nearest the pose COM (measured force or Newton estimate); com_*: the pose's COM. "
    "The GRF diagnostics' momentum_consistency compares the force's impulse over each "
    "contact with both."
)


def load_com_table(
    time_s: np.ndarray,
    grf: pd.DataFrame,
    mass_kg: float,
    com: pd.DataFrame,
    start: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[pd.DataFrame, list[dict]]:
    """The COM path that the published ground force drives (:data:`LOAD_COM_COLUMNS`, on
    ``time_s``) and its momentum balance over each loaded interval against that path and
    against the pose's COM (:func:`momentum_consistency`).

    ``grf``: the grf.parquet table (``grf_{x,y,z}_N``, ``flight``); ``com``: com.parquet's
    pose COM (``com_{x,y,z}_m``, ``com_z_m_s``). The path starts from ``start`` (position m,
    velocity m/s at ``time_s[0]``: the consistent fit's, :func:`fit_start_state`, where the
    force is that fit's: force and path were fitted together to the raw pose frames), else
    from the state that puts it nearest the pose COM (:func:`start_state_fit`)."""
    force = column_stack(grf, [f"grf_{a}_N" for a in "xyz"])
    if start is None:
        start = start_state_fit(
            time_s, force, mass_kg, column_stack(com, [f"com_{a}_m" for a in "xyz"])
        )
    pos, vel, acc = load_com_path(time_s, force, mass_kg, *start)
    loaded = ~grf["flight"].to_numpy(bool)
    rows = momentum_consistency(time_s, force[:, 2], vel[:, 2], mass_kg, loaded)
    pose_rows = momentum_consistency(
        time_s, force[:, 2], com["com_z_m_s"].to_numpy(float), mass_kg, loaded
    )
    for row, pose_row in zip(rows, pose_rows, strict=True):
        row["pose_com_momentum_change_BW"] = pose_row["com_momentum_change_BW"]
        row["pose_difference_BW"] = pose_row["difference_BW"]
    table = pd.DataFrame(np.hstack([pos, vel, acc]), columns=LOAD_COM_COLUMNS)
    return table, rows


def momentum_consistency(
    time_s: np.ndarray,
    applied_z_N: np.ndarray,
    com_vel_z_m_s: np.ndarray,
    mass_kg: float,
    loaded: np.ndarray,
) -> list[dict]:
    """Per loaded interval (``loaded`` (N,) bool): the mean of ``F_z - M g`` of the applied
    vertical force ``applied_z_N`` (N,), and ``M`` times the change of the vertical COM
    velocity ``com_vel_z_m_s`` (N,) of com.parquet over the interval, both per second of the
    interval in body weights, and their difference: whether the published force and COM agree
    with Newton's second law (0 for a consistent pair)."""
    bw = mass_kg * G_M_S2
    out = []
    for a, b in intervals(loaded):
        lo, hi = max(a - 1, 0), min(b, len(time_s) - 1)
        span = float(time_s[hi] - time_s[lo])
        if span <= 0:
            continue
        f = applied_z_N[lo : hi + 1] - bw
        impulse = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(time_s[lo : hi + 1])))
        change = mass_kg * float(com_vel_z_m_s[hi] - com_vel_z_m_s[lo])
        out.append({
            "start_s": float(time_s[lo]),
            "end_s": float(time_s[hi]),
            "mean_force_less_weight_BW": impulse / span / bw,
            "com_momentum_change_BW": change / span / bw,
            "difference_BW": (impulse - change) / span / bw,
        })  # fmt: skip
    return out


def _flight_diagnostics(
    time_s: np.ndarray,
    flight: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    acc: np.ndarray,
    mass_kg: float,
    info: dict,
    settings: GrfSettings,
) -> None:
    """Add :func:`flight_check` of the COM acceleration ``acc`` (N, 3), m/s^2, to ``info``,
    over true flight only: no foot in contact (``flight`` (N,) bool) and no sole point near
    the ground (every flight sample where there is no such sample)."""
    near_any = np.zeros(len(time_s), bool)
    for s in SIDES:
        low = lowest_sole_height(sole[s])
        near_any |= low - info["ground_height_m"] < settings.height_threshold_m
    true_flight = flight & ~near_any
    if not true_flight.any():
        true_flight = flight  # the ground estimate itself is in doubt: every flight sample
    info.update(flight_check(true_flight, acc, mass_kg, float(np.median(np.diff(time_s)))))
    info["flight_check_samples"] = info["flight_samples"]
    info["flight_samples"] = int(flight.sum())


def _summary(
    settings: GrfSettings,
    anterior: np.ndarray,
    medial: np.ndarray,
    heading_source: str,
    total: np.ndarray,
    flags: dict[str, np.ndarray],
) -> dict:
    """The diagnostics of the stage's settings, heading frame (unit vectors (3,)) and
    flags (N,) bool; ``total`` (N, 3), N, the total force before it is shared."""
    flight = flags["flight"]
    return {
        "heading_anterior": anterior.tolist(),
        "heading_medial": medial.tolist(),
        "heading_source": heading_source,
        "double_support_samples": int(flags["double_support"].sum()),
        "cop_bound_active_samples": int(flags["cop_bound_active"].sum()),
        "cop_fallback_samples": int(flags["cop_fallback"].sum()),
        "free_moment_clipped_samples": int(flags["free_moment_clipped"].sum()),
        "double_support_rule": settings.double_support,
        "negative_vertical_in_contact_samples": int(np.sum((total[:, 2] < 0) & ~flight)),
        "friction_clipped_samples": int(flags["friction_clipped"].sum()),
        "friction_mu": settings.friction_mu,
        "grf_estimator": settings.estimator,
        "cop_method": settings.cop_method,
        "free_moment_source": "estimated from the angular momentum"
        if settings.cop_method == "angular_momentum"
        else "none: zero free moment (flagged)",
    }


def compute_grf(
    time_s: np.ndarray,
    com: pd.DataFrame,
    sole: dict[str, dict[str, np.ndarray]],
    mass_kg: float,
    injured_side: str,
    settings: GrfSettings,
    ic_time_s: float | None = None,
    contact_end_s: float | None = None,
    raw_com: tuple[np.ndarray, np.ndarray] | None = None,
    pose_frame_s: float | None = None,
) -> tuple[pd.DataFrame, dict]:
    """The grf.parquet table and a dict of diagnostics.

    ``raw_com``: (time (K,), COM (K, 3)) of the raw pose frames, which the consistent
    estimator fits (default: the smoothed COM of ``com``). ``pose_frame_s``: the pose frame
    interval (s) of the IC lead (default: that of ``raw_com``, else the sample interval).

    ``com``: com.parquet on the same ``time_s``; ``sole[side][point]`` (N, 3) world positions
    of the sole points heel, toe, forefoot_medial, forefoot_lateral.
    """
    if settings.cop_method not in COP_METHODS:
        raise ValueError(f"unknown COP method {settings.cop_method!r}")
    if settings.estimator not in ESTIMATORS:
        raise ValueError(f"unknown GRF estimator {settings.estimator!r}; use one of {ESTIMATORS}")
    acc = column_stack(com, [f"com_{a}_m_s2" for a in "xyz"])
    pos = column_stack(com, [f"com_{a}_m" for a in "xyz"])
    vel = column_stack(com, [f"com_{a}_m_s" for a in "xyz"])
    hdot = column_stack(com, [f"angular_momentum_rate_{a}_Nm" for a in "xyz"])
    newton = total_grf(mass_kg, acc)
    bw = mass_kg * G_M_S2
    if settings.double_support not in DOUBLE_SUPPORT_RULES:
        raise ValueError(
            f"unknown double-support rule {settings.double_support!r}; use one of "
            f"{DOUBLE_SUPPORT_RULES}"
        )
    contact, info = contact_phases(
        time_s, sole, injured_side, settings, ic_time_s, contact_end_s, newton[:, 2], bw
    )
    dt = float(np.median(np.diff(time_s)))
    if pose_frame_s is not None:
        frame_s = float(pose_frame_s)
    else:
        frame_s = float(np.median(np.diff(raw_com[0]))) if raw_com is not None else dt
    if info.get("stance_indices") and settings.ic_lead_frames > 0:
        lead_stance(time_s, contact, info, injured_side, dt, frame_s, settings.ic_lead_frames)
    if settings.estimator == "consistent":
        total = consistent_total(
            time_s,
            pos,
            mass_kg,
            sole,
            contact,
            info,
            injured_side,
            settings,
            contact_end_s,
            raw_com,
            dt,
        )
    else:
        total = newton
    forces, double, friction = _foot_forces(total, contact, sole, pos, settings, dt)
    flight = ~(contact["left"] | contact["right"])
    cop, free, bound, fallback, free_clipped = _cops_and_free_moments(
        time_s, contact, double, forces, sole, pos, hdot, mass_kg, settings, info
    )
    if "contact_points" in (settings.cop_method, settings.double_support):
        solved, limited = _contact_point_loads(
            time_s,
            total,
            hdot,
            pos,
            sole,
            contact,
            double,
            forces,
            cop,
            free,
            mass_kg,
            settings,
            info,
        )
        friction = (friction & ~solved) | limited
    for s in SIDES:  # no load without contact
        forces[s][~contact[s]] = 0.0
    flags = {
        "friction_clipped": friction,
        "double_support": double,
        "flight": flight,
        "cop_bound_active": bound,
        "cop_fallback": fallback,
        "free_moment_clipped": free_clipped,
    }
    table, anterior, medial, heading_source = _grf_table(
        time_s,
        forces,
        cop,
        free,
        contact,
        injured_side,
        vel,
        info,
        mass_kg,
        newton,
        settings,
        flags,
    )
    # The flight check sees only true flight: no foot in contact and no sole point near the
    # ground.
    _flight_diagnostics(time_s, flight, sole, acc, mass_kg, info, settings)
    info.update(_summary(settings, anterior, medial, heading_source, total, flags))
    return table, info
