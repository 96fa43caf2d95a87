"""Known-answer tests for aclmoments.physics.simulation (tracking simulation of the knee and
ankle)."""

from __future__ import annotations

import copy
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd
import pytest
from scipy.integrate import solve_ivp

from aclmoments import conventions as cv
from aclmoments.physics.bodymodel import anthropometry_table, build_mjcf, geometry_from_height
from aclmoments.physics.engines import CoordinateMap, coordinate_map, load_mujoco, load_pinocchio
from aclmoments.physics.loads import SIDES, FootLoads
from aclmoments.physics.simulation import (
    FREE_COORDINATES,
    SimulationResult,
    TrackingGains,
    simulate_tracking,
    steady_mask,
    tracking_rms_deg,
)

G = 9.81

# --------------------------------------------------------------------------------------------
# A one-hinge rig: a fixed thigh and one body (shank and foot) on a single hinge
# --------------------------------------------------------------------------------------------

RIG_MASS_KG = 4.0
RIG_COM_M = 0.4  # along +x from the hinge: the segment is horizontal at angle 0
RIG_IYY_KG_M2 = 0.05


def rig_model(coord: str = "right_knee_flexion", axis: str = "0 1 0", gravity: bool = True):
    """Hinge ``coord`` about ``axis`` at the world origin; its body is called right_foot so that
    the right foot's load acts on it. Inertia about the hinge (y axis): 0.05 + 4 * 0.4**2."""
    xml = f"""
    <mujoco model="rig">
      <option timestep="0.001" gravity="0 0 {-G if gravity else 0}"/>
      <worldbody>
        <body name="right_thigh">
          <body name="right_foot">
            <joint name="{coord}" type="hinge" axis="{axis}"/>
            <inertial pos="{RIG_COM_M} 0 0" mass="{RIG_MASS_KG}"
                      diaginertia="0.01 {RIG_IYY_KG_M2} {RIG_IYY_KG_M2}"/>
          </body>
        </body>
      </worldbody>
    </mujoco>"""
    mj = mujoco.MjModel.from_xml_string(xml)
    cmap = CoordinateMap(names=(coord,), mujoco=np.array([0]), pinocchio=np.array([0]))
    return mj, cmap


def constant_input(duration_s: float, value: float = 0.0, rate_hz: float = 1000.0):
    n = int(round(duration_s * rate_hz)) + 1
    t = np.arange(n) / rate_hz
    return t, np.full((n, 1), value), np.zeros((n, 1)), np.zeros((n, 1))


def foot_loads(t, side="right", force=(0, 0, 0), cop=(0, 0, 0), free_moment=0.0, contact=None):
    n = len(t)
    zero = FootLoads.zero(t)
    forces = dict(zero.force_N)
    cops = dict(zero.cop_m)
    moments = dict(zero.free_moment_Nm)
    contacts = dict(zero.contact)
    forces[side] = np.tile(np.asarray(force, float), (n, 1))
    cops[side] = np.tile(np.asarray(cop, float), (n, 1))
    moments[side] = np.full(n, float(free_moment))
    contacts[side] = np.zeros(n, bool) if contact is None else np.asarray(contact, bool)
    return FootLoads(np.asarray(t, float), forces, cops, moments, contacts)


# --------------------------------------------------------------------------------------------
# The 16-segment model on a smooth synthetic flight motion
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def full_model(tmp_path_factory):
    g = geometry_from_height(1.75, "male")
    t = anthropometry_table(70.0, 1.75, "male", g)
    path = tmp_path_factory.mktemp("sim") / "model.xml"
    path.write_text(build_mjcf(t, g, model_name="t"))
    mj = load_mujoco(path)
    return mj, coordinate_map(mj, load_pinocchio(path))


