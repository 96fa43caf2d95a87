"""Ground-truth cases: forward simulations with foot-ground contact whose loads are known.

Real injury video has no ground truth. The cases made here are forward simulations of the
16-segment model (:func:`aclmoments.bodymodel.build_mjcf` with ``contact=True``) in MuJoCo, so
their ground reaction force (GRF), centre of pressure (COP) and joint moments are known
independently of the project's inverse calculations. They reproduce the situations of the
reference paper's Table 1 (landings and decelerations L1-L3) and a plant-and-cut movement.
The designs live in ``data/groundtruth_cases.yaml`` (:func:`load_designs`).

Physics
    1 ms time step, semi-implicit Euler, elliptic friction cones with MuJoCo's no-slip
    post-processing (the planted foot does not creep), contact softness ``solref`` of the
    design (5 ms by default), friction of the design (1.5; 2.0 for the cut). The foot spheres
    collide with the floor only. These options are written into the MJCF texts of
    :class:`TruthModel`.

Actuation
    Every one of the 45 joint hinges gets a torque computed in Python once per step (1 kHz)
    and held over it: ``tau = tau_ff + Kp (q_ref - q) + Kd (v_ref - v)``. ``tau_ff`` is the
    inverse dynamics of the designed reference motion with the designed foot load (MuJoCo,
    contact-free copy of the model). The gains are ``Kp = I w^2``, ``Kd = 2 zeta I w`` with
    ``w = 2 pi gains_hz[group]`` (joint groups: injured leg, other leg, trunk, arms, assist) and
    ``I = 1 / (M^-1)_jj`` the hinge's effective inertia: of the free body in flight, of the body
    with the injured foot held in place once the designed leg force reaches a quarter body
    weight (bounded so that a hinge whose distal part comes loose stays stable), see
    :func:`tracking_gains`. The root *translation* is never actuated, so the total contact
    force is exactly ``M (a_com - g)``. The root *rotation* (``pelvis_rotation/tilt/list``) gets
    a balance-assist torque of the same form toward the reference pelvis orientation: a pure
    moment on the pelvis (reported as ``assist_{rotation,tilt,list}_Nm``). A pure moment on the
    pelvis does not enter the inverse dynamics of the legs (which depends on the segments below
    a joint and the foot load only), so the truth moment of every hinge is the torque applied
    to it.

Reference motion
    Designed to be consistent with Newton's laws, which is what lets moderate gains track it:

    * before initial contact (IC) of the injured foot the whole-body centre of mass (COM)
      follows the ballistic path through the designed COM velocity at IC (approach speed along
      world +x, which is therefore the heading frame's anterior axis, and descent speed);
    * from IC on the COM follows a spring-loaded inverted pendulum on the COP (the world
      origin, a fixed point of the flat foot at ``cop_fraction`` of heel-to-toe): the leg force
      acts along the line from the COP to the COM with the magnitude
      ``F = F_0 + k x (1 + c x')`` (preload ``F_0``, Hunt-Crossley spring of the compression
      ``x`` of the COP-COM distance from its IC value, optional push-off lengthening);
    * a balancing load is added to the leg force: a force at the COP perpendicular to the leg
      and a free moment that supply the rate of angular momentum the designed motion needs
      (iterated from the root-rotation residual of its inverse dynamics), limited to half the
      leg force, to :data:`BALANCE_FREE_MOMENT_M` times it and to :data:`FRICTION_USE` of the
      friction cone; what it cannot supply is left to the assist (mostly within about 20 ms of
      IC, where the leg force is still small, and near take-off);
    * the injured foot stays flat; before IC it moves with the COM's velocity and stops over
      the last ``foot_arrest_s`` (zero velocity and acceleration at IC), then stays in place;
      its ankle dorsiflexion and inversion and the knee flexion are solved (Newton's method)
      so that the model's COM is on the designed path; the hip angles follow from the designed
      pelvis orientation, the pelvis position from the leg chain;
    * every other angle (pelvis orientation, trunk, arms, the other leg, knee valgus and
      rotation and ankle rotation of the injured leg) follows designed knots joined by quintic
      smooth steps (:func:`profile_values`).

    On the time-step grid the reference velocities are backward differences and the
    accelerations central second differences: the pair that the semi-implicit Euler step
    reproduces exactly, so that the reference solves the discrete equations of motion under
    its feed-forward torques. The trial ends at the pendulum's take-off (or after
    ``stance_s``).

Recorded truth (1 kHz, one row per step)
    The state ``q``, ``v`` at the start of the step and the acceleration ``qacc`` MuJoCo
    computed there with the torques applied over the step (so every row satisfies the
    equations of motion); the applied generalised forces (every hinge's torque ``{coord}_Nm``
    and the assist); per foot the contact force as a force plate would record it: the sum of
    the contact forces on the foot's four spheres (``mj_contactForce`` rotated from each contact
    frame to the world), the COP on the ground plane z = 0 and the free moment about the
    vertical through the COP. COP and free moment are the exact equivalent of the contact
    wrench: with ``M_o = sum p_i x f_i``, ``cop_x = -M_o,y / F_z``, ``cop_y = M_o,x / F_z`` and
    ``T = M_o,z - (cop x F)_z``, so that ``(cop - o) x F + T e_z`` is the moment of the contacts
    about any point ``o``. A foot is in contact where its vertical force exceeds
    :data:`CONTACT_THRESHOLD_N`; where it carries less than :data:`MIN_COP_FORCE_N` the COP is
    put below the middle of its sole. The foot rocks slightly on its four spheres, so the
    recorded force fluctuates around the designed one from step to step (exactly, the truth
    is what the physics gave).

Tuning
    :func:`tune_design` searches the :data:`TUNED_FIELDS` of a design against its targets
    (quick pendulum estimate :func:`predict_table1`, corrected by simulations) and
    :func:`save_tuned` writes them into the design file; generation itself never searches.

Raw inputs
    :func:`degrade` resamples the exact coordinates to the frame times of a pose file
    (optionally with timing jitter), adds noise and per-angle offsets (:class:`NoiseModel`,
    :data:`LAB`, :data:`VIDEO`), and :func:`write_case` writes the BVH (with the truth model's
    own geometry, so segment lengths are right) and ``truth.parquet`` on the BVH's time base
    (frame k at k / rate s, the first frame at the start of the simulation, t = 0).
"""

from __future__ import annotations

import copy
import math
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd
import yaml
from scipy.integrate import solve_ivp

from . import conventions as cv
from .bodymodel import (
    FOOT_POINTS,
    BodyGeometry,
    anthropometry_table,
    build_mjcf,
    geometry_from_height,
    geometry_to_json,
)
from .bvh_export import write_bvh
from .engines import CoordinateMap, coordinate_map, load_pinocchio
from .grf import G_M_S2, GRAVITY, clean_mask, intervals
from .inverse_dynamics import mujoco_inverse_dynamics, root_residual_wrench
from .io import write_table
from .loads import SIDES, FootLoads

DESIGN_FILE = Path(__file__).with_name("data") / "groundtruth_cases.yaml"
#: Time step of the simulation, of its control and of the recorded truth.
PHYSICS_STEP_S = 0.001
CONTROL_STEP_S = PHYSICS_STEP_S
#: Iterations of MuJoCo's no-slip post-processing of the contact forces (no creep of the feet).
NOSLIP_ITERATIONS = 20
CONTACT_THRESHOLD_N = 20.0
#: A foot's first contact: gaps up to CONTACT_MERGE_S are filled, runs below CONTACT_MIN_S
#: dropped (for the IC time and the Table 1 summary; the ``contact`` column is the raw test).
CONTACT_MERGE_S = 0.005
CONTACT_MIN_S = 0.01
MIN_COP_FORCE_N = 1.0
#: Largest ratio of the balancing force to the leg force (and of the balancing free moment to
#: the leg force times 5 cm) in the designed foot load.
BALANCE_MAX_TILT = 0.5
#: Largest balancing free moment per newton of leg force (m).
BALANCE_FREE_MOMENT_M = 0.025
ASSIST_COORDINATES = tuple(name for name, _ in cv.ROOT_ROTATIONS)
KNEE_ANKLE_COORDINATES = tuple(
    name
    for side in SIDES
    for joint in ("knee", "ankle")
    for name, _ in cv.JOINT_HINGES[f"{side}_{joint}"]
)
HINGE_COORDINATES = tuple(name for joint in cv.JOINTS for name, _ in cv.JOINT_HINGES[joint])
#: Coordinates the reference solves for on the injured side (not designed by knots).
_SOLVED = ("ankle_dorsiflexion", "ankle_inversion", "knee_flexion")
_FROM_CHAIN = ("hip_flexion", "hip_adduction", "hip_int_rotation")
#: Midline and root coordinates whose sign flips when a design is mirrored to the left side.
_MIRROR_SIGN = (
    "pelvis_rotation",
    "pelvis_list",
    "lumbar_lateral_bending",
    "lumbar_axial_rotation",
    "thoracic_lateral_bending",
    "thoracic_axial_rotation",
    "neck_lateral_bending",
    "neck_axial_rotation",
)


