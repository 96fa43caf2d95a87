"""The motion of a ground-truth case: designed kinematics that obey Newton's laws exactly.

Only gravity and the contacts of the feet act on the truth body. The root (pelvis) has no
actuator in any of its six degrees of freedom, and no wrench other than the contacts' acts on
any body. The motion is made so that this holds exactly, and the loads are then derived from it
(:mod:`.plate`), instead of being the outcome of a controlled forward simulation.

Unknowns and constraints
    The six coordinates of the root and six of each *solved* leg (hip flexion, adduction and
    internal rotation, knee flexion, ankle dorsiflexion and inversion) are solved for at
    every instant. The injured leg is always solved; the other leg is solved when the design
    has a second contact (:class:`.design.OtherContact`), and otherwise follows its designed
    profiles in the air. Every other coordinate (trunk, head, arms, the knees' valgus and
    rotation and the ankles' rotation) follows its designed profile. The 12 (or 18)
    accelerations solve as many linear equations:

    * each solved foot's pose (6 each): its mid-sole point follows the designed path and the
      foot its designed orientation (:mod:`.feet`: flat at the design's yaw, or pitched about
      the heel's or the toe's edge at a heel strike or a forefoot landing), in the air as on
      the ground;
    * the whole-body COM (3): ``M a_com = sum_i F_i + M g`` with the designed GRF of the feet
      (zero in flight, so the COM is ballistic before IC and after the last take-off);
    * the whole-body angular momentum about the COM (3): ``dH/dt = sum_i (p_i - c) x F_i +
      T_i e_z`` with each foot's COP ``p_i`` and free moment ``T_i`` (zero in flight: ``H``
      is conserved).

    The equations are the constraints differentiated twice (Pinocchio's frame, COM and
    centroidal-momentum Jacobians and their drift terms), with Baumgarte terms that keep the
    integrated positions on the constraints (errors of order 1e-9 m). The state is integrated
    with the classical Runge-Kutta method at :data:`STEP_S`, and every output sample carries
    the acceleration the equations gave at its state.

Design of the constrained quantities
    * GRF (:mod:`.stance`): each foot's designed vertical profiles and horizontal ratios, zero
      at touchdown and lift-off with zero slope, so the load rises without a step; in double
      support the split between the feet is the designed one.
    * COM: ballistic through the design's velocity at IC before IC, the double integral of
      ``sum_i F_i / M + g`` in stance, ballistic after the last take-off.
    * Feet (:mod:`.feet`): before touchdown the pivot moves relative to the COM along a
      quintic that ends with the design's landing velocity; over ``settle_s`` a quintic
      arrests it; it rests until lift-off, then moves relative to the COM along a quintic.
    * COP: each foot's nominal path along its sole plus a balance feedback that returns the
      pelvis orientation to its nominal profile, as a player balances: the COPs of the flat
      feet move by the corrective moment over the vertical force (over the body weight where
      the force is smaller), and free moments within +-:data:`FREE_MOMENT_PER_FZ_M` times
      each foot's vertical force act; the feedback takes hold over the first
      :data:`.feet.FEEDBACK_ENGAGE_S` after a foot is down and flat; a flat foot's COP is
      kept inside its sole's rectangle less :data:`.feet.COP_MARGIN_FRACTION`, a pitched
      foot's lies on the edge that bears the load.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .. import conventions as cv
from .body import TruthBody
from .design import Design
from .feet import (
    COP_MARGIN_FRACTION,
    FEEDBACK_ENGAGE_S,
    FootContact,
    FootPath,
    Pitch,
    Sole,
    approach_quintic,
    design_sole,
    swing_quintic,
)
from .profiles import Profile, Quintic
from .stance import (
    STEP_S,
    FootLoad,
    Hold,
    Stance,
    design_stance,
    injured_vertical_force,
    other_vertical_force,
)

__all__ = ["COP_MARGIN_FRACTION", "FEEDBACK_ENGAGE_S", "STEP_S", "Motion", "Sole", "Targets",
           "design_targets", "designed_profiles", "solved_coordinates"]  # fmt: skip

G = cv.GRAVITY_M_S2
SOLVED_LEG = ("hip_flexion", "hip_adduction", "hip_int_rotation", "knee_flexion",
              "ankle_dorsiflexion", "ankle_inversion")  # fmt: skip
#: Midline coordinates (and the pelvis's) whose sign flips when a design is mirrored.
_MIRRORED = (
    "pelvis_rotation",
    "pelvis_list",
    "lumbar_lateral_bending",
    "lumbar_axial_rotation",
    "thoracic_lateral_bending",
    "thoracic_axial_rotation",
    "neck_lateral_bending",
    "neck_axial_rotation",
)
ROOT = tuple(cv.ROOT_TRANSLATIONS) + tuple(name for name, _ in cv.ROOT_ROTATIONS)


def _other(side: str) -> str:
    return "left" if side == "right" else "right"


def solved_coordinates(side: str, other_leg: bool = False) -> tuple[str, ...]:
    """The solved coordinates: the root's, the leg of ``side``'s and, with ``other_leg``,
    the other leg's."""
    legs = (side, _other(side)) if other_leg else (side,)
    return ROOT + tuple(f"{s}_{c}" for s in legs for c in SOLVED_LEG)