def synthetic_motion(duration_s=0.6, rate_hz=1000.0, seed=3):
    """Sums of two sinusoids (1-3 Hz) per coordinate, with their exact derivatives.

    Angles: +-0.15 rad about 0 (knee flexion 0.6 +- 0.4 rad, so knee velocities reach about
    7 rad/s); pelvis moving forward at 2 m/s, 1 m high."""
    rng = np.random.default_rng(seed)
    n = int(round(duration_s * rate_hz)) + 1
    t = np.arange(n) / rate_hz
    names = cv.COORDINATES
    q = np.zeros((n, len(names)))
    v = np.zeros_like(q)
    a = np.zeros_like(q)
    for j, name in enumerate(names):
        offset, amp = 0.0, 0.15
        if name == "pelvis_x":
            q[:, j], v[:, j] = 2.0 * t, 2.0
            offset, amp = 0.0, 0.02
        elif name == "pelvis_z":
            offset, amp = 1.0, 0.05
        elif name == "pelvis_y":
            amp = 0.03
        elif name.endswith("knee_flexion"):
            offset, amp = 0.6, 0.2
        q[:, j] += offset
        for _ in range(2):
            f = rng.uniform(1.0, 3.0)
            w = 2 * np.pi * f
            phi = rng.uniform(0, 2 * np.pi)
            q[:, j] += amp * np.sin(w * t + phi)
            v[:, j] += amp * w * np.cos(w * t + phi)
            a[:, j] += -amp * w * w * np.sin(w * t + phi)
    return t, q, v, a


@pytest.fixture(scope="module")
def flight(full_model):
    mj, cmap = full_model
    t, q, v, a = synthetic_motion()
    result = simulate_tracking(mj, cmap, t, q, v, a, None)
    return mj, cmap, (t, q, v, a), result


def inverse_dynamics(mj, cmap, q, v, a, coords):
    """qfrc_inverse (named order) of ``coords`` at every row of q, v, a (named order)."""
    d = mujoco.MjData(mj)
    idx = [cmap.names.index(c) for c in coords]
    out = np.empty((q.shape[0], len(coords)))
    for r in range(q.shape[0]):
        d.qpos[:] = cmap.to_mujoco(q[r])
        d.qvel[:] = cmap.to_mujoco(v[r])
        d.qacc[:] = cmap.to_mujoco(a[r])
        mujoco.mj_inverse(mj, d)
        out[r] = cmap.from_mujoco(d.qfrc_inverse)[idx]
    return out


# --------------------------------------------------------------------------------------------
# Gains
# --------------------------------------------------------------------------------------------


def test_gains_arrays_apply_overrides():
    gains = TrackingGains(
        kp_per_s=100.0,
        kv_Nm_s_per_rad=50.0,
        damping_Nm_s_per_rad=2.0,
        overrides={"left_ankle_inversion": {"kp_per_s": 7.0, "damping_Nm_s_per_rad": 0.0}},
    )
    kp, kv, c = gains.arrays(["left_knee_flexion", "left_ankle_inversion"])
    np.testing.assert_array_equal(kp, [100.0, 7.0])
    np.testing.assert_array_equal(kv, [50.0, 50.0])
    np.testing.assert_array_equal(c, [2.0, 0.0])
    assert gains.to_dict()["overrides"] == {
        "left_ankle_inversion": {"kp_per_s": 7.0, "damping_Nm_s_per_rad": 0.0}
    }


@pytest.mark.parametrize(
    "kwargs",
    [
        {"kp_per_s": 0.0},
        {"kv_Nm_s_per_rad": -1.0},
        {"damping_Nm_s_per_rad": float("nan")},
        {"overrides": {"left_hip_flexion": {"kp_per_s": 1.0}}},
        {"overrides": {"left_knee_flexion": {"kd": 1.0}}},
        {"overrides": {"left_knee_flexion": {"kv_Nm_s_per_rad": 0.0}}},
    ],
)
def test_gains_reject_invalid_values(kwargs):
    with pytest.raises(ValueError):
        replace(TrackingGains.configured(), **kwargs)


def test_free_coordinates_are_the_twelve_knee_and_ankle_hinges():
    assert len(FREE_COORDINATES) == 12
    assert all(("_knee_" in c or "_ankle_" in c) for c in FREE_COORDINATES)
    assert set(FREE_COORDINATES) == {
        name for s in SIDES for j in ("knee", "ankle") for name, _ in cv.JOINT_HINGES[f"{s}_{j}"]
    }