# --------------------------------------------------------------------------------------------
# Designs
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class GroundTruthDesign:
    """One simulated case. Lengths m, speeds m/s, angles deg, times s (profiles: from IC).

    The injured foot is the ``injured`` side, the other leg swings. Lateral quantities are
    written for the injured side: ``foot_lateral_m`` > 0 puts the COP lateral of the COM at IC,
    ``foot_yaw_deg`` > 0 turns the foot's toes medially, and for a left injured side the
    profiles of ``_MIRROR_SIGN`` coordinates are negated (they are written for a right one).

    ``profiles``: coordinate -> knots ``[[t_from_ic_s, deg], ...]`` or a constant (deg); limb
    coordinates are named ``injured_<joint>_<axis>`` or ``other_<joint>_<axis>``. Coordinates
    without a profile stay at 0. ``gains_hz``: natural frequency of the PD per group
    (``injured_leg``, ``other_leg``, ``trunk``, ``arms``, ``assist``). ``targets``: the Table 1
    values the design is tuned to (see :func:`table1_summary` for the keys).
    """

    name: str
    description: str
    body_mass_kg: float
    height_m: float
    sex: str
    injured_side: str
    flight_s: float
    stance_s: float
    approach_speed_m_s: float
    descent_speed_m_s: float
    knee_flexion_ic_deg: float
    foot_ahead_m: float
    foot_lateral_m: float
    leg_stiffness_N_m: float
    leg_damping_s_m: float
    leg_preload_N: float = 200.0
    foot_yaw_deg: float = 0.0
    cop_fraction: float = 0.45
    push_off_m: float = 0.0
    push_off_start_s: float = 0.1
    push_off_end_s: float = 0.25
    end_at_takeoff: bool = True
    foot_arrest_s: float = 0.04
    foot_clearance_m: float = 0.0
    friction: float = 1.5
    solref: tuple[float, float] = (0.005, 1.0)
    solimp: tuple[float, ...] | None = None
    damping_ratio: float = 1.0
    gains_hz: Mapping[str, float] = field(default_factory=dict)
    profiles: Mapping[str, object] = field(default_factory=dict)
    targets: Mapping[str, float] = field(default_factory=dict)
    source: str = ""

    @property
    def other_side(self) -> str:
        return "left" if self.injured_side == "right" else "right"

    def to_dict(self) -> dict:
        out = asdict(self)
        out["solref"] = list(self.solref)
        out["solimp"] = None if self.solimp is None else list(self.solimp)
        out["gains_hz"] = dict(self.gains_hz)
        out["profiles"] = {k: copy.deepcopy(v) for k, v in self.profiles.items()}
        out["targets"] = dict(self.targets)
        return out