def design_solved_coordinates(design: Design) -> tuple[str, ...]:
    return solved_coordinates(design.injured_side, design.other_contact is not None)


def _mirror(design: Design) -> float:
    """+1 for a right-side design as written, -1 when the injured side is the left."""
    return 1.0 if design.injured_side == "right" else -1.0


def designed_profiles(design: Design) -> dict[str, Profile]:
    """Named coordinate -> profile in radians of time from IC, for every designed coordinate
    and the nominal pelvis orientation."""
    side = design.injured_side
    other = _other(side)
    mirror = _mirror(design)
    solved = design_solved_coordinates(design)[6:]
    out = {}
    for key, spec in design.profiles.items():
        if key.startswith("injured_"):
            name = f"{side}_{key.removeprefix('injured_')}"
        elif key.startswith("other_"):
            name = f"{other}_{key.removeprefix('other_')}"
        else:
            name = key
        if name not in cv.COORDINATES or name in cv.ROOT_TRANSLATIONS:
            raise ValueError(f"design {design.name!r}: unknown profile {key!r}")
        if name in solved:
            raise ValueError(f"design {design.name!r}: {name} is solved for, not designed")
        sign = mirror if name in _MIRRORED else 1.0
        out[name] = Profile.from_spec(spec, np.deg2rad(1.0) * sign)
    return out


@dataclass(frozen=True)
class Targets:
    """The designed COM path and foot paths (functions of absolute time): ``stance`` and one
    :class:`.feet.FootPath` per solved foot, the injured foot's first."""

    design: Design
    stance: Stance
    paths: tuple[FootPath, ...]
    #: The last time :meth:`com` was asked for and its answer: the solver asks for the COM
    #: at one time once for its own equations and once per solved foot's path.
    _last_com: list = field(default_factory=list, init=False, repr=False, compare=False)

    @property
    def sole(self) -> Sole:
        return self.paths[0].contact.sole

    def com(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The designed COM's position, velocity and acceleration (world) at ``t`` (read-only
        arrays: the last answer is kept for the next call at the same time)."""
        if self._last_com and self._last_com[0] == t:
            return self._last_com[1]
        out = self._com(t)
        for x in out:
            x.flags.writeable = False
        self._last_com[:] = [t, out]
        return out

    def _com(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = self.stance
        if t <= s.ic_s:
            c, v, _ = s.com(s.ic_s)
            tau = t - s.ic_s
            return c + v * tau + 0.5 * G * tau**2, v + G * tau, G.copy()
        if t <= s.takeoff_s or s.ends_in_contact:
            return s.com(t)
        c, v, _ = s.com(s.takeoff_s)
        dt = t - s.takeoff_s
        return c + v * dt + 0.5 * G * dt**2, v + G * dt, G.copy()

    def foot_pose(self, k: int, t: float):
        """Pose of the ``k``-th solved foot at ``t`` (:meth:`.feet.FootPath.pose`)."""
        return self.paths[k].pose(t, self.com)

    def foot(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mid-sole point of the injured foot: position, velocity, acceleration (world)."""
        return self.foot_pose(0, t)[:3]