# --------------------------------------------------------------------------------------------
# Static loads on the one-hinge rig: the steady state of the control law
# --------------------------------------------------------------------------------------------

SOFT = TrackingGains(kp_per_s=20.0, kv_Nm_s_per_rad=10.0, damping_Nm_s_per_rad=2.0)


@pytest.mark.parametrize("gains", [SOFT, TrackingGains.configured()], ids=["soft", "default"])
def test_gravity_on_a_horizontal_segment_is_held_with_the_predicted_error(gains):
    """Desired angle 0 (segment horizontal). At rest the motor balances gravity,
    T = -m g L cos(q) (gravity's moment about +y is +m g L cos q), and the angle error is
    e = T / (Kv Kp): the damper does not act at rest. The discrete steady state is exact
    (the implicit step has the continuous fixed point), so 1e-6 relative holds once the
    transient (slowest decay about 8.7 1/s for the soft gains) has died out after 3 s."""
    mj, cmap = rig_model()
    t, q, v, a = constant_input(3.0)
    r = simulate_tracking(mj, cmap, t, q, v, a, None, gains)
    q_end = r.actual_rad[-1, 0]
    static = -RIG_MASS_KG * G * RIG_COM_M * np.cos(q_end)
    kp, kv, _ = gains.arrays(r.coordinates)
    assert r.motor_Nm[-1, 0] == pytest.approx(static, rel=1e-6)
    assert r.error_rad[-1, 0] == pytest.approx(static / (kv[0] * kp[0]), rel=1e-6)
    assert abs(r.damping_Nm[-1, 0]) < 1e-6 * abs(static)
    assert r.net_Nm[-1, 0] == pytest.approx(static, rel=1e-6)


def test_constant_foot_force_is_held_with_the_predicted_error():
    """No gravity; 100 N downward at a fixed world point 0.45 m in front of the hinge: its
    moment about +y is -x F_z = +45 N m at every angle, so the motor holds -45 N m."""
    mj, cmap = rig_model(gravity=False)
    t, q, v, a = constant_input(3.0, value=0.1)
    loads = foot_loads(t, force=(0, 0, -100.0), cop=(0.45, 0, 0))
    r = simulate_tracking(mj, cmap, t, q, v, a, loads, SOFT)
    assert r.net_Nm[-1, 0] == pytest.approx(-45.0, rel=1e-6)
    assert r.error_rad[-1, 0] == pytest.approx(-45.0 / (10.0 * 20.0), rel=1e-6)


def test_free_moment_acts_about_the_vertical():
    """A free moment of 5 N m about world z on a hinge about z: the motor holds -5 N m."""
    mj, cmap = rig_model("right_ankle_int_rotation", axis="0 0 1", gravity=False)
    t, q, v, a = constant_input(3.0)
    loads = foot_loads(t, free_moment=5.0, cop=(0.3, 0.2, 0))
    r = simulate_tracking(mj, cmap, t, q, v, a, loads, SOFT)
    assert r.net_Nm[-1, 0] == pytest.approx(-5.0, rel=1e-6)
    assert r.error_rad[-1, 0] == pytest.approx(-5.0 / 200.0, rel=1e-6)


# --------------------------------------------------------------------------------------------
# Integration scheme
# --------------------------------------------------------------------------------------------


def _linear_reference(t, amp, w, inertia, kp, kv, c):
    """The continuous closed loop I q'' + (Kv + c) q' + Kv Kp q = Kv Kp amp sin(w t), started
    on the desired state, by a tight implicit Runge-Kutta solution."""

    def rhs(time, y):
        qd = amp * np.sin(w * time)
        return [y[1], (kv * kp * (qd - y[0]) - (kv + c) * y[1]) / inertia]

    sol = solve_ivp(
        rhs, (t[0], t[-1]), [0.0, amp * w], method="Radau", t_eval=t, rtol=1e-11, atol=1e-13
    )
    return sol.y[0]