_DEFAULT_GAINS_HZ = {
    "injured_leg": 12.0,
    "other_leg": 8.0,
    "trunk": 8.0,
    "arms": 6.0,
    "assist": 6.0,
}


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def design_from_dict(name: str, data: Mapping) -> GroundTruthDesign:
    """A design from a mapping of its fields (unknown keys are an error)."""
    known = {f.name for f in fields(GroundTruthDesign)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValueError(f"design {name!r}: unknown keys {unknown}")
    values = dict(data)
    values["name"] = name
    if "solref" in values:
        values["solref"] = tuple(float(x) for x in values["solref"])
    if values.get("solimp") is not None:
        values["solimp"] = tuple(float(x) for x in values["solimp"])
    values["gains_hz"] = {**_DEFAULT_GAINS_HZ, **dict(values.get("gains_hz", {}))}
    design = GroundTruthDesign(**values)
    if design.injured_side not in SIDES:
        raise ValueError(f"design {name!r}: injured_side must be left or right")
    if design.flight_s < 0.1:
        raise ValueError(f"design {name!r}: flight_s must be at least 0.1 s")
    return design


def load_designs(path: str | Path = DESIGN_FILE) -> dict[str, GroundTruthDesign]:
    """Every design of the YAML file (``defaults`` merged under each entry of ``cases``)."""
    raw = yaml.safe_load(Path(path).read_text())
    defaults = raw.get("defaults", {})
    return {
        name: design_from_dict(name, _merge(defaults, case or {}))
        for name, case in raw["cases"].items()
    }


def load_design(name: str, path: str | Path = DESIGN_FILE) -> GroundTruthDesign:
    designs = load_designs(path)
    if name not in designs:
        raise KeyError(f"no ground-truth design {name!r} in {path}; have {sorted(designs)}")
    return designs[name]


# --------------------------------------------------------------------------------------------
# Smooth functions of time
# --------------------------------------------------------------------------------------------


def _smooth_step(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def profile_values(spec: object, t_from_ic_s: np.ndarray) -> np.ndarray:
    """A designed profile (knots or constant, degrees) at ``t_from_ic_s`` (N,): radians.

    Between knots a quintic smooth step (zero velocity and acceleration at both knots); before
    the first knot its value, after the last knot the last value.
    """
    t = np.asarray(t_from_ic_s, float)
    if isinstance(spec, int | float):
        return np.full(t.shape, np.deg2rad(float(spec)))
    knots = np.asarray(spec, float)
    if knots.ndim != 2 or knots.shape[1] != 2 or np.any(np.diff(knots[:, 0]) <= 0):
        raise ValueError(f"profile knots must be [[t, deg], ...] with increasing t: {spec!r}")
    out = np.full(t.shape, knots[0, 1])
    for (t0, y0), (t1, y1) in zip(knots[:-1], knots[1:], strict=True):
        inside = t >= t0
        out = np.where(inside, y0 + (y1 - y0) * _smooth_step((t - t0) / (t1 - t0)), out)
    return np.deg2rad(out)


def _quintic(p0, v0, a0, p1, v1, a1, duration: float) -> np.ndarray:
    """Coefficients (6, ...) of the quintic with the given end states over [0, duration]."""
    T = duration
    p0, v0, a0, p1, v1, a1 = (np.asarray(x, float) for x in (p0, v0, a0, p1, v1, a1))
    c3 = (20 * (p1 - p0) - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T**2) / (2 * T**3)
    c4 = (30 * (p0 - p1) + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T**2) / (2 * T**4)
    c5 = (12 * (p1 - p0) - 6 * (v1 + v0) * T - (a0 - a1) * T**2) / (2 * T**5)
    return np.stack([p0, v0, a0 / 2, c3, c4, c5])


def _poly(coeffs: np.ndarray, t: np.ndarray) -> np.ndarray:
    t = np.asarray(t, float)[:, None]
    return sum(coeffs[k][None, :] * t**k for k in range(len(coeffs)))


# --------------------------------------------------------------------------------------------
# Model
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class TruthModel:
    """The truth body: geometry, anthropometry, MJCF texts and loaded MuJoCo models."""

    geometry: BodyGeometry
    anthropometry: pd.DataFrame
    mjcf_contact: str
    mjcf_free: str
    mj: mujoco.MjModel
    mj_free: mujoco.MjModel
    cmap: CoordinateMap
    segment_mass_factors: dict[str, float]


def mismatched_anthropometry(
    table: pd.DataFrame, percent: float, seed: int
) -> tuple[pd.DataFrame, dict[str, float]]:
    """Segment masses scaled by seeded factors uniform in 1 +- percent/100, renormalised to
    the body mass; principal moments of inertia scale with the mass, COMs stay."""
    rng = np.random.default_rng([seed, 7919])
    factors = 1.0 + rng.uniform(-percent / 100.0, percent / 100.0, len(table))
    mass = table["mass_kg"].to_numpy(float)
    factors *= mass.sum() / (mass * factors).sum()
    out = table.copy()
    out["mass_kg"] = mass * factors
    for ax in ("xx", "yy", "zz"):
        out[f"i{ax}_kg_m2"] = table[f"i{ax}_kg_m2"].to_numpy(float) * factors
    out["source"] = out["source"] + f"; masses perturbed by up to {percent:g} % (seed {seed})"
    return out, dict(zip(table["segment"], factors.tolist(), strict=True))


def _simulation_options(xml: str, design: GroundTruthDesign) -> str:
    """The MJCF text with the simulation options of the truth: semi-implicit Euler, elliptic
    friction cones with the no-slip post-processing, the design's contact softness, and foot
    spheres that collide with the floor only (not with the other foot's spheres)."""
    root = ET.fromstring(xml)
    option = root.find("option")
    option.set("integrator", "Euler")
    option.set("cone", "elliptic")
    option.set("noslip_iterations", str(NOSLIP_ITERATIONS))
    for geom in root.iter("geom"):
        if geom.get("contype") != "1":
            continue
        geom.set("solref", " ".join(f"{x:.17g}" for x in design.solref))
        if design.solimp is not None:
            geom.set("solimp", " ".join(f"{x:.17g}" for x in design.solimp))
        if geom.get("name") != "floor":
            geom.set("conaffinity", "0")
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def truth_model(
    design: GroundTruthDesign, *, mass_mismatch_percent: float = 0.0, seed: int = 0
) -> TruthModel:
    """Build the truth model of a design (de Leva's parameters, optionally perturbed)."""
    geometry = geometry_from_height(design.height_m, design.sex)
    table = anthropometry_table(design.body_mass_kg, design.height_m, design.sex, geometry)
    factors = {s: 1.0 for s in cv.SEGMENTS}
    if mass_mismatch_percent > 0:
        table, factors = mismatched_anthropometry(table, mass_mismatch_percent, seed)
    common = {"model_name": f"groundtruth_{design.name}", "timestep_s": PHYSICS_STEP_S}
    xml_contact = _simulation_options(
        build_mjcf(table, geometry, contact=True, contact_friction=design.friction, **common),
        design,
    )
    xml_free = _simulation_options(build_mjcf(table, geometry, contact=False, **common), design)
    mj = mujoco.MjModel.from_xml_string(xml_contact)
    mj_free = mujoco.MjModel.from_xml_string(xml_free)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "model.xml"
        path.write_text(xml_free)
        cmap = coordinate_map(mj_free, load_pinocchio(path))
    return TruthModel(geometry, table, xml_contact, xml_free, mj, mj_free, cmap, factors)


class _Kinematics:
    """Whole-body COM of named coordinates through MuJoCo (one reusable MjData)."""

    def __init__(self, model: TruthModel):
        self.m = model.mj_free
        self.d = mujoco.MjData(self.m)
        self.cmap = model.cmap

    def com(self, q: np.ndarray) -> np.ndarray:
        self.d.qpos[:] = self.cmap.to_mujoco(q)
        mujoco.mj_kinematics(self.m, self.d)
        mujoco.mj_comPos(self.m, self.d)
        return self.d.subtree_com[1].copy()

    def sites(self, q: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
        self.d.qpos[:] = self.cmap.to_mujoco(q)
        mujoco.mj_kinematics(self.m, self.d)
        return np.array([self.d.site_xpos[self.m.site(n).id] for n in names])


# --------------------------------------------------------------------------------------------
# Reference motion
# --------------------------------------------------------------------------------------------

_INDEX = {name: k for k, name in enumerate(cv.COORDINATES)}


def _side_name(design: GroundTruthDesign, key: str) -> str:
    if key.startswith("injured_"):
        return f"{design.injured_side}_{key.removeprefix('injured_')}"
    if key.startswith("other_"):
        return f"{design.other_side}_{key.removeprefix('other_')}"
    return key


def designed_angles(design: GroundTruthDesign, t_from_ic_s: np.ndarray) -> np.ndarray:
    """(N, n) named coordinates from the profiles (solved coordinates and translations 0)."""
    out = np.zeros((len(t_from_ic_s), len(cv.COORDINATES)))
    solved = {f"{design.injured_side}_{s}" for s in _SOLVED + _FROM_CHAIN}
    for key, spec in design.profiles.items():
        coord = _side_name(design, key)
        if coord not in _INDEX or coord in cv.ROOT_TRANSLATIONS:
            raise ValueError(f"design {design.name!r}: no designable coordinate {key!r}")
        if coord in solved:
            raise ValueError(f"design {design.name!r}: {key!r} is solved, not designed")
        sign = -1.0 if design.injured_side == "left" and coord in _MIRROR_SIGN else 1.0
        out[:, _INDEX[coord]] = sign * profile_values(spec, t_from_ic_s)
    return out


@dataclass(frozen=True, eq=False)
class Reference:
    """The designed motion on the time-step grid: named q, v, a (N, n), the COM path,
    the designed load of the injured foot (force (N, 3) at ``cop_m``), IC and end times."""

    time_s: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    com_m: np.ndarray
    force_N: np.ndarray
    leg_force_N: np.ndarray
    free_moment_Nm: np.ndarray
    cop_m: np.ndarray
    ic_time_s: float
    end_time_s: float


class _LegSolver:
    """Angles of the injured leg that put the model's COM on a target, the foot given."""

    def __init__(self, design: GroundTruthDesign, model: TruthModel):
        self.side = design.injured_side
        self.kin = _Kinematics(model)
        g = model.geometry
        self.c_ankle = g.joint_centres[f"{self.side}_ankle"]
        self.c_knee = g.joint_centres[f"{self.side}_knee"]
        self.c_hip = g.joint_centres[f"{self.side}_hip"]
        s = self.side
        self.i_ankle = [_INDEX[f"{s}_ankle_{a}"] for a in ("dorsiflexion", "inversion")]
        self.i_ankle_rot = _INDEX[f"{s}_ankle_int_rotation"]
        self.i_knee = [_INDEX[f"{s}_knee_{a}"] for a in ("flexion", "valgus", "int_rotation")]
        self.i_hip = [_INDEX[f"{s}_hip_{a}"] for a in ("flexion", "adduction", "int_rotation")]
        self.i_root = [_INDEX[n] for n, _ in cv.ROOT_ROTATIONS]
        self.i_trans = [_INDEX[n] for n in cv.ROOT_TRANSLATIONS]

    def pose(self, base: np.ndarray, ankle_pos: np.ndarray, foot_rot: np.ndarray, u: np.ndarray):
        """Full q from the designed angles ``base``, the foot pose and u = (dorsiflexion,
        inversion, knee flexion) of the injured leg."""
        q = base.copy()
        q[self.i_ankle] = u[:2]
        q[self.i_knee[0]] = u[2]
        ankle = q[[*self.i_ankle, self.i_ankle_rot]]
        r_shank = foot_rot @ cv.joint_rotation(f"{self.side}_ankle", ankle).T
        r_thigh = r_shank @ cv.joint_rotation(f"{self.side}_knee", q[self.i_knee]).T
        r_pelvis = cv.root_rotation(q[self.i_root])
        knee = ankle_pos - r_shank @ self.c_ankle
        hip = knee - r_thigh @ self.c_knee
        q[self.i_trans] = hip - r_pelvis @ self.c_hip
        q[self.i_hip] = cv.joint_angles(f"{self.side}_hip", r_pelvis.T @ r_thigh)
        return q

    def solve(self, base, ankle_pos, foot_rot, target, u0, *, fixed_knee: float | None = None):
        """Newton iterations on the COM (all three components, or x and y with the knee fixed:
        then the COM height is the result). Returns (u, q, com)."""
        u = np.array(u0, float)
        if fixed_knee is not None:
            u[2] = fixed_knee
        free = [0, 1] if fixed_knee is not None else [0, 1, 2]
        rows = [0, 1] if fixed_knee is not None else [0, 1, 2]
        for _ in range(50):
            q = self.pose(base, ankle_pos, foot_rot, u)
            com = self.kin.com(q)
            r = (com - target)[rows]
            if np.max(np.abs(r)) < 1e-11:
                return u, q, com
            jac = np.empty((len(rows), len(free)))
            for j, k in enumerate(free):
                du = u.copy()
                du[k] += 1e-7
                jac[:, j] = (self.kin.com(self.pose(base, ankle_pos, foot_rot, du)) - com)[
                    rows
                ] / 1e-7
            step = np.linalg.solve(jac, -r)
            u[free] += np.clip(step, -0.2, 0.2)
        raise RuntimeError(f"leg solution did not converge (COM error {np.abs(r).max():.2e} m)")


def _foot_rotation(design: GroundTruthDesign) -> np.ndarray:
    sign = 1.0 if design.injured_side == "right" else -1.0
    return cv.elementary_rotation("z", np.deg2rad(sign * design.foot_yaw_deg))


def _lateral(design: GroundTruthDesign) -> np.ndarray:
    """Unit vector lateral of the injured foot in the heading frame (world)."""
    return np.array([0.0, -1.0 if design.injured_side == "right" else 1.0, 0.0])


def _leg_force(design, t_rel, com, vel, cop, rest_length):
    """Designed leg force (3,) at time from IC ``t_rel`` and its magnitude."""
    r = com - cop
    length = float(np.linalg.norm(r))
    unit = r / length
    extra = 0.0
    rate_extra = 0.0
    if design.push_off_m:
        span = design.push_off_end_s - design.push_off_start_s
        s = (t_rel - design.push_off_start_s) / span
        if 0.0 < s < 1.0:
            extra = design.push_off_m * float(_smooth_step(np.array(s)))
            rate_extra = design.push_off_m * 30.0 * s**2 * (1.0 - s) ** 2 / span
        elif s >= 1.0:
            extra = design.push_off_m
    x = rest_length + extra - length
    x_dot = rate_extra - float(unit @ vel)
    k = design.leg_stiffness_N_m
    spring = k * x * (1.0 + design.leg_damping_s_m * x_dot) if x > 0.0 else k * x
    magnitude = max(0.0, design.leg_preload_N + spring)
    return magnitude * unit, magnitude


@dataclass(frozen=True)
class _Balance:
    """Load added to the leg force so that the GRF supplies the designed motion's rate of
    angular momentum: force (N, 3) at the COP and free moment (N,) at times from IC."""

    t_rel_s: np.ndarray
    force_N: np.ndarray
    free_moment_Nm: np.ndarray

    def force_at(self, t_rel: float) -> np.ndarray:
        return np.array([np.interp(t_rel, self.t_rel_s, self.force_N[:, k]) for k in range(3)])


def _pendulum(design, mass, com_ic, vel_ic, duration, balance: _Balance | None, terminal):
    """Integrate the spring-loaded pendulum on the COP (world origin) from IC."""
    cop = np.zeros(3)
    rest = float(np.linalg.norm(com_ic - cop))

    def rhs(t, y):
        force, _ = _leg_force(design, t, y[:3], y[3:], cop, rest)
        if balance is not None:
            force = force + balance.force_at(t)
        return np.concatenate([y[3:], force / mass + GRAVITY])

    def takeoff(t, y):
        if t < 0.03:
            return 1.0
        return _leg_force(design, t, y[:3], y[3:], cop, rest)[1] - 1e-3

    takeoff.terminal = True
    takeoff.direction = -1
    sol = solve_ivp(
        rhs,
        (0.0, duration),
        np.concatenate([com_ic, vel_ic]),
        method="DOP853",
        rtol=1e-11,
        atol=1e-12,
        dense_output=True,
        events=takeoff if terminal else None,
        max_step=0.001,
    )
    if not sol.success:
        raise RuntimeError(f"pendulum integration failed: {sol.message}")
    return sol, rest


def _foot_path(design, ankle_ic, vel_ic, t_rel) -> np.ndarray:
    """Ankle centre (N, 3) of the injured foot, fixed from IC on.

    Before IC the foot moves with the velocity ``sigma(t) (v_ic + beta g (t - t_ic))``:
    ``sigma`` is 1 until ``foot_arrest_s`` before IC and falls to 0 at IC by a quintic smooth
    step (velocity and acceleration vanish at IC); ``beta = min(1, 1.6 v_down / (g T))`` (T the
    flight before IC) lets the foot follow the COM's fall as far as it stays above the ground.
    ``foot_clearance_m (-t_rel / T)^3`` lifts the foot further early in the flight.
    """
    P = np.polynomial.Polynomial
    tau = design.foot_arrest_s
    flight = design.flight_s
    s = P([1.0, 1.0 / tau])  # (t - t_ic) / tau + 1: 0 at the start of the arrest, 1 at IC
    sigma = 1.0 - s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
    beta = min(1.0, 1.6 * max(-vel_ic[2], 0.0) / (G_M_S2 * flight))
    out = np.tile(ankle_ic, (len(t_rel), 1))
    before = t_rel < 0.0
    for k in range(3):
        velocity = P([vel_ic[k], beta * GRAVITY[k]])
        arrest = (velocity * sigma).integ()  # zero at t = t_ic
        free = velocity.integ()
        at_arrest_start = arrest(-tau) - free(-tau)
        x = np.where(t_rel >= -tau, arrest(t_rel), free(t_rel) + at_arrest_start)
        out[:, k] = np.where(before, ankle_ic[k] + x, ankle_ic[k])
    lift = design.foot_clearance_m * np.clip(-t_rel / flight, 0.0, None) ** 3
    out[:, 2] += np.where(before, lift, 0.0)
    return out


def _balance_load(
    r: np.ndarray, moment: np.ndarray, weight: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Force F (N, 3) perpendicular to ``r`` (COP - COM) and free moment T (N,) with
    ``r x F + T e_z = moment``, both scaled by ``weight`` (N,)."""
    n = len(r)
    a = np.zeros((n, 4, 4))
    a[:, 0, 1], a[:, 0, 2] = -r[:, 2], r[:, 1]
    a[:, 1, 0], a[:, 1, 2] = r[:, 2], -r[:, 0]
    a[:, 2, 0], a[:, 2, 1] = -r[:, 1], r[:, 0]
    a[:, 2, 3] = 1.0
    a[:, 3, :3] = r
    b = np.concatenate([moment, np.zeros((n, 1))], axis=1)
    x = np.linalg.solve(a, b[..., None])[..., 0] * weight[:, None]
    return x[:, :3], x[:, 3]


@dataclass(frozen=True, eq=False)
class _Setup:
    design: GroundTruthDesign
    solver: _LegSolver
    foot_rot: np.ndarray
    ankle_ic: np.ndarray
    u_ic: np.ndarray
    com_ic: np.ndarray
    vel_ic: np.ndarray
    mass: float


def _setup(design: GroundTruthDesign, model: TruthModel) -> _Setup:
    """The state at IC: COP at the world origin, the flat foot's ankle above it, the COM
    offset from the COP as designed and its height from the knee flexion at IC."""
    solver = _LegSolver(design, model)
    foot_rot = _foot_rotation(design)
    side = design.injured_side
    heel = model.geometry.foot_points[f"{side}_heel"]
    toe = model.geometry.foot_points[f"{side}_toe"]
    ankle_ic = -(foot_rot @ (heel + design.cop_fraction * (toe - heel)))
    offset = np.array([-design.foot_ahead_m, 0.0, 0.0]) - design.foot_lateral_m * _lateral(design)
    u_ic, _, com_ic = solver.solve(
        designed_angles(design, np.array([0.0]))[0],
        ankle_ic,
        foot_rot,
        np.array([offset[0], offset[1], 0.0]),
        np.zeros(3),
        fixed_knee=np.deg2rad(design.knee_flexion_ic_deg),
    )
    vel_ic = np.array([design.approach_speed_m_s, 0.0, -design.descent_speed_m_s])
    mass = float(model.anthropometry["mass_kg"].sum())
    return _Setup(design, solver, foot_rot, ankle_ic, u_ic, com_ic, vel_ic, mass)


def design_reference(
    design: GroundTruthDesign, model: TruthModel, *, iterations: int = 4
) -> Reference:
    """The reference motion of a design (see the module docstring).

    After a first pass with the leg force alone, ``iterations`` passes add to the
    designed load a force at the COP perpendicular to the leg and a free moment that supply
    the rate of angular momentum the designed motion needs (the root-rotation residual of its
    inverse dynamics), limited so that the force stays near the leg's line (see
    :data:`BALANCE_MAX_TILT`). What is left is the feed-forward part of the balance assist
    (mostly around IC, where the leg force is still small).
    """
    setup = _setup(design, model)
    sol, _ = _pendulum(
        design,
        setup.mass,
        setup.com_ic,
        setup.vel_ic,
        design.stance_s,
        None,
        terminal=design.end_at_takeoff,
    )
    n_end = int(math.floor((design.flight_s + float(sol.t[-1])) / PHYSICS_STEP_S + 1e-9))
    balance = None
    for iteration in range(iterations + 1):
        ref = _reference_pass(setup, n_end, balance)
        if iteration == iterations:
            low = min(_sole_height(setup, q, design.other_side) for q in ref.q[::5])
            if low < 0.25 * MIN_CLEARANCE_M:
                raise ValueError(
                    f"design {design.name!r}: the {design.other_side} foot comes within "
                    f"{low * 1000:.0f} mm of the ground; lift it (other_hip/knee profiles)"
                )
            return ref
        balance = _balance_update(ref, feed_forward(design, model, ref), design.friction)
    raise AssertionError("unreachable")


def predict_table1(design: GroundTruthDesign, model: TruthModel, step_s: float = 0.002) -> dict:
    """Quick estimate of the Table 1 quantities from the pendulum alone (no balancing load,
    no simulation): peak vertical leg force, AP and ML force then, knee flexion range and
    heading change where the vertical force exceeds :data:`CONTACT_THRESHOLD_N`."""
    setup = _setup(design, model)
    sol, rest = _pendulum(
        design,
        setup.mass,
        setup.com_ic,
        setup.vel_ic,
        design.stance_s,
        None,
        terminal=design.end_at_takeoff,
    )
    t = np.arange(0.0, float(sol.t[-1]), step_s)
    y = sol.sol(t).T
    force = np.array(
        [
            _leg_force(design, ti, yi[:3], yi[3:], np.zeros(3), rest)[0]
            for ti, yi in zip(t, y, strict=True)
        ]
    )
    k = int(np.argmax(force[:, 2]))
    base = designed_angles(design, t)
    knee = np.empty(len(t))
    u = setup.u_ic.copy()
    clearance = []
    for i in range(len(t)):
        u, q, _ = setup.solver.solve(base[i], setup.ankle_ic, setup.foot_rot, y[i, :3], u)
        knee[i] = u[2]
        if i % 5 == 0:
            clearance.append(_sole_height(setup, q, design.other_side))
    # The flight: the injured leg must reach the foot's path (raises if it does not).
    t_flight = np.linspace(-design.flight_s, 0.0, 13)[:-1]
    base_flight = designed_angles(design, t_flight)
    ankle_flight = _foot_path(design, setup.ankle_ic, setup.vel_ic, t_flight)
    com_flight = setup.com_ic + setup.vel_ic * t_flight[:, None]
    com_flight += 0.5 * GRAVITY * t_flight[:, None] ** 2
    u = setup.u_ic.copy()
    flight_knee = []
    for i in range(len(t_flight) - 1, -1, -1):
        u, q, _ = setup.solver.solve(
            base_flight[i], ankle_flight[i], setup.foot_rot, com_flight[i], u
        )
        flight_knee.append(u[2])
        clearance.append(_sole_height(setup, q, design.other_side))
    loaded = np.flatnonzero(force[:, 2] > CONTACT_THRESHOLD_N)
    first, last = int(loaded[0]), int(loaded[-1])
    knee = knee[first : last + 1]
    medial = -_lateral(design)
    end_vel = y[last, 3:5]
    turn = np.arctan2(end_vel[1], end_vel[0]) * (1.0 if design.injured_side == "right" else -1.0)
    return {
        "heading_change_deg": float(np.rad2deg(turn)),
        "max_vertical_grf_N": float(force[k, 2]),
        "ap_grf_at_max_N": float(force[k, 0]),
        "ml_grf_at_max_N": float(force[k] @ medial),
        "knee_flexion_min_deg": float(np.rad2deg(knee.min())),
        "knee_flexion_max_deg": float(np.rad2deg(knee.max())),
        "contact_duration_s": float(t[last] - t[first]),
        "flight_knee_flexion_min_deg": float(np.rad2deg(min(flight_knee))),
        "other_foot_clearance_m": float(min(clearance)),
        "friction_ratio_max": float(
            np.max(np.linalg.norm(force[first : last + 1, :2], axis=1) / force[first : last + 1, 2])
        ),
    }


def _sole_height(setup: _Setup, q: np.ndarray, side: str) -> float:
    """Lowest point of a foot's contact spheres above the ground (m)."""
    names = tuple(f"{side}_{p}" for p in FOOT_POINTS)
    return float(setup.solver.kin.sites(q, names)[:, 2].min())


def _balance_update(ref: Reference, ff: np.ndarray, friction: float) -> _Balance:
    """The next balancing load: the previous one plus the root-rotation residual of the
    reference's inverse dynamics, from IC on, within the limits of BALANCE_MAX_TILT and of
    FRICTION_USE of the friction cone."""
    _, moment = root_residual_wrench(ref.q, ff)
    r = ref.cop_m - ref.com_m
    applied = np.cross(r, ref.force_N - ref.leg_force_N)
    applied[:, 2] += ref.free_moment_Nm
    leg = np.linalg.norm(ref.leg_force_N, axis=1)
    t_rel = ref.time_s - ref.ic_time_s
    force, free = _balance_load(r, applied + moment, np.where(t_rel >= 0.0, 1.0, 0.0))
    size = np.linalg.norm(force, axis=1)
    cap = BALANCE_MAX_TILT * leg
    scale = np.where(size > cap, cap / np.maximum(size, 1e-300), 1.0)
    # Keep the total force inside FRICTION_USE of the friction cone (bisection on the scale).
    limit = FRICTION_USE * friction
    lo, hi = np.zeros_like(scale), scale
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        total = ref.leg_force_N + mid[:, None] * force
        inside = np.linalg.norm(total[:, :2], axis=1) <= limit * total[:, 2]
        lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
    total = ref.leg_force_N + scale[:, None] * force
    ok = np.linalg.norm(total[:, :2], axis=1) <= limit * total[:, 2]
    scale = np.where(ok, scale, lo)
    free_cap = BALANCE_FREE_MOMENT_M * leg
    return _Balance(t_rel, force * scale[:, None], np.clip(free, -free_cap, free_cap))


def _reference_pass(setup: _Setup, n_end: int, bal: _Balance | None) -> Reference:
    design, solver, foot_rot = setup.design, setup.solver, setup.foot_rot
    ankle_ic, u_ic, com_ic, vel_ic = setup.ankle_ic, setup.u_ic, setup.com_ic, setup.vel_ic
    mass = setup.mass
    h = PHYSICS_STEP_S
    t_ic = design.flight_s
    # Grid with one extra sample either side for the differences.
    time = np.arange(-1, n_end + 2) * h
    t_rel = time - t_ic
    sol, rest = _pendulum(design, mass, com_ic, vel_ic, float(t_rel[-1]) + h, bal, terminal=False)
    base = designed_angles(design, t_rel)
    com = np.empty((len(time), 3))
    leg = np.zeros((len(time), 3))
    extra = np.zeros((len(time), 3))
    free = np.zeros(len(time))
    pre = t_rel < 0.0
    dt = t_rel[pre][:, None]
    com[pre] = com_ic + vel_ic * dt + 0.5 * GRAVITY * dt**2
    for i in np.flatnonzero(~pre):
        y = sol.sol(t_rel[i])
        com[i] = y[:3]
        leg[i] = _leg_force(design, t_rel[i], y[:3], y[3:], np.zeros(3), rest)[0]
        if bal is not None:
            extra[i] = bal.force_at(t_rel[i])
            free[i] = np.interp(t_rel[i], bal.t_rel_s, bal.free_moment_Nm)
    # The injured foot moves with the COM and stops over the last foot_arrest_s before IC.
    ankle = _foot_path(design, ankle_ic, vel_ic, t_rel)
    q = np.empty_like(base)
    i_ic = int(np.flatnonzero(~pre)[0])
    u = u_ic.copy()
    for i in range(i_ic, len(time)):
        u, q[i], _ = solver.solve(base[i], ankle[i], foot_rot, com[i], u)
    u = u_ic.copy()
    for i in range(i_ic - 1, -1, -1):
        u, q[i], _ = solver.solve(base[i], ankle[i], foot_rot, com[i], u)
    # Velocities are backward and accelerations central differences: the pair that the
    # semi-implicit Euler integration of the simulation reproduces exactly on the grid.
    inner = slice(1, -1)
    return Reference(
        time_s=time[inner],
        q=q[inner],
        v=(q[1:-1] - q[:-2]) / h,
        a=(q[2:] - 2 * q[1:-1] + q[:-2]) / h**2,
        com_m=com[inner],
        force_N=(leg + extra)[inner],
        leg_force_N=leg[inner],
        free_moment_Nm=free[inner],
        cop_m=np.zeros((len(time) - 2, 3)),
        ic_time_s=t_ic,
        end_time_s=float(time[-2]),
    )


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------


def _gain_group(design: GroundTruthDesign, coord: str) -> str:
    if coord in ASSIST_COORDINATES:
        return "assist"
    for side in SIDES:
        if coord.startswith(f"{side}_"):
            leg = any(coord.startswith(f"{side}_{j}_") for j in ("hip", "knee", "ankle"))
            if not leg:
                return "arms"
            return "injured_leg" if side == design.injured_side else "other_leg"
    return "trunk"


def tracking_gains(
    design: GroundTruthDesign, model: TruthModel, q: np.ndarray, *, foot_fixed: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """PD gains (Kp N m/rad, Kd N m s/rad), named order, at posture ``q``; 0 on translations.

    ``Kp = I w^2`` and ``Kd = 2 zeta I w`` with ``I = 1 / (M^-1)_jj``, the inertia the hinge
    feels when every other coordinate is free (with ``foot_fixed``: when the injured foot is
    held in place, ``M^-1`` then being the inverse inertia on the motions that keep it
    there), and ``w = 2 pi gains_hz[group]``.
    """
    m = model.mj_free
    d = mujoco.MjData(m)
    d.qpos[:] = model.cmap.to_mujoco(q)
    mujoco.mj_forward(m, d)
    mass = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, mass)
    if foot_fixed:
        jac_p, jac_r = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacBody(m, d, jac_p, jac_r, m.body(f"{design.injured_side}_foot").id)
        _, sv, vt = np.linalg.svd(np.vstack([jac_p, jac_r]))
        basis = vt[int(np.sum(sv > 1e-9 * sv[0])) :].T
        inverse = basis @ np.linalg.solve(basis.T @ mass @ basis, basis.T)
    else:
        inverse = np.linalg.inv(mass)
    inertia = model.cmap.from_mujoco(1.0 / np.maximum(np.diag(inverse), 1e-12))
    kp = np.zeros(len(cv.COORDINATES))
    kd = np.zeros(len(cv.COORDINATES))
    for k, coord in enumerate(cv.COORDINATES):
        if coord in cv.ROOT_TRANSLATIONS:
            continue
        w = 2.0 * np.pi * float(design.gains_hz[_gain_group(design, coord)])
        kp[k] = inertia[k] * w**2
        kd[k] = 2.0 * design.damping_ratio * inertia[k] * w
    return kp, kd


def _gain_hz(design: GroundTruthDesign) -> np.ndarray:
    return np.array(
        [
            0.0 if c in cv.ROOT_TRANSLATIONS else float(design.gains_hz[_gain_group(design, c)])
            for c in cv.COORDINATES
        ]
    )


def _scheduled_gains(design, model, ref: Reference) -> tuple[np.ndarray, np.ndarray]:
    """Gains (N, n) on the reference grid: those of the free body in flight, those with the
    injured foot held in place once the designed leg force reaches a quarter body weight
    (linear in the force in between). The assist keeps its flight gains."""
    i_ic = int(round(ref.ic_time_s / PHYSICS_STEP_S))
    kp_f, kd_f = tracking_gains(design, model, ref.q[i_ic])
    i_mid = min(i_ic + int(round(0.05 / PHYSICS_STEP_S)), len(ref.q) - 1)
    kp_s, kd_s = tracking_gains(design, model, ref.q[i_mid], foot_fixed=True)
    # Bounded so that a hinge whose distal body comes loose (the foot rolling on an edge)
    # stays stable with the explicit 1 kHz control: Kp h^2 / I and Kd h / I below the
    # STABLE_* fractions, I the free-body inertia of the gains in flight.
    inertia = kp_f / np.maximum((2.0 * np.pi * _gain_hz(design)) ** 2, 1e-300)
    h = CONTROL_STEP_S
    kp_s = np.minimum(kp_s, np.maximum(kp_f, STABLE_KP * inertia / h**2))
    kd_s = np.minimum(kd_s, np.maximum(kd_f, STABLE_KD * inertia / h))
    root = [_INDEX[c] for c in ASSIST_COORDINATES]
    kp_s[root], kd_s[root] = kp_f[root], kd_f[root]
    mass = float(model.anthropometry["mass_kg"].sum())
    w = np.clip(np.linalg.norm(ref.leg_force_N, axis=1) / (0.25 * mass * G_M_S2), 0.0, 1.0)
    if SCHEDULE_HOLD:
        w = np.maximum.accumulate(w)
    w = w[:, None]
    return kp_f + w * (kp_s - kp_f), kd_f + w * (kd_s - kd_f)


def feed_forward(design: GroundTruthDesign, model: TruthModel, ref: Reference) -> np.ndarray:
    """Inverse dynamics of the reference with its designed foot load: (N, n), named order.

    The translation components are the force the reference motion would need on the root
    beyond the designed load (zero up to the differencing error); they are not applied.
    """
    n = len(ref.time_s)
    side = design.injured_side
    loaded = np.linalg.norm(ref.force_N, axis=1) > 0.0
    zeros3 = {s: np.zeros((n, 3)) for s in SIDES}
    loads = FootLoads(
        time_s=ref.time_s,
        force_N={**zeros3, side: ref.force_N},
        cop_m={**zeros3, side: ref.cop_m},
        free_moment_Nm={s: (ref.free_moment_Nm if s == side else np.zeros(n)) for s in SIDES},
        contact={s: (loaded if s == side else np.zeros(n, bool)) for s in SIDES},
    )
    return mujoco_inverse_dynamics(model.mj_free, model.cmap, ref.q, ref.v, ref.a, loads)


@dataclass(frozen=True, eq=False)
class TruthResult:
    """A simulated case. ``table``: the 1 kHz truth (see :func:`truth_columns`); ``q``, ``v``,
    ``qacc``, ``applied_Nm`` (N, n) named order; ``initial_qpos``/``initial_qvel`` (n,) the
    start state; ``ic_time_s`` the first sample with the injured foot in contact; ``summary``
    the Table 1 quantities of :func:`table1_summary`."""

    design: GroundTruthDesign
    model: TruthModel
    reference: Reference
    table: pd.DataFrame
    time_s: np.ndarray
    q: np.ndarray
    v: np.ndarray
    qacc: np.ndarray
    applied_Nm: np.ndarray
    initial_q: np.ndarray
    initial_v: np.ndarray
    ic_time_s: float
    summary: dict
    seed: int
    mass_mismatch_percent: float

    @property
    def geometry(self) -> BodyGeometry:
        return self.model.geometry

    @property
    def anthropometry(self) -> pd.DataFrame:
        return self.model.anthropometry


def _foot_contacts(m: mujoco.MjModel, d: mujoco.MjData, foot_body: dict[int, str]):
    """Per side: list of (world point, world force on the foot) of the current contacts."""
    out = {s: [] for s in SIDES}
    f6 = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if b2 in foot_body and b1 == 0:
            side, sign = foot_body[b2], 1.0
        elif b1 in foot_body and b2 == 0:
            side, sign = foot_body[b1], -1.0
        else:
            raise RuntimeError(
                f"unexpected contact between {m.body(b1).name} and {m.body(b2).name}"
            )
        mujoco.mj_contactForce(m, d, i, f6)
        force = sign * (c.frame.reshape(3, 3).T @ f6[:3])
        out[side].append((c.pos.copy(), force))
    return out


def _plate(points_forces, sole_centre: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Force (3,), COP on z = 0 (3,) and free moment of one foot's contacts."""
    if not points_forces:
        return np.zeros(3), np.array([sole_centre[0], sole_centre[1], 0.0]), 0.0
    p = np.array([x for x, _ in points_forces])
    f = np.array([y for _, y in points_forces])
    force = f.sum(axis=0)
    moment = np.cross(p, f).sum(axis=0)
    if force[2] < MIN_COP_FORCE_N:
        return force, np.array([sole_centre[0], sole_centre[1], 0.0]), 0.0
    cop = np.array([-moment[1] / force[2], moment[0] / force[2], 0.0])
    free = float(moment[2] - (cop[0] * force[1] - cop[1] * force[0]))
    return force, cop, free


def _run(
    model: TruthModel,
    q0: np.ndarray,
    v0: np.ndarray,
    n_samples: int,
    control,
    *,
    contact: bool = True,
):
    """Step the contact model (or the contact-free one) from (q0, v0) ``n_samples`` times.

    ``control(k, q, v) -> tau`` (n,) named order gives the generalised force applied over
    step k. Returns q, v, qacc, tau (N, n) at the step starts and the foot contacts; raises
    RuntimeError if MuJoCo reports an unstable acceleration.
    """
    m, cmap = (model.mj if contact else model.mj_free), model.cmap
    d = mujoco.MjData(m)
    d.qpos[:] = cmap.to_mujoco(q0)
    d.qvel[:] = cmap.to_mujoco(v0)
    n = len(cv.COORDINATES)
    out = {k: np.empty((n_samples, n)) for k in ("q", "v", "qacc", "tau")}
    contacts = []
    foot_body = {int(m.body(f"{s}_foot").id): s for s in SIDES}
    for k in range(n_samples):
        q = cmap.from_mujoco(d.qpos).copy()
        v = cmap.from_mujoco(d.qvel).copy()
        tau = np.asarray(control(k, q, v), float)
        d.qfrc_applied[:] = cmap.to_mujoco(tau)
        mujoco.mj_step(m, d)
        out["q"][k], out["v"][k], out["tau"][k] = q, v, tau
        out["qacc"][k] = cmap.from_mujoco(d.qacc)
        contacts.append(_foot_contacts(m, d, foot_body))
        unstable = d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number > 0
        if unstable or not np.all(np.isfinite(d.qpos)):
            raise RuntimeError(f"simulation diverged at control sample {k}")
    return out, contacts


def replay(truth: TruthResult, n_samples: int | None = None) -> np.ndarray:
    """Re-run the contact model open loop with the recorded applied forces: q (N, n)."""
    n = len(truth.time_s) if n_samples is None else int(n_samples)
    out, _ = _run(
        truth.model, truth.initial_q, truth.initial_v, n, lambda k, q, v: truth.applied_Nm[k]
    )
    return out["q"]


def simulate_truth(
    design: GroundTruthDesign,
    *,
    seed: int = 0,
    mass_mismatch_percent: float = 0.0,
) -> TruthResult:
    """Simulate a design: the reference, its feed-forward, the tracking run and the truth.

    ``seed`` only selects the mass perturbation of ``mass_mismatch_percent`` (the simulation
    itself is deterministic).
    """
    model = truth_model(design, mass_mismatch_percent=mass_mismatch_percent, seed=seed)
    ref = design_reference(design, model)
    ff = feed_forward(design, model, ref)
    kp, kd = _scheduled_gains(design, model, ref)
    translations = [_INDEX[c] for c in cv.ROOT_TRANSLATIONS]
    n_samples = int(round(ref.end_time_s / CONTROL_STEP_S)) + 1

    def control(k, q, v):
        tau = ff[k] + kp[k] * (ref.q[k] - q) + kd[k] * (ref.v[k] - v)
        tau[translations] = 0.0
        return tau

    out, contacts = _run(model, ref.q[0], ref.v[0], n_samples, control)
    time = np.arange(n_samples) * CONTROL_STEP_S
    table = _truth_table(design, model, time, out, contacts)
    run = _first_contact_run(table, design.injured_side)
    if run is None:
        raise RuntimeError(f"design {design.name!r}: the injured foot never touches the ground")
    ic_time = float(time[run[0]])
    result = TruthResult(
        design=design,
        model=model,
        reference=ref,
        table=table,
        time_s=time,
        q=out["q"],
        v=out["v"],
        qacc=out["qacc"],
        applied_Nm=out["tau"],
        initial_q=ref.q[0].copy(),
        initial_v=ref.v[0].copy(),
        ic_time_s=ic_time,
        summary={},
        seed=int(seed),
        mass_mismatch_percent=float(mass_mismatch_percent),
    )
    return replace(result, summary=table1_summary(result))


def _first_contact_run(table: pd.DataFrame, side: str) -> tuple[int, int] | None:
    """(start, stop) sample indices of a foot's first contact: the samples with ``contact``,
    gaps of up to :data:`CONTACT_MERGE_S` filled and runs shorter than
    :data:`CONTACT_MIN_S` dropped (a touch of the sole just before the loading is part of it).
    """
    dt = float(table["time_s"].iloc[1] - table["time_s"].iloc[0])
    mask = clean_mask(table[f"{side}_contact"].to_numpy(bool), dt, CONTACT_MIN_S, CONTACT_MERGE_S)
    runs = intervals(mask)
    return runs[0] if runs else None


def coordinate_column(coord: str, suffix: str = "") -> str:
    return f"{coord}_{cv.coordinate_unit(coord)}{suffix}"


def _truth_table(design, model, time, out, contacts) -> pd.DataFrame:
    kin = _Kinematics(model)
    g = model.geometry
    cols: dict[str, np.ndarray] = {"time_s": time}
    n = len(time)
    for side in SIDES:
        force = np.empty((n, 3))
        cop = np.empty((n, 3))
        free = np.empty(n)
        heel, toe = g.foot_points[f"{side}_heel"], g.foot_points[f"{side}_toe"]
        for k in range(n):
            r = kin.d
            kin.d.qpos[:] = model.cmap.to_mujoco(out["q"][k])
            mujoco.mj_kinematics(kin.m, r)
            foot = kin.m.body(f"{side}_foot").id
            centre = r.xpos[foot] + r.xmat[foot].reshape(3, 3) @ (0.5 * (heel + toe))
            force[k], cop[k], free[k] = _plate(contacts[k][side], centre)
        for i, a in enumerate("xyz"):
            cols[f"{side}_grf_{a}_N"] = force[:, i]
        for i, a in enumerate("xyz"):
            cols[f"{side}_cop_{a}_m"] = cop[:, i]
        cols[f"{side}_free_moment_Nm"] = free
        cols[f"{side}_contact"] = force[:, 2] > CONTACT_THRESHOLD_N
    for a in "xyz":
        cols[f"grf_{a}_N"] = cols[f"left_grf_{a}_N"] + cols[f"right_grf_{a}_N"]
    for k, coord in enumerate(cv.COORDINATES):
        if coord in cv.ROOT_TRANSLATIONS:
            continue
        cols[f"{coord}_Nm"] = out["tau"][:, k]
    for coord in ASSIST_COORDINATES:
        cols[f"assist_{coord.removeprefix('pelvis_')}_Nm"] = out["tau"][:, _INDEX[coord]]
    com = np.array([kin.com(q) for q in out["q"]])
    for i, a in enumerate("xyz"):
        cols[f"com_{a}_m"] = com[:, i]
    for k, coord in enumerate(cv.COORDINATES):
        cols[coordinate_column(coord)] = out["q"][:, k]
        cols[coordinate_column(coord, "_s")] = out["v"][:, k]
        cols[coordinate_column(coord, "_s2")] = out["qacc"][:, k]
    return pd.DataFrame(cols)


def heading_vectors(table: pd.DataFrame, ic_index: int, injured_side: str):
    """Anterior and medial unit vectors (3,): the COM's horizontal velocity at IC."""
    t = table["time_s"].to_numpy()
    com = table[[f"com_{a}_m" for a in "xyz"]].to_numpy()
    vel = np.gradient(com, t, axis=0)
    anterior = np.array([*vel[ic_index, :2], 0.0])
    anterior /= np.linalg.norm(anterior)
    left = np.cross([0.0, 0.0, 1.0], anterior)
    return anterior, (left if injured_side == "right" else -left)


def table1_summary(truth: TruthResult) -> dict:
    """Table 1 quantities of a truth over the injured foot's first contact.

    Keys: ``max_vertical_grf_N``, ``max_vertical_grf_BW``, ``time_of_max_from_ic_s``,
    ``knee_{flexion,valgus,int_rotation}_{min,max}_deg``, ``ap_grf_at_max_N`` (anterior +),
    ``ml_grf_at_max_N`` (medial +), ``contact_duration_s``, ``peak_assist_Nm`` (largest
    magnitude of the balance-assist moment over contact), ``heading_change_deg`` (turn of the
    COM's horizontal velocity from the start to the end of the contact, toward the medial side
    of the injured foot +).
    """
    table = truth.table
    side = truth.design.injured_side
    a, b = _first_contact_run(table, side)
    force = table[[f"{side}_grf_{x}_N" for x in "xyz"]].to_numpy()
    anterior, medial = heading_vectors(table, a, side)
    end_dir, _ = heading_vectors(table, b - 1, side)
    turn = np.arctan2(end_dir @ medial, end_dir @ anterior)
    k = a + int(np.argmax(force[a:b, 2]))
    mass = float(truth.model.anthropometry["mass_kg"].sum())
    out = {
        "max_vertical_grf_N": float(force[k, 2]),
        "max_vertical_grf_BW": float(force[k, 2] / (mass * G_M_S2)),
        "time_of_max_from_ic_s": float(table["time_s"].iloc[k] - table["time_s"].iloc[a]),
        "ap_grf_at_max_N": float(force[k] @ anterior),
        "ml_grf_at_max_N": float(force[k] @ medial),
        "contact_duration_s": float(table["time_s"].iloc[b - 1] - table["time_s"].iloc[a]),
        "heading_change_deg": float(np.rad2deg(turn)),
    }
    for axis in ("flexion", "valgus", "int_rotation"):
        angle = np.rad2deg(table[f"{side}_knee_{axis}_rad"].to_numpy()[a:b])
        out[f"knee_{axis}_min_deg"] = float(angle.min())
        out[f"knee_{axis}_max_deg"] = float(angle.max())
    assist = table[[f"assist_{c.removeprefix('pelvis_')}_Nm" for c in ASSIST_COORDINATES]]
    out["peak_assist_Nm"] = float(np.linalg.norm(assist.to_numpy()[a:b], axis=1).max())
    return out


# --------------------------------------------------------------------------------------------
# Tuning to the targets
# --------------------------------------------------------------------------------------------

#: Design fields the search sets, with the scale of each search variable.
TUNED_FIELDS = {
    "descent_speed_m_s": 1.0,
    "leg_stiffness_N_m": 10000.0,
    "foot_ahead_m": 0.1,
    "foot_lateral_m": 0.1,
    "knee_flexion_ic_deg": 10.0,
}
MIN_FLIGHT_KNEE_DEG = 10.0
#: Bounds of the stance gains (fractions of I / h^2 and I / h, see _scheduled_gains).
SCHEDULE_HOLD = True
STABLE_KP = 0.25
STABLE_KD = 0.5
#: Largest share of the friction coefficient a designed foot load may use.
FRICTION_USE = 0.6
#: Smallest height of the other foot's sole above the ground anywhere in a design (m).
MIN_CLEARANCE_M = 0.02
_BOUNDS = {
    "descent_speed_m_s": (0.1, 3.5),
    "leg_stiffness_N_m": (3000.0, 150000.0),
    "foot_ahead_m": (-0.3, 0.9),
    "foot_lateral_m": (-0.7, 0.7),
    "knee_flexion_ic_deg": (0.0, 80.0),
}


def _target_residuals(values: Mapping[str, float], targets: Mapping[str, float]) -> np.ndarray:
    """Weighted misfits: peak vertical force per 2 %, angles per degree, horizontal forces per
    (15 % of the target + 50 N) (they weigh less: the geometry may not reach them)."""
    out = []
    for key, target in targets.items():
        value = values[key]
        if key == "max_vertical_grf_N":
            out.append((value - target) / (0.02 * abs(target)))
        elif key.endswith("_deg"):
            out.append(value - target)
        else:
            out.append((value - target) / (0.15 * abs(target) + 50.0))
    return np.array(out)


def _fit_surrogate(design: GroundTruthDesign, model: TruthModel, targets, max_nfev: int):
    from scipy.optimize import least_squares

    names = list(TUNED_FIELDS)
    scale = np.array([TUNED_FIELDS[n] for n in names])
    x0 = np.array([getattr(design, n) for n in names]) / scale
    lo = np.array([_BOUNDS[n][0] for n in names]) / scale
    hi = np.array([_BOUNDS[n][1] for n in names]) / scale
    x0 = np.clip(x0, lo + 1e-9, hi - 1e-9)

    def trial(x):
        return replace(design, **{n: float(v) for n, v in zip(names, x * scale, strict=True)})

    def fun(x):
        try:
            values = predict_table1(trial(x), model)
        except (RuntimeError, np.linalg.LinAlgError, ValueError):
            return np.full(len(targets) + 3, 1e3)
        # Keep the knee off full extension in the flight (the leg solution is singular there).
        straight = max(0.0, MIN_FLIGHT_KNEE_DEG - values["flight_knee_flexion_min_deg"])
        low = max(0.0, MIN_CLEARANCE_M - values["other_foot_clearance_m"])
        slip = max(0.0, values["friction_ratio_max"] - 0.9 * FRICTION_USE * design.friction)
        penalties = [3.0 * straight, 2000.0 * low, 100.0 * slip]
        return np.concatenate([_target_residuals(values, targets), penalties])

    fit = least_squares(fun, x0, bounds=(lo, hi), diff_step=1e-3, max_nfev=max_nfev)
    return trial(fit.x)


def tune_design(
    design: GroundTruthDesign,
    *,
    targets: Mapping[str, float] | None = None,
    rounds: int = 3,
    max_nfev: int = 80,
    log=None,
) -> tuple[GroundTruthDesign, dict]:
    """Search the :data:`TUNED_FIELDS` of a design so that its simulation meets ``targets``
    (default: the design's own), keys as in :func:`table1_summary`.

    Each round fits the fields with the quick :func:`predict_table1` (least squares on
    :func:`_target_residuals`), simulates the design and shifts the quick model's targets by
    its misfit against the simulation for the next round. Returns the tuned design and the
    summary of its simulation. Slow (tens of seconds); the results live in the design file.
    """
    targets = dict(design.targets if targets is None else targets)
    model = truth_model(design)
    goal = dict(targets)
    best = None
    for k in range(rounds):
        design = _fit_surrogate(design, model, goal, max_nfev)
        if log is not None:
            log(f"round {k}: " + ", ".join(f"{n} {getattr(design, n):.5g}" for n in TUNED_FIELDS))
        summary = simulate_truth(design).summary
        predicted = predict_table1(design, model)
        misfit = float(np.sum(_target_residuals(summary, targets) ** 2))
        if log is not None:
            log(
                f"round {k}: misfit {misfit:.3g}: "
                + ", ".join(f"{key} {summary[key]:.4g}" for key in targets)
            )
        if best is None or misfit < best[0]:
            best = (misfit, design, summary)
        goal = {key: targets[key] - (summary[key] - predicted[key]) for key in targets}
    return best[1], best[2]


def save_tuned(
    name: str, design: GroundTruthDesign, path: str | Path = DESIGN_FILE, digits: int = 6
) -> None:
    """Write the tuned fields of ``design`` into the entry ``name`` of the design file,
    keeping the rest of the file (its comments included) as it is."""
    path = Path(path)
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip() == f"{name}:")
    indent = len(lines[start]) - len(lines[start].lstrip()) + 2
    stop = next(
        (
            i
            for i in range(start + 1, len(lines))
            if lines[i].strip() and len(lines[i]) - len(lines[i].lstrip()) < indent
        ),
        len(lines),
    )
    for field_name in TUNED_FIELDS:
        value = f"{float(getattr(design, field_name)):.{digits}g}"
        text = f"{' ' * indent}{field_name}: {value}"
        for i in range(start + 1, stop):
            if lines[i].startswith(f"{' ' * indent}{field_name}:"):
                lines[i] = text
                break
        else:
            lines.insert(start + 1, text)
            stop += 1
    path.write_text("\n".join(lines) + "\n")


# --------------------------------------------------------------------------------------------
# Raw inputs from a truth
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class NoiseModel:
    """How a truth becomes a pose file.

    ``rate_hz``: frame rate of the file. ``angle_noise_deg`` and ``translation_noise_m``:
    standard deviations of independent Gaussian noise on every angle coordinate (root
    rotations included) and every root translation of every frame. ``offset_deg``: each angle
    coordinate gets a constant offset uniform in +-offset_deg. ``jitter_s``: each frame k is
    sampled at ``k / rate_hz`` plus Gaussian jitter of this standard deviation (limited to three
    of them and to the simulated span) but written at ``k / rate_hz``.
    """

    name: str
    rate_hz: float
    angle_noise_deg: float = 0.0
    translation_noise_m: float = 0.0
    offset_deg: float = 0.0
    jitter_s: float = 0.0


#: Motion capture: 200 Hz, 0.5 deg and 2 mm noise.
LAB = NoiseModel("lab", 200.0, angle_noise_deg=0.5, translation_noise_m=0.002)
#: Video matching (Poser-like): 50 Hz, 3 deg noise, offsets up to 2 deg, 1 cm on the root
#: translation, 4 ms timing jitter.
VIDEO = NoiseModel(
    "video", 50.0, angle_noise_deg=3.0, translation_noise_m=0.01, offset_deg=2.0, jitter_s=0.004
)
QUALITIES = {"lab": LAB, "video": VIDEO}


def frame_times(
    truth: TruthResult, quality: NoiseModel, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """Nominal frame times ``k / rate`` (N,) within the truth and the (jittered) times at
    which the truth is sampled for them (N,)."""
    end = float(truth.time_s[-1])
    n = int(math.floor(end * quality.rate_hz + 1e-9)) + 1
    nominal = np.arange(n) / quality.rate_hz
    rng = np.random.default_rng([int(seed), 1])
    jitter = np.clip(rng.standard_normal(n), -3.0, 3.0) * quality.jitter_s
    return nominal, np.clip(nominal + jitter, 0.0, end)


def degrade(truth: TruthResult, quality: NoiseModel, seed: int = 0) -> tuple[float, np.ndarray]:
    """The coordinates a pose file of ``quality`` would hold: (frame time s, q (N, n)).

    The exact 1 kHz coordinates are interpolated (cubic spline) at the sampling times of
    :func:`frame_times`; then the offsets and the noise of ``quality`` are added, all drawn
    from generators seeded by ``seed``.
    """
    from scipy.interpolate import CubicSpline

    _, sample = frame_times(truth, quality, seed)
    q = CubicSpline(truth.time_s, truth.q, axis=0)(sample)
    rng = np.random.default_rng([int(seed), 2])
    angles = np.array([c not in cv.ROOT_TRANSLATIONS for c in cv.COORDINATES])
    offset = rng.uniform(-1.0, 1.0, len(cv.COORDINATES)) * np.deg2rad(quality.offset_deg)
    noise = rng.standard_normal(q.shape)
    scale = np.where(angles, np.deg2rad(quality.angle_noise_deg), quality.translation_noise_m)
    q = q + noise * scale + np.where(angles, offset, 0.0)
    return 1.0 / quality.rate_hz, q


def write_case(
    out_dir: str | Path,
    design: GroundTruthDesign,
    quality: NoiseModel,
    seed: int = 0,
    *,
    case_id: str | None = None,
    mass_mismatch_percent: float = 0.0,
    truth: TruthResult | None = None,
) -> dict:
    """Simulate ``design`` (or use ``truth``) and write ``<case_id>.bvh`` and ``truth.parquet``
    into ``out_dir``. Returns the row of the cases sheet (``config/cases.tsv`` columns).

    ``case_id`` defaults to ``<design>_<quality>``. The BVH carries the truth model's geometry;
    its frame k is at k / rate s, the start of the simulation, which is also the time base of
    ``truth.parquet`` (1 kHz) and of ``ic_time_s``.
    """
    out_dir = Path(out_dir)
    if truth is None:
        truth = simulate_truth(design, seed=seed, mass_mismatch_percent=mass_mismatch_percent)
    case_id = case_id or f"{design.name}_{quality.name}"
    step, q = degrade(truth, quality, seed)
    bvh = out_dir / f"{case_id}.bvh"
    write_bvh(bvh, step, q, truth.geometry)
    nominal, sampled = frame_times(truth, quality, seed)
    contact = _first_contact_run(truth.table, design.injured_side)
    end = float(truth.time_s[contact[1] - 1]) if contact else None
    source = (
        f"synthetic: forward simulation of design {design.name} ({design.description.strip()}), "
        f"{quality.name} quality ({quality.rate_hz:g} Hz, {quality.angle_noise_deg:g} deg and "
        f"{quality.translation_noise_m * 1000:g} mm noise, offsets up to "
        f"{quality.offset_deg:g} deg, jitter {quality.jitter_s * 1000:g} ms), seed {seed}"
    )
    if mass_mismatch_percent:
        source += f", segment masses perturbed by up to {mass_mismatch_percent:g} %"
    extra = {
        "ic_time_s": truth.ic_time_s,
        "contact_end_s": end,
        "injured_side": design.injured_side,
        "body_mass_kg": design.body_mass_kg,
        "geometry": geometry_to_json(truth.geometry),
        "anthropometry": truth.anthropometry.to_dict(orient="list"),
        "segment_mass_factors": truth.model.segment_mass_factors,
        "summary": truth.summary,
        "pose_file": bvh.name,
        "frame_nominal_times_s": nominal.tolist(),
        "frame_sample_times_s": sampled.tolist(),
    }
    params = {
        "design": design.to_dict(),
        "quality": asdict(quality),
        "seed": int(seed),
        "mass_mismatch_percent": float(mass_mismatch_percent),
        "physics_step_s": PHYSICS_STEP_S,
        "contact_threshold_N": CONTACT_THRESHOLD_N,
    }
    write_table(
        truth.table,
        out_dir / "truth.parquet",
        case_id=case_id,
        stage="groundtruth",
        frame="world",
        params=params,
        extra=extra,
    )
    return {
        "case_id": case_id,
        "pose_file": str(bvh),
        "format": "bvh",
        "skeleton_preset": "aclmoments",
        "metres_per_unit": 0.01,
        "up_axis": "+y",
        "frame_rate_hz": quality.rate_hz,
        "drop_first_frame": False,
        "body_mass_kg": design.body_mass_kg,
        "height_m": design.height_m,
        "sex": design.sex,
        "injured_side": design.injured_side,
        "ic_time_s": round(truth.ic_time_s, 6),
        "source": source,
    }