def _contact(design, body, side, times, yaw, centre, spec) -> FootContact:
    """A foot's contact: ``times`` (start, end, stays), ``spec`` the design (or its
    ``other_contact``) with the pitch and COP profiles."""
    where = f"design {design.name!r}" + ("" if side == design.injured_side else " other_contact")
    contact = FootContact(
        side, times[0], times[1], times[2], design_sole(side, body, design.height_m, yaw, centre),
        yaw, Pitch.from_spec(spec.foot_pitch_deg, where), Profile.from_spec(spec.cop_fraction),
        Profile.from_spec(spec.cop_lateral_fraction), design.pre_ic_s,
    )  # fmt: skip
    contact.check(where)
    return contact


def _rest_and_landing(contact: FootContact, velocity: np.ndarray, settle_s: float):
    """The pivot at rest and at touchdown (``settle_s`` of the landing velocity earlier)."""
    rest = contact.sole.centre
    if contact.pitched:
        rest = rest + contact.pivot_m * contact.sole.along
    return rest, rest - 0.5 * velocity * settle_s


def _settle(contact: FootContact, velocity: np.ndarray, settle_s: float) -> Quintic:
    """The pivot's arrest from its landing velocity to rest over ``settle_s``."""
    rest, landing = _rest_and_landing(contact, velocity, settle_s)
    return Quintic.between(contact.start_s, settle_s, (landing, velocity, np.zeros(3)),
                           (rest, np.zeros(3), np.zeros(3)))  # fmt: skip


def _sliding(contact: FootContact, velocity: np.ndarray, settle_s: float) -> FootContact:
    """A pitched contact with its pivot's settle (see :class:`.feet.FootContact`)."""
    if not contact.pitched:
        return contact
    return replace(contact, slide=_settle(contact, velocity, settle_s))


def _hold(design: Design, mass_kg: float, rest: np.ndarray) -> Hold | None:
    if design.com_hold_hz <= 0.0:
        return None
    w = 2 * np.pi * design.com_hold_hz
    goal = rest[:2] + np.array(design.com_hold_m) * [1.0, _mirror(design)]
    return Hold(goal, w**2, 2 * design.com_hold_damping * w, design.com_hold_engage_s,
                mass_kg * -G[2], mass_kg)  # fmt: skip


def _other_path(design: Design, stance: Stance, com) -> FootPath:
    """The other foot's path (a design with a second contact)."""
    oc, mirror = design.other_contact, _mirror(design)
    contact = stance.loads[1].contact
    v_f = np.array(oc.foot_velocity_td_m_s) * [1.0, mirror, 1.0]
    rest, landing = _rest_and_landing(contact, v_f, oc.settle_s)
    settle = _settle(contact, v_f, oc.settle_s)
    t_td = contact.start_s
    c, v, a = com(t_td)
    offset = np.array(oc.foot_start_offset_m) * [1.0, mirror, 1.0]
    approach = approach_quintic(t_td, (landing - c, v_f - v, -a), oc.foot_swing_reversal, offset)
    swing = None
    if not contact.stays:
        c, v, a = com(contact.end_s)
        a = -G if contact.end_s >= stance.takeoff_s - 1e-12 else -a
        swing = swing_quintic(contact.end_s, oc.swing_s, (rest - c, -v, a),
                              oc.foot_swing_reversal, oc.foot_lift_m)  # fmt: skip
    return FootPath(contact, approach, settle, swing)