def test_implicit_scheme_converges_at_first_order_to_the_continuous_loop():
    """Gravity-free rig (linear), desired 0.3 sin(2 pi 2 t), underdamped soft loop
    (omega_n = 38 rad/s, zeta = 0.38). Backward Euler is first order: halving the step
    (1 ms -> 0.5 ms, two steps per input sample) halves the error (ratio 2 +- 0.3), and at
    1 ms the error is below 1 % of the amplitude."""
    mj, cmap = rig_model(gravity=False)
    inertia = RIG_IYY_KG_M2 + RIG_MASS_KG * RIG_COM_M**2
    amp, w = 0.3, 2 * np.pi * 2.0
    gains = TrackingGains(kp_per_s=50.0, kv_Nm_s_per_rad=20.0, damping_Nm_s_per_rad=1.0)
    t = np.arange(1001) / 1000.0
    q = (amp * np.sin(w * t))[:, None]
    v = (amp * w * np.cos(w * t))[:, None]
    a = (-amp * w * w * np.sin(w * t))[:, None]
    ref = _linear_reference(t, amp, w, inertia, 50.0, 20.0, 1.0)
    errors = []
    for step in (0.001, 0.0005):
        r = simulate_tracking(mj, cmap, t, q, v, a, None, gains, timestep_s=step)
        assert r.steps_per_sample == round(0.001 / step)
        errors.append(np.max(np.abs(r.actual_rad[:, 0] - ref)))
    assert errors[0] < 0.01 * amp
    assert errors[0] / errors[1] == pytest.approx(2.0, abs=0.3)


def test_stiff_gains_are_stable_where_explicit_euler_is_not():
    """Foot-like inertia about the hinge (0.005 kg m^2) with Kv = 1e5 N m s/rad: h Kv / I =
    2e4 at 1 ms, far beyond the explicit stability limit (about 2). The implicit step stays
    bounded and tracks the motion (lag = qdot / Kp)."""
    xml = """
    <mujoco><option gravity="0 0 -9.81"/><worldbody><body name="right_thigh">
      <body name="right_foot"><joint name="right_ankle_inversion" axis="1 0 0"/>
        <inertial pos="0 0.05 0" mass="1" diaginertia="0.0025 0.001 0.0025"/>
      </body></body></worldbody></mujoco>"""
    mj = mujoco.MjModel.from_xml_string(xml)
    cmap = CoordinateMap(
        names=("right_ankle_inversion",), mujoco=np.array([0]), pinocchio=np.array([0])
    )
    t = np.arange(501) / 1000.0
    w = 2 * np.pi * 3.0
    q, v = (0.2 * np.sin(w * t))[:, None], (0.2 * w * np.cos(w * t))[:, None]
    a = (-0.2 * w * w * np.sin(w * t))[:, None]
    gains = replace(TrackingGains.configured(), kp_per_s=5000.0, kv_Nm_s_per_rad=1e5)
    r = simulate_tracking(mj, cmap, t, q, v, a, None, gains)
    assert np.all(np.isfinite(r.net_Nm))
    lag_bound = 0.2 * w / 5000.0  # largest velocity over Kp
    assert np.max(np.abs(r.error_rad[steady_mask(r)])) < 1.1 * lag_bound


# --------------------------------------------------------------------------------------------
# The 16-segment model in flight
# --------------------------------------------------------------------------------------------


def test_prescribed_coordinates_follow_the_input(flight):
    """Every coordinate but the twelve free ones, as MuJoCo had it during the run, equals the
    input on every sample to 1e-9 (rad, m; and per s for the velocities)."""
    _, cmap, (t, q, v, _), r = flight
    prescribed = [i for i, c in enumerate(cmap.names) if c not in FREE_COORDINATES]
    assert len(prescribed) == 39
    np.testing.assert_allclose(r.q_full[:, prescribed], q[:, prescribed], rtol=0, atol=1e-9)
    np.testing.assert_allclose(r.v_full[:, prescribed], v[:, prescribed], rtol=0, atol=1e-9)
    free = [cmap.names.index(c) for c in r.coordinates]
    np.testing.assert_array_equal(r.q_full[:, free], r.actual_rad)
    np.testing.assert_array_equal(r.v_full[:, free], r.actual_rad_s)
    np.testing.assert_array_equal(r.time_s, t)


