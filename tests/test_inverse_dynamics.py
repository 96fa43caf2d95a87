"""Inverse dynamics: analytic mechanisms, quiet standing, free fall, MuJoCo against Pinocchio,
the root residual against the whole-body momentum balance, and the bottom-up leg."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from numpy.testing import assert_allclose

from aclmoments import conventions as cv
from aclmoments.physics import engines as en
from aclmoments.physics import inverse_dynamics as idyn
from aclmoments.physics.bodymodel import anthropometry_table, build_mjcf, geometry_from_height
from aclmoments.physics.loads import FootLoads

G = 9.81
N_COORD = len(cv.COORDINATES)
#: Double precision carries ~16 digits; the recursions below are a few hundred flops per
#: coordinate on values of order 1 to 1e3, so rounding stays below ~1e-12 of the largest term.
#: The tolerances are set three or more orders of magnitude above that, still far below any
#: modelling error a wrong sign, axis, lever arm or frame would cause (of order the terms).
ANALYTIC_ATOL = 1e-9

PENDULUM = """
<mujoco model="pendulum">
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="bob" pos="0 0 0">
      <joint name="swing" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 -{l}" mass="{m}" diaginertia="0.03 {i} 0.04"/>
    </body>
  </worldbody>
</mujoco>
"""
PENDULUM_PARAMS = {"m": 2.5, "l": 0.7, "i": 0.05}

TWO_LINK = """
<mujoco model="two_link">
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 -1 0"/>
      <inertial pos="{lc1} 0 0" mass="{m1}" diaginertia="0.02 {i1} 0.08"/>
      <body name="link2" pos="{l1} 0 0">
        <joint name="q2" type="hinge" axis="0 -1 0"/>
        <inertial pos="{lc2} 0 0" mass="{m2}" diaginertia="0.015 {i2} 0.05"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
TWO_LINK_PARAMS = {
    "m1": 3.0,
    "m2": 1.8,
    "l1": 0.45,
    "lc1": 0.2,
    "lc2": 0.25,
    "i1": 0.09,
    "i2": 0.06,
}


@dataclass(frozen=True)
class Engines:
    mj: mujoco.MjModel
    pm: pin.Model
    cmap: en.CoordinateMap
    body_joint: dict[str, int]


def load_engines(path: Path, names: tuple[str, ...] = cv.COORDINATES) -> Engines:
    mj, pm = en.load_mujoco(path), en.load_pinocchio(path)
    return Engines(mj, pm, en.coordinate_map(mj, pm, names), en.pinocchio_body_joints(mj, pm))


def small_model(tmp_path: Path, text: str, names: tuple[str, ...]) -> Engines:
    path = tmp_path / "model.xml"
    path.write_text(text)
    return load_engines(path, names)


@pytest.fixture(scope="module")
def body(tmp_path_factory) -> Engines:
    geometry = geometry_from_height(1.75, "male")
    table = anthropometry_table(70.0, 1.75, "male", geometry)
    path = tmp_path_factory.mktemp("body") / "model.xml"
    path.write_text(build_mjcf(table, geometry, model_name="t"))
    return load_engines(path)


def body_weight(model: Engines) -> float:
    return float(model.mj.body_mass.sum()) * G


def both_engines(model: Engines, q, v, a, loads, foot_bodies=idyn.FOOT_BODIES):
    tau_pin = idyn.pinocchio_inverse_dynamics(
        model.pm, model.cmap, model.body_joint, q, v, a, loads, foot_bodies
    )
    tau_mj = idyn.mujoco_inverse_dynamics(model.mj, model.cmap, q, v, a, loads, foot_bodies)
    return tau_pin, tau_mj