def design_targets(design: Design, body: TruthBody) -> Targets:
    """COM and foot paths of the design (see the module docstring)."""
    mass_kg = body.mass_kg
    mirror = _mirror(design)
    side = design.injured_side
    t_ic = design.pre_ic_s
    t_off = t_ic + design.stance_s
    yaw = np.deg2rad(design.foot_yaw_deg) * mirror
    lateral = -1.0 if side == "right" else 1.0  # world y of "toward the side"
    v_c = np.array(design.com_velocity_ic_m_s) * [1.0, mirror, 1.0]
    v_f = np.array(design.foot_velocity_ic_m_s) * [1.0, mirror, 1.0]
    injured = _contact(design, body, side, (t_ic, t_off, not design.take_off), yaw,
                       np.zeros(3), design)  # fmt: skip
    injured = _sliding(injured, v_f, design.settle_s)
    mid = injured.sole.centre
    mid_ic = mid - 0.5 * v_f * design.settle_s
    com_ic = mid_ic + np.array(
        [-design.foot_ahead_m, -lateral * design.foot_lateral_m, design.com_height_ic_m]
    )
    ratios = (Profile.from_spec(design.grf_ratio_x), Profile.from_spec(design.grf_ratio_y))
    loads = [FootLoad(injured, injured_vertical_force(design, mass_kg), *ratios, mirror)]
    oc = design.other_contact
    if oc is not None:
        o_yaw = np.deg2rad(oc.foot_yaw_deg) * mirror
        centre = mid + np.array([oc.position_m[0], mirror * oc.position_m[1], 0.0])
        end = design.record_s if oc.liftoff_s is None else t_ic + oc.liftoff_s
        other = _contact(design, body, _other(side), (t_ic + oc.touchdown_s, end,
                         oc.liftoff_s is None), o_yaw, centre, oc)  # fmt: skip
        o_v = np.array(oc.foot_velocity_td_m_s) * [1.0, mirror, 1.0]
        other = _sliding(other, o_v, oc.settle_s)
        o_ratios = (Profile.from_spec(oc.grf_ratio_x), Profile.from_spec(oc.grf_ratio_y))
        loads.append(FootLoad(other, other_vertical_force(design, mass_kg), *o_ratios, mirror))
    stance = design_stance(design, mass_kg, loads, _hold(design, mass_kg, mid), com_ic, v_c)
    targets = Targets(design, stance, ())
    rest, pivot_ic = _rest_and_landing(injured, v_f, design.settle_s)
    settle = Quintic.between(t_ic, design.settle_s, (pivot_ic, v_f, np.zeros(3)),
                             (rest, np.zeros(3), np.zeros(3)))  # fmt: skip
    offset = np.array(design.foot_start_offset_m) * [1.0, lateral, 1.0]
    approach = approach_quintic(t_ic, (pivot_ic - com_ic, v_f - v_c, -G),
                                design.foot_swing_reversal, offset)  # fmt: skip
    swing = None
    if design.take_off:
        c_to, v_to, a_to = targets.com(t_off)
        a_rel = -G if t_off >= stance.takeoff_s - 1e-12 else -a_to
        swing = swing_quintic(t_off, design.post_to_s, (rest - c_to, -v_to, a_rel),
                              design.foot_swing_reversal, design.foot_lift_m)  # fmt: skip
    paths = [FootPath(injured, approach, settle, swing)]
    if oc is not None:
        paths.append(_other_path(design, stance, targets.com))
    return Targets(design, stance, tuple(paths))


@dataclass(frozen=True)
class Motion:
    """The solved motion on the output grid: ``time_s`` (N,), ``q``, ``v``, ``a`` (N, n) in
    :data:`cv.COORDINATES` order; the injured foot's designed COP ``cop_m`` (N, 3) and free
    moment ``free_moment_Nm`` (N,) the balance feedback chose; the IC and the injured foot's
    take-off (the record's end in a stick landing); the largest constraint errors;
    ``contacts``: side -> (touchdown, lift-off) times (s) of every foot that touches the
    ground; ``designed_loads``: side -> (force (N, 3), COP (N, 3), free moment (N,)) the
    motion was solved with (world frame)."""

    time_s: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    cop_m: np.ndarray
    free_moment_Nm: np.ndarray
    ic_s: float
    takeoff_s: float
    constraint_error: dict
    contacts: dict = field(default_factory=dict)
    designed_loads: dict = field(default_factory=dict)

    def in_contact(self, side: str) -> np.ndarray:
        """Where ``side``'s foot is in its designed contact (N,) bool."""
        if side not in self.contacts:
            return np.zeros(len(self.time_s), bool)
        start, end = self.contacts[side]
        return (self.time_s >= start - 1e-9) & (self.time_s <= end + 1e-9)