def test_free_coordinates_start_on_the_input(flight):
    _, cmap, (_, q, v, _), r = flight
    free = [cmap.names.index(c) for c in r.coordinates]
    np.testing.assert_array_equal(r.actual_rad[0], q[0, free])
    np.testing.assert_array_equal(r.actual_rad_s[0], v[0, free])
    np.testing.assert_array_equal(r.desired_rad, q[:, free])


def test_tracking_within_half_a_degree_with_default_gains(flight):
    """Knee velocities up to about 7 rad/s: the lag qdot / Kp is at most 0.2 deg."""
    _, _, _, r = flight
    rms = tracking_rms_deg(r, steady_mask(r))
    assert list(rms.index) == list(FREE_COORDINATES)
    assert rms.max() < 0.5
    assert np.degrees(np.abs(r.error_rad).max()) < 0.5


def test_torques_follow_the_control_law(flight):
    """With one step per sample, the torques of row r are the law at row r + 1's state."""
    _, _, _, r = flight
    kp, kv, c = r.gains.arrays(r.coordinates)
    motor = kv * (kp * (r.desired_rad[1:] - r.actual_rad[1:]) - r.actual_rad_s[1:])
    np.testing.assert_allclose(r.motor_Nm[:-1], motor, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(r.damping_Nm[:-1], -c * r.actual_rad_s[1:], rtol=1e-12)
    np.testing.assert_array_equal(r.net_Nm, r.motor_Nm + r.damping_Nm)


def test_knee_moments_equal_inverse_dynamics_of_the_simulated_state(flight):
    """No load: mj_inverse on the simulated state and accelerations (q_full, v_full, a_full) of
    the whole model gives the net knee and ankle torques of the same row. The rows satisfy
    the same equations of motion the integrator solved, so the match is to round-off:
    1e-9 of the largest torque."""
    mj, cmap, _, r = flight
    inv = inverse_dynamics(mj, cmap, r.q_full, r.v_full, r.a_full, r.coordinates)
    scale = np.abs(r.net_Nm).max()
    np.testing.assert_allclose(r.net_Nm, inv, rtol=0, atol=1e-9 * scale)


def test_knee_and_ankle_moments_in_flight_depend_only_on_the_distal_segments(flight):
    """Doubling the masses and inertias of the trunk, head, arms and thighs leaves the knee and
    ankle generalised forces of the same motion unchanged (to round-off)."""
    mj, cmap, _, r = flight
    heavy = copy.deepcopy(mj)
    distal = {f"{s}_{seg}" for s in SIDES for seg in ("shank", "foot")}
    for b in range(1, heavy.nbody):
        if heavy.body(b).name not in distal:
            heavy.body_mass[b] *= 2.0
            heavy.body_inertia[b] *= 2.0
    rows = slice(30, None, 25)
    args = (r.q_full[rows], r.v_full[rows], r.a_full[rows], r.coordinates)
    light_id = inverse_dynamics(mj, cmap, *args)
    heavy_id = inverse_dynamics(heavy, cmap, *args)
    np.testing.assert_allclose(heavy_id, light_id, rtol=0, atol=1e-9 * np.abs(light_id).max())
    np.testing.assert_allclose(r.net_Nm[rows], light_id, rtol=0, atol=1e-9 * np.abs(light_id).max())


def test_knee_moments_match_inverse_dynamics_of_the_input_within_the_tracking_lag(flight):
    """Against the inverse dynamics of the *desired* motion the difference comes from the
    tracking error. The free angles follow the desired ones with a lag of about
    tau = 1 / Kp (0.5 ms), and a row's torque acts over the next step (h = 1 ms), so the
    difference is bounded by the torque change over tau + h: tolerance
    (tau + h) max|dT/dt| per coordinate (dT/dt of the desired inverse dynamics) plus 1e-3 of
    its range, after the 20 ms start-up transient. (The bound is conservative: the observed
    differences are at most about a fifth of it, 0.3 N m on a 130 N m knee flexion range.)"""
    mj, cmap, (t, q, v, a), r = flight
    desired = inverse_dynamics(mj, cmap, q, v, a, r.coordinates)
    mask = steady_mask(r)
    rate = np.abs(np.gradient(desired, t, axis=0)).max(axis=0)
    tau = 1.0 / r.gains.kp_per_s + r.timestep_s
    tol = tau * rate + 1e-3 * np.ptp(desired, axis=0)
    diff = np.abs(r.net_Nm[mask] - desired[mask]).max(axis=0)
    assert np.all(diff <= tol), dict(zip(r.coordinates, np.round(diff / tol, 2), strict=True))
    # and the comparison is not vacuous: the torques are tens of N m
    assert np.ptp(desired[:, 0]) > 10.0


def test_simulation_is_deterministic(full_model, flight):
    mj, cmap, (t, q, v, a), first = flight
    again = simulate_tracking(mj, cmap, t, q, v, a, None)
    for name in (
        "actual_rad",
        "actual_rad_s",
        "actual_rad_s2",
        "motor_Nm",
        "damping_Nm",
        "q_full",
        "v_full",
        "a_full",
    ):
        np.testing.assert_array_equal(getattr(again, name), getattr(first, name))


def test_foot_loads_enter_as_generalised_forces(full_model):
    """A constant 600 N upward force, 0.05 m in front of the right ankle's start position, plus
    a free moment, from 0.1 s (contact flag) on: the rows satisfy
    net = mj_inverse - J^T F (mj_inverse does not know the applied load), computed here
    with mj_jacBody on the foot body."""
    mj, cmap = full_model
    t, q, v, a = synthetic_motion(duration_s=0.3)
    contact = t >= 0.1
    d = mujoco.MjData(mj)
    d.qpos[:] = cmap.to_mujoco(q[0])
    mujoco.mj_kinematics(mj, d)
    foot = mj.body("right_foot").id
    cop = d.xpos[foot] + np.array([0.05, 0.0, -0.08])
    force = np.array([30.0, -20.0, 600.0])
    loads = foot_loads(t, force=force, cop=cop, free_moment=4.0, contact=contact)
    loads.force_N["right"][~contact] = 0.0
    loads.free_moment_Nm["right"][~contact] = 0.0
    r = simulate_tracking(mj, cmap, t, q, v, a, loads)
    inv = inverse_dynamics(mj, cmap, r.q_full, r.v_full, r.a_full, r.coordinates)
    idx = [cmap.names.index(c) for c in r.coordinates]
    ext = np.zeros_like(inv)
    jacp, jacr = np.zeros((3, mj.nv)), np.zeros((3, mj.nv))
    for row in np.flatnonzero(contact):
        d.qpos[:] = cmap.to_mujoco(r.q_full[row])
        mujoco.mj_kinematics(mj, d)
        mujoco.mj_comPos(mj, d)
        mujoco.mj_jac(mj, d, jacp, jacr, cop, foot)
        gen = jacp.T @ force + jacr.T @ np.array([0.0, 0.0, 4.0])
        ext[row] = cmap.from_mujoco(gen)[idx]
    scale = np.abs(inv).max()
    np.testing.assert_allclose(r.net_Nm, inv - ext, rtol=0, atol=1e-9 * scale)
    # the load matters: the right ankle dorsiflexion moment changes by tens of N m
    k = r.coordinates.index("right_ankle_dorsiflexion")
    assert np.abs(ext[contact, k]).max() > 10.0
    # the left leg does not feel it
    left = [i for i, c in enumerate(r.coordinates) if c.startswith("left_")]
    assert np.all(ext[:, left] == 0.0)


def test_substeps_keep_the_samples_exact(full_model):
    """Two steps per 1 kHz sample: prescribed coordinates still equal the input on the samples
    (Hermite interpolation between them) and the tracking stays within 0.5 deg."""
    mj, cmap = full_model
    t, q, v, a = synthetic_motion(duration_s=0.2)
    r = simulate_tracking(mj, cmap, t, q, v, a, None, timestep_s=0.0005)
    assert (r.steps_per_sample, r.n_steps, r.timestep_s) == (2, 400, pytest.approx(0.0005))
    prescribed = [i for i, c in enumerate(cmap.names) if c not in FREE_COORDINATES]
    np.testing.assert_allclose(r.q_full[:, prescribed], q[:, prescribed], rtol=0, atol=1e-9)
    assert tracking_rms_deg(r, steady_mask(r)).max() < 0.5


# --------------------------------------------------------------------------------------------
# Window, start condition and input checks
# --------------------------------------------------------------------------------------------


def test_window_selects_input_samples():
    mj, cmap = rig_model()
    t, q, v, a = constant_input(0.5)
    r = simulate_tracking(mj, cmap, t, q, v, a, None, start_s=0.1, end_s=0.3)
    assert r.time_s[0] == pytest.approx(0.1) and r.time_s[-1] == pytest.approx(0.3)
    assert len(r.time_s) == 201 and r.n_steps == 200


def test_start_in_flight_or_long_enough_before_initial_contact():
    mj, cmap = rig_model()
    t, q, v, a = constant_input(0.5)
    loads = foot_loads(t, force=(0, 0, 10.0), contact=(t >= 0.2))
    # in flight: any start, however close to contact
    r = simulate_tracking(mj, cmap, t, q, v, a, loads, start_s=0.19)
    assert r.time_s[0] == pytest.approx(0.19)
    # in contact: only at least 80 ms before the given initial contact
    with pytest.raises(ValueError, match="in contact at the start"):
        simulate_tracking(mj, cmap, t, q, v, a, loads, start_s=0.25)
    with pytest.raises(ValueError, match="only 0.0500 s before initial contact"):
        simulate_tracking(mj, cmap, t, q, v, a, loads, start_s=0.25, ic_s=0.3)
    r = simulate_tracking(mj, cmap, t, q, v, a, loads, start_s=0.25, ic_s=0.33)
    assert r.time_s[0] == pytest.approx(0.25)
    r = simulate_tracking(mj, cmap, t, q, v, a, loads, start_s=0.25, min_lead_s=None)
    assert r.time_s[0] == pytest.approx(0.25)


@pytest.mark.parametrize(
    "change, message",
    [
        ("nonuniform", "uniform"),
        ("shape", "must have shape"),
        ("nan", "NaN"),
        ("window", "within the input"),
        ("loads", "do not cover"),
        ("timestep", "timestep_s"),
    ],
)
def test_invalid_inputs_raise(change, message):
    mj, cmap = rig_model()
    t, q, v, a = constant_input(0.2)
    loads, kwargs = None, {}
    if change == "nonuniform":
        t = t.copy()
        t[5] += 2e-4
    elif change == "shape":
        q = np.zeros((len(t), 2))
    elif change == "nan":
        v = v.copy()
        v[3, 0] = np.nan
    elif change == "window":
        kwargs = {"end_s": 0.5}
    elif change == "loads":
        loads = FootLoads.zero(t[:50])
    elif change == "timestep":
        kwargs = {"timestep_s": 0.0}
    with pytest.raises(ValueError, match=message):
        simulate_tracking(mj, cmap, t, q, v, a, loads, **kwargs)


def test_model_joint_damping_on_a_free_coordinate_is_refused():
    xml = """
    <mujoco><worldbody><body name="right_foot">
      <joint name="right_knee_flexion" axis="0 1 0" damping="1"/>
      <inertial pos="0.4 0 0" mass="4" diaginertia="0.01 0.05 0.05"/>
    </body></worldbody></mujoco>"""
    mj = mujoco.MjModel.from_xml_string(xml)
    cmap = CoordinateMap(
        names=("right_knee_flexion",), mujoco=np.array([0]), pinocchio=np.array([0])
    )
    t, q, v, a = constant_input(0.1)
    with pytest.raises(ValueError, match="damping"):
        simulate_tracking(mj, cmap, t, q, v, a, None)


# --------------------------------------------------------------------------------------------
# Output table and summaries
# --------------------------------------------------------------------------------------------


def test_table_columns_and_smoothing(flight):
    _, _, _, r = flight
    table = r.to_table(smoothing_window_samples=11)
    expected = ["time_s"]
    for c in FREE_COORDINATES:
        expected += [
            f"{c}_{s}"
            for s in (
                "desired_rad",
                "actual_rad",
                "actual_rad_s",
                "motor_Nm",
                "damping_Nm",
                "Nm",
                "smoothed_Nm",
            )
        ]
    assert list(table.columns) == expected
    assert len(table) == len(r.time_s)
    c = "right_knee_flexion"
    np.testing.assert_array_equal(
        table[f"{c}_Nm"], table[f"{c}_motor_Nm"] + table[f"{c}_damping_Nm"]
    )
    # triangular 11-sample average, checked at an inner row by hand
    k = 200
    w = np.array([1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1], float)
    manual = np.dot(w / w.sum(), table[f"{c}_Nm"].to_numpy()[k - 5 : k + 6])
    assert table[f"{c}_smoothed_Nm"].iloc[k] == pytest.approx(manual, rel=1e-12)
    assert "smoothed" not in "".join(r.to_table().columns)


def test_tracking_rms_deg_by_hand():
    n = 4
    err = np.radians(np.array([[1.0, 0.0], [-1.0, 0.0], [1.0, 2.0], [-1.0, 2.0]]))
    zeros = np.zeros((n, 2))
    r = SimulationResult(
        time_s=np.arange(n) * 0.001,
        coordinates=("a", "b"),
        desired_rad=err,
        actual_rad=zeros,
        actual_rad_s=zeros,
        actual_rad_s2=zeros,
        motor_Nm=zeros,
        damping_Nm=zeros,
        names=("a", "b"),
        q_full=zeros,
        v_full=zeros,
        a_full=zeros,
        gains=TrackingGains.configured(),
        timestep_s=0.001,
        steps_per_sample=1,
        n_steps=n - 1,
    )
    rms = tracking_rms_deg(r)
    assert rms["a"] == pytest.approx(1.0) and rms["b"] == pytest.approx(np.sqrt(2.0))
    rms = tracking_rms_deg(r, np.array([False, False, True, True]))
    assert rms["b"] == pytest.approx(2.0)
    with pytest.raises(ValueError):
        tracking_rms_deg(r, np.zeros(n, bool))
    assert isinstance(rms, pd.Series)


# --------------------------------------------------------------------------------------------
# The benchmark script
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("with_grf", [False, True], ids=["flight", "grf"])
def test_benchmark_script_runs(tmp_path, with_grf):
    g = geometry_from_height(1.75, "male")
    model = tmp_path / "model.xml"
    model.write_text(build_mjcf(anthropometry_table(70.0, 1.75, "male", g), g, model_name="t"))
    t, q, v, a = synthetic_motion(duration_s=0.2)
    table = {"time_s": t}
    for j, coord in enumerate(cv.COORDINATES):
        col = f"{coord}_{cv.coordinate_unit(coord)}"
        table[col], table[f"{col}_s"], table[f"{col}_s2"] = q[:, j], v[:, j], a[:, j]
    kin = tmp_path / "kinematics.parquet"
    pd.DataFrame(table).to_parquet(kin)
    args = [str(model), str(kin)]
    if with_grf:
        loads = foot_loads(t, force=(0, 0, 500.0), cop=(0.5, -0.1, 0.0), contact=t >= 0.1)
        grf = tmp_path / "grf.parquet"
        loads.to_table().to_parquet(grf)
        args.append(str(grf))
    script = Path(__file__).resolve().parents[1] / "workflow/scripts/benchmark_simulation.py"
    proc = subprocess.run(
        [sys.executable, str(script), *args, "--repeats", "1"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "steps/s" in proc.stdout and "ratio" in proc.stdout
    assert ("none (flight" in proc.stdout) != with_grf