def random_states(rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
    """Joint angles within +-0.6 rad (far from gimbal lock), root within +-1 m, velocities
    +-3 per s, accelerations +-20 per s^2: a vigorous but ordinary motion."""
    q = rng.uniform(-0.6, 0.6, (n, N_COORD))
    q[:, :3] = rng.uniform(-1.0, 1.0, (n, 3)) + np.array([0.0, 0.0, 1.0])
    return q, rng.uniform(-3, 3, (n, N_COORD)), rng.uniform(-20, 20, (n, N_COORD))


def random_loads(rng: np.random.Generator, n: int) -> FootLoads:
    """Both feet loaded with forces of up to ~2 body weights, COPs within a metre, free
    moments of up to 20 N m."""
    return FootLoads(
        time_s=np.arange(n) * 0.001,
        force_N={s: rng.uniform(-600, 600, (n, 3)) + [0, 0, 800] for s in cv.SIDES},
        cop_m={s: rng.uniform(-1, 1, (n, 3)) for s in cv.SIDES},
        free_moment_Nm={s: rng.uniform(-20, 20, n) for s in cv.SIDES},
        contact={s: np.ones(n, bool) for s in cv.SIDES},
    )


def single_load(force, cop, free) -> FootLoads:
    """A load on the left side only (the right side is out of contact and NaN)."""
    n = len(force)
    nan3 = np.full((n, 3), np.nan)
    return FootLoads(
        np.arange(n) * 0.01,
        {"left": np.asarray(force, float), "right": nan3},
        {"left": np.asarray(cop, float), "right": nan3},
        {"left": np.asarray(free, float), "right": np.full(n, np.nan)},
        {"left": np.ones(n, bool), "right": np.zeros(n, bool)},
    )


# --------------------------------------------------------------------------------------------
# Analytic mechanisms
# --------------------------------------------------------------------------------------------


def test_pendulum_matches_analytic(tmp_path):
    p = PENDULUM_PARAMS
    model = small_model(tmp_path, PENDULUM.format(**p), ("swing",))
    rng = np.random.default_rng(1)
    q, v, a = (rng.uniform(-3, 3, (12, 1)) for _ in range(3))
    # Hinge +y through the origin, COM at (0, 0, -l) at q = 0, so at angle q the COM is at
    # l (-sin q, 0, -cos q) and gravity's moment about +y is -m g l sin q.
    expected = (p["i"] + p["m"] * p["l"] ** 2) * a[:, 0] + p["m"] * G * p["l"] * np.sin(q[:, 0])
    for tau in both_engines(model, q, v, a, None):
        assert_allclose(tau[:, 0], expected, rtol=0, atol=ANALYTIC_ATOL)

    # An external force F at a world point P plus a free moment T e_z, acting on the bob: the
    # hinge must supply that much less, tau - ((P x F) + T e_z) . e_y. The right side is out
    # of contact with NaN loads, which must be ignored.
    force = rng.uniform(-50, 50, (12, 3))
    cop = rng.uniform(-1, 1, (12, 3))
    free = rng.uniform(-5, 5, 12)
    loads = single_load(force, cop, free)
    shift = np.cross(cop, force)[:, 1]  # e_z has no y component
    feet = {"left": "bob", "right": "bob"}
    for tau in both_engines(model, q, v, a, loads, feet):
        assert_allclose(tau[:, 0], expected - shift, rtol=0, atol=ANALYTIC_ATOL)


def test_two_link_chain_matches_textbook(tmp_path):
    p = TWO_LINK_PARAMS
    model = small_model(tmp_path, TWO_LINK.format(**p), ("q1", "q2"))
    rng = np.random.default_rng(2)
    n = 25
    q, v, a = (rng.uniform(-3, 3, (n, 2)) for _ in range(3))
    # Hinges about -y: the angle runs from +x towards +z (up), gravity along -z. The
    # standard planar 2R arm (Spong, Hutchinson and Vidyasagar, ch. 7), I about the COM.
    m1, m2, l1, lc1, lc2, i1, i2 = (p[k] for k in ("m1", "m2", "l1", "lc1", "lc2", "i1", "i2"))
    c2, s2 = np.cos(q[:, 1]), np.sin(q[:, 1])
    m11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + i1 + i2
    m12 = m2 * (lc2**2 + l1 * lc2 * c2) + i2
    m22 = m2 * lc2**2 + i2
    h = m2 * l1 * lc2 * s2
    g1 = (m1 * lc1 + m2 * l1) * G * np.cos(q[:, 0]) + m2 * lc2 * G * np.cos(q[:, 0] + q[:, 1])
    g2 = m2 * lc2 * G * np.cos(q[:, 0] + q[:, 1])
    tau1 = m11 * a[:, 0] + m12 * a[:, 1] - h * (2 * v[:, 0] * v[:, 1] + v[:, 1] ** 2) + g1
    tau2 = m12 * a[:, 0] + m22 * a[:, 1] + h * v[:, 0] ** 2 + g2
    for tau in both_engines(model, q, v, a, None):
        assert_allclose(tau, np.stack([tau1, tau2], axis=1), rtol=0, atol=ANALYTIC_ATOL)


def test_mj_inverse_leaves_xfrc_applied_to_the_caller(tmp_path):
    """The assumption mujoco_inverse_dynamics rests on: qfrc_inverse does not subtract
    xfrc_applied (mjdata.h: it equals qfrc_applied + J^T xfrc_applied + qfrc_actuator)."""
    model = small_model(tmp_path, PENDULUM.format(**PENDULUM_PARAMS), ("swing",))
    data = mujoco.MjData(model.mj)
    data.qpos[:], data.qvel[:], data.qacc[:] = 0.4, -1.0, 2.0
    mujoco.mj_inverse(model.mj, data)
    plain = data.qfrc_inverse.copy()
    data.xfrc_applied[model.mj.body("bob").id] = [30.0, 0.0, -10.0, 1.0, 2.0, 3.0]
    mujoco.mj_inverse(model.mj, data)
    assert_allclose(data.qfrc_inverse, plain, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------------------------
# The body model
# --------------------------------------------------------------------------------------------


def standing(model: Engines, rng: np.random.Generator):
    """A static posture with each foot carrying half the body weight, vertically, at COPs
    placed symmetrically about the COM's ground projection (so that the loads have no moment
    about the COM: 2 ((p_L + p_R) / 2 - G) x F with the bracket vertical, parallel to F)."""
    q = np.zeros((1, N_COORD))
    q[0, 6:] = rng.uniform(-0.3, 0.3, N_COORD - 6)
    q[0, :6] = [0.4, -0.2, 0.95, 0.3, 0.1, -0.05]
    data = mujoco.MjData(model.mj)
    data.qpos[:] = model.cmap.to_mujoco(q[0])
    mujoco.mj_forward(model.mj, data)
    com = data.subtree_com[0].copy()
    ankles = {s: data.xpos[model.mj.body(f"{s}_foot").id] for s in cv.SIDES}
    half = 0.5 * (ankles["left"] - ankles["right"])
    half[2] = 0.0
    ground = np.array([com[0], com[1], 0.0])
    weight = body_weight(model)
    loads = FootLoads(
        np.zeros(1),
        {s: np.array([[0.0, 0.0, 0.5 * weight]]) for s in cv.SIDES},
        {"left": (ground + half)[None], "right": (ground - half)[None]},
        {s: np.zeros(1) for s in cv.SIDES},
        {s: np.ones(1, bool) for s in cv.SIDES},
    )
    return q, loads, data


def static_joint_moments(model: Engines, data: mujoco.MjData, loads: FootLoads, side: str):
    """Knee and ankle generalised forces of a static pose from MuJoCo's segment COMs, masses,
    joint anchors and world hinge axes only: the joint moment balances the moment, about the
    joint centre, of the ground load and the weights of the segments below the joint."""
    mj = model.mj
    force, cop = loads.force_N[side][0], loads.cop_m[side][0]
    out = {}
    for joint, below in (("knee", ("shank", "foot")), ("ankle", ("foot",))):
        for coord, _ in cv.JOINT_HINGES[f"{side}_{joint}"]:
            jid = mj.joint(coord).id
            centre = data.xanchor[jid]
            external = np.cross(cop - centre, force)
            for seg in below:
                b = mj.body(f"{side}_{seg}").id
                weight = np.array([0.0, 0.0, -mj.body_mass[b] * G])
                external += np.cross(data.xipos[b] - centre, weight)
            out[coord] = float(-external @ data.xaxis[jid])
    return out


def test_quiet_standing(body):
    q, loads, data = standing(body, np.random.default_rng(3))
    zero = np.zeros_like(q)
    weight = body_weight(body)
    tau_pin, tau_mj = both_engines(body, q, zero, zero, loads)
    # The loads balance gravity exactly: no residual. 1e-9 of the body weight (N, and N m
    # with a 1 m lever), far above rounding (~1e-13 BW) and far below any real imbalance.
    for tau in (tau_pin, tau_mj):
        force, moment = idyn.root_residual_wrench(q, tau)
        assert_allclose(force, 0.0, atol=1e-9 * weight)
        assert_allclose(moment, 0.0, atol=1e-9 * weight)
    for side in cv.SIDES:
        expected = static_joint_moments(body, data, loads, side)
        assert max(abs(x) for x in expected.values()) > 1.0  # a non-trivial posture
        idx = [body.cmap.names.index(c) for c in expected]
        bottom_up = idyn.bottom_up_leg_moments(
            body.pm, body.cmap, body.body_joint, q, zero, zero, loads, side
        )
        assert bottom_up.coordinates == tuple(expected)
        # Moments of tens of N m from lever arms of < 1 m: rounding ~1e-13 N m.
        for tau in (tau_pin[0, idx], tau_mj[0, idx], bottom_up.generalised[0]):
            assert_allclose(tau, list(expected.values()), rtol=0, atol=ANALYTIC_ATOL)


def test_free_fall_needs_no_joint_torque(body):
    """Every segment falling with g and no rotation: gravity alone explains the motion."""
    rng = np.random.default_rng(4)
    q, _, _ = random_states(rng, 6)
    v = np.zeros_like(q)
    v[:, :3] = rng.uniform(-3, 3, (6, 3))  # a translation velocity changes nothing
    a = np.zeros_like(q)
    a[:, 2] = -G
    weight = body_weight(body)
    flight = FootLoads.zero(np.arange(6) * 0.01)
    for loads in (None, flight):
        for tau in both_engines(body, q, v, a, loads):
            assert_allclose(tau, 0.0, atol=1e-9 * weight)


def test_engines_agree_with_random_loads(body):
    rng = np.random.default_rng(5)
    q, v, a = random_states(rng, 30)
    loads = random_loads(rng, 30)
    worst = idyn.compare_id_engines(body.mj, body.pm, body.cmap, body.body_joint, q, v, a, loads)
    # Two independent implementations of the same equations: they differ by rounding only
    # (~1e-15 relative); 1e-6 leaves a wide margin yet catches any mismatch in the loads'
    # point of application, frame or sign (relative differences of order 1).
    assert worst["max_rel"] < 1e-6
    assert worst["max_tau"] > 100.0
    assert worst["worst_coordinate"] in cv.COORDINATES


def test_forward_dynamics_reproduces_the_accelerations(body):
    """Feeding the torques back with the loads as xfrc_applied into MuJoCo's forward dynamics
    recovers the accelerations: tau is what the joints must add to gravity and the loads."""
    rng = np.random.default_rng(6)
    q, v, a = random_states(rng, 5)
    loads = random_loads(rng, 5)
    tau = idyn.pinocchio_inverse_dynamics(body.pm, body.cmap, body.body_joint, q, v, a, loads)
    data = mujoco.MjData(body.mj)
    for k in range(len(q)):
        data.qpos[:] = body.cmap.to_mujoco(q[k])
        data.qvel[:] = body.cmap.to_mujoco(v[k])
        data.qfrc_applied[:] = body.cmap.to_mujoco(tau[k])
        data.xfrc_applied[:] = 0.0
        mujoco.mj_kinematics(body.mj, data)
        for side in cv.SIDES:
            b = body.mj.body(f"{side}_foot").id
            force, cop = loads.force_N[side][k], loads.cop_m[side][k]
            torque = np.cross(cop - data.xipos[b], force)
            torque[2] += loads.free_moment_Nm[side][k]
            data.xfrc_applied[b] = np.concatenate([force, torque])
        mujoco.mj_forward(body.mj, data)
        # Solving with the mass matrix (condition number ~1e5 with the light hands)
        # loses up to ~6 digits: 1e-6 relative to the largest acceleration.
        assert_allclose(
            body.cmap.from_mujoco(data.qacc), a[k], rtol=0, atol=1e-6 * np.abs(a[k]).max()
        )


def test_root_residual_equals_the_momentum_balance(body):
    """Residual force M (a_G - g) - sum F and moment dH_G/dt - sum M_G (shifted to the pelvis
    origin) from Pinocchio's centroidal momentum, against the root generalised forces."""
    rng = np.random.default_rng(7)
    n = 15
    q, v, a = random_states(rng, n)
    loads = random_loads(rng, n)
    tau = idyn.pinocchio_inverse_dynamics(body.pm, body.cmap, body.body_joint, q, v, a, loads)
    force, moment = idyn.root_residual_wrench(q, tau)
    data = body.pm.createData()
    mass = sum(inertia.mass for inertia in body.pm.inertias)
    gravity = np.array([0.0, 0.0, -G])
    qp, vp, ap = (body.cmap.to_pinocchio(x) for x in (q, v, a))
    for k in range(n):
        pin.centerOfMass(body.pm, data, qp[k], vp[k], ap[k])
        com, acc = data.com[0].copy(), data.acom[0].copy()
        pin.computeCentroidalMomentumTimeVariation(body.pm, data, qp[k], vp[k], ap[k])
        rate = data.dhg.angular.copy()
        f_ext = sum(loads.force_N[s][k] for s in cv.SIDES)
        m_ext = sum(loads.moment_about(s, com)[k] for s in cv.SIDES)
        f_res = mass * (acc - gravity) - f_ext
        m_res = rate - m_ext + np.cross(com - q[k, :3], f_res)
        # Forces of ~1e3 N and moments of ~1e3 N m: 1e-9 relative is rounding plus margin.
        assert_allclose(force[k], f_res, rtol=0, atol=1e-9 * np.abs(f_res).max())
        assert_allclose(moment[k], m_res, rtol=0, atol=1e-9 * np.abs(m_res).max())


def test_bottom_up_leg_equals_full_body(body):
    rng = np.random.default_rng(8)
    q, v, a = random_states(rng, 20)
    loads = random_loads(rng, 20)
    tau = idyn.pinocchio_inverse_dynamics(body.pm, body.cmap, body.body_joint, q, v, a, loads)
    for side in cv.SIDES:
        leg = idyn.bottom_up_leg_moments(body.pm, body.cmap, body.body_joint, q, v, a, loads, side)
        idx = [body.cmap.names.index(c) for c in leg.coordinates]
        assert leg.coordinates[0] == f"{side}_knee_flexion"
        assert leg.coordinates[3] == f"{side}_ankle_dorsiflexion"
        # Two routes through the same mechanics (RNEA over the whole tree against two
        # Newton-Euler balances): rounding ~1e-15 of the largest term; 1e-8 with margin.
        full = tau[:, idx]
        assert_allclose(leg.generalised, full, rtol=0, atol=1e-8 * np.abs(full).max())
        # The joint wrenches themselves: RNEA's data.f[j] is the spatial force the parent
        # transmits to joint j's subtree, local frame at the joint centre.
        data = body.pm.createData()
        qp, vp, ap = (body.cmap.to_pinocchio(x) for x in (q, v, a))
        fext = pin.StdVec_Force()
        for _ in range(body.pm.njoints):
            fext.append(pin.Force.Zero())
        foot = body.body_joint[f"{side}_foot"]
        for k in range(len(q)):
            pin.forwardKinematics(body.pm, data, qp[k])
            ground = pin.Force(
                loads.force_N[side][k],
                np.cross(loads.cop_m[side][k], loads.force_N[side][k])
                + [0.0, 0.0, loads.free_moment_Nm[side][k]],
            )
            fext[foot] = data.oMi[foot].actInv(ground)  # world wrench at the world origin
            pin.rnea(body.pm, data, qp[k], vp[k], ap[k], fext)
            for segment, force, moment in (
                ("shank", leg.knee_force_N[k], leg.knee_moment_Nm[k]),
                ("foot", leg.ankle_force_N[k], leg.ankle_moment_Nm[k]),
            ):
                j = body.body_joint[f"{side}_{segment}"]
                rot = data.oMi[j].rotation
                scale = np.abs(data.f[j].vector).max()
                assert_allclose(force, rot @ data.f[j].linear, atol=1e-8 * scale)
                assert_allclose(moment, rot @ data.f[j].angular, atol=1e-8 * scale)


def test_load_terms_equal_rnea_with_external_forces(body):
    """The stage's route (rnea without loads, then -J^T f per loaded foot) against rnea with
    the wrenches as fext, on frames with both, one and no foot loaded."""
    rng = np.random.default_rng(12)
    q, v, a = random_states(rng, 24)
    loads = random_loads(rng, 24)
    loads.contact["left"][:8] = False  # right only
    loads.contact["right"][8:16] = False  # left only
    loads.contact["left"][20:] = loads.contact["right"][20:] = False  # flight
    for side in cv.SIDES:
        off = ~loads.contact[side]
        loads.force_N[side][off] = loads.cop_m[side][off] = np.nan
        loads.free_moment_Nm[side][off] = np.nan
    tau = idyn.pinocchio_inverse_dynamics(body.pm, body.cmap, body.body_joint, q, v, a, loads)
    data = body.pm.createData()
    qp, vp, ap = (body.cmap.to_pinocchio(x) for x in (q, v, a))
    expected = np.empty_like(qp)
    for k in range(len(q)):
        fext = pin.StdVec_Force()
        for _ in range(body.pm.njoints):
            fext.append(pin.Force.Zero())
        pin.forwardKinematics(body.pm, data, qp[k])
        for side in cv.SIDES:
            if loads.contact[side][k]:
                force, cop = loads.force_N[side][k], loads.cop_m[side][k]
                moment = np.cross(cop, force) + [0.0, 0.0, loads.free_moment_Nm[side][k]]
                foot = body.body_joint[f"{side}_foot"]
                fext[foot] = data.oMi[foot].actInv(pin.Force(force, moment))
        expected[k] = pin.rnea(body.pm, data, qp[k], vp[k], ap[k], fext)
    expected = body.cmap.from_pinocchio(expected)
    # Loads of ~1e3 N at up to ~1 m: the two routes differ by rounding, ~1e-12 of the largest.
    assert_allclose(tau, expected, rtol=0, atol=1e-10 * np.abs(expected).max())


def test_a_wrong_chain_placement_is_refused(body):
    rng = np.random.default_rng(13)
    q, _, _ = random_states(rng, 1)
    qp = body.cmap.to_pinocchio(q)[0]
    foot = body.body_joint["left_foot"]
    data = body.pm.createData()
    pin.forwardKinematics(body.pm, data, qp)
    right = data.oMi[foot].copy()
    idyn._check_chain_placement(body.pm, data, qp, foot, right.rotation, right.translation)
    with pytest.raises(RuntimeError, match="iMf"):
        idyn._check_chain_placement(
            body.pm, data, qp, foot, right.rotation, right.translation + 1e-6
        )


def test_cardan_axes_match_mujoco(body):
    """The world hinge axes from a segment's orientation and its joint's coordinates are
    MuJoCo's xaxis of the three hinges."""
    rng = np.random.default_rng(9)
    q, _, _ = random_states(rng, 1)
    data = mujoco.MjData(body.mj)
    data.qpos[:] = body.cmap.to_mujoco(q[0])
    mujoco.mj_forward(body.mj, data)
    for joint, (_, child) in cv.JOINTS.items():
        coords = [c for c, _ in cv.JOINT_HINGES[joint]]
        angles = q[0, [body.cmap.names.index(c) for c in coords]]
        rotation = data.xmat[body.mj.body(child).id].reshape(3, 3)
        axes = idyn.cardan_axes_world(joint, rotation, angles)
        expected = np.stack([data.xaxis[body.mj.joint(c).id] for c in coords])
        assert_allclose(axes, expected, atol=1e-12)
    root = idyn.root_hinge_axes(q[0, 3:6])
    expected = np.stack([data.xaxis[body.mj.joint(c).id] for c, _ in cv.ROOT_ROTATIONS])
    assert_allclose(root, expected, atol=1e-12)


def test_bad_inputs_are_refused(body):
    rng = np.random.default_rng(10)
    q, v, a = random_states(rng, 4)
    args = (body.pm, body.cmap, body.body_joint)
    with pytest.raises(ValueError, match="must all be"):
        idyn.pinocchio_inverse_dynamics(*args, q, v[:, :-1], a, None)
    with pytest.raises(ValueError, match="samples"):
        idyn.mujoco_inverse_dynamics(body.mj, body.cmap, q, v, a, random_loads(rng, 3))
    loads = random_loads(rng, 4)
    loads.cop_m["left"][1] = np.nan
    with pytest.raises(ValueError, match="non-finite left"):
        idyn.pinocchio_inverse_dynamics(*args, q, v, a, loads)
    with pytest.raises(ValueError, match="acts on"):
        idyn.bottom_up_leg_moments(*args, q, v, a, None, "left", {"left": "left_shank"})
