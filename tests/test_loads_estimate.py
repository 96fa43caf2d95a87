"""Known answers of the GRF estimate and the published moments: ballistic flight gives no
force, a quiet stance one body weight, the impulse equals the momentum change, the friction
cone is kept and flagged, the stance is one interval ending on force, and the external
moment's sign follows the ACL literature."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from settings_presets import plain_grf

from aclmoments import conventions as cv
from aclmoments.estimation.grf import G_M_S2, consistent_grf, friction_clip, stance_end
from aclmoments.physics import inverse_dynamics as idyn
from aclmoments.physics.bodymodel import anthropometry_table, build_mjcf, geometry_from_height
from aclmoments.physics.engines import (
    coordinate_map,
    load_mujoco,
    load_pinocchio,
    pinocchio_body_joints,
)
from aclmoments.physics.loads import FootLoads

MASS = 70.0
BW = MASS * G_M_S2
DT = 0.001


def test_ballistic_flight_gives_zero_force():
    t = np.arange(0.0, 0.4, DT)
    pos = np.stack([3.0 * t, 0.2 * t, 1.0 + 1.5 * t - 0.5 * G_M_S2 * t**2], axis=1)
    force, info = consistent_grf(t, pos, MASS, np.zeros(len(t), bool))
    assert_allclose(force, 0.0, atol=0)
    # Loaded samples in a purely ballistic motion: the fit finds no force either.
    loaded = (t > 0.1) & (t < 0.3)
    force, info = consistent_grf(t, pos, MASS, loaded, smoothing=1e-6)
    assert np.abs(force).max() < 1e-3 * BW
    assert info["consistent_fit_rms_m"] < 1e-9


def test_quiet_stance_gives_body_weight():
    t = np.arange(0.0, 0.5, DT)
    pos = np.tile([0.1, 0.0, 0.95], (len(t), 1))
    force, _ = consistent_grf(t, pos, MASS, np.ones(len(t), bool))
    assert_allclose(force[:, 2], BW, rtol=1e-6)
    assert_allclose(force[:, :2], 0.0, atol=1e-6 * BW)


def landing(t, t0=0.1, t1=0.35, peak_bw=2.5):
    """A COM that falls, is loaded by a half-sine vertical force and a braking force over
    [t0, t1], and flies off: exact positions by integration."""
    fz = np.where((t >= t0) & (t <= t1), peak_bw * BW * np.sin(np.pi * (t - t0) / (t1 - t0)), 0.0)
    fx = -0.3 * fz
    acc = np.stack([fx / MASS, np.zeros_like(t), fz / MASS - G_M_S2], axis=1)
    vel = np.array([4.0, 0.0, -1.5]) + np.cumsum(acc, axis=0) * DT
    pos = np.array([0.0, 0.0, 1.0]) + np.cumsum(vel, axis=0) * DT
    return pos, np.stack([fx, np.zeros_like(t), fz], axis=1)


def test_impulse_equals_momentum_change_and_peak_is_recovered():
    t = np.arange(0.0, 0.5, DT)
    pos, truth = landing(t)
    loaded = (t >= 0.1) & (t <= 0.35)
    force, _ = consistent_grf(t, pos, MASS, loaded, knot_s=0.005, smoothing=1e-8)
    # Momentum change between the two ballistic flights (from the fitted COM path itself is
    # the same as from the data here): the impulse of force + gravity over the trial.
    v_before = (pos[60] - pos[40]) / (20 * DT)
    v_after = (pos[-20] - pos[-40]) / (20 * DT)
    gravity = np.array([0.0, 0.0, -G_M_S2]) * MASS * (t[-30] - t[50])
    impulse = np.trapezoid(force, t, axis=0)
    assert_allclose(impulse + gravity, MASS * (v_after - v_before), atol=0.01 * BW * 0.25)
    assert force[:, 2].max() == pytest.approx(truth[:, 2].max(), rel=0.03)
    assert (force[:, 2] >= 0).all()
    # Ballistic outside the contact: no force, and no step at IC (the force starts at zero).
    assert_allclose(force[~loaded], 0.0, atol=0)
    first = np.flatnonzero(loaded)[0]
    assert force[first, 2] < 0.05 * BW


def test_friction_clip_keeps_the_cone_and_flags():
    f = np.array([[300.0, 400.0, 1000.0], [900.0, 1200.0, 1000.0], [10.0, 0.0, -5.0]])
    out, flag = friction_clip(f, 1.0)
    assert flag.tolist() == [False, True, True]
    assert_allclose(out[0], f[0])
    assert np.hypot(*out[1, :2]) == pytest.approx(1000.0)
    assert_allclose(out[1, :2] / np.linalg.norm(out[1, :2]), [0.6, 0.8])  # direction kept
    assert_allclose(out[2], 0.0)
    out, flag = friction_clip(f, 0.4)
    assert flag.tolist() == [True, True, True]
    assert np.all(np.hypot(out[:, 0], out[:, 1]) <= 0.4 * out[:, 2] + 1e-9)


def test_stance_ends_on_force_not_on_speed():
    n = 400
    fz = np.full(n, 2.0 * BW)
    fz[250:] = 0.0  # take-off at sample 250
    fz[120:135] = 0.0  # a 15 ms noise dip: shorter than min_gap_s, averaged away
    height = np.zeros(n)
    end, source = stance_end(100, fz, height, DT, BW, plain_grf())
    # The 50 ms centred average falls below 0.05 BW within half a window of the take-off:
    # the stance is one interval ending within 25 ms of it.
    assert 250 <= end <= 250 + 25
    assert source.endswith("threshold")
    # A record that ends 60 ms after take-off (an injury clip's short tail) still ends the
    # stance at take-off, not at the end of the record.
    short = np.where(np.arange(n) < n - 60, 2.0 * BW, 0.0)
    end, source = stance_end(100, short, np.zeros(n), DT, BW, plain_grf())
    assert n - 60 <= end <= n - 60 + 25
    assert source.endswith("threshold")
    # A foot that clearly rises ends the stance even if the force estimate stays high.
    height = np.where(np.arange(n) >= 300, 0.2, 0.0)
    end, source = stance_end(100, np.full(n, BW), height, DT, BW, plain_grf())
    assert end == 300 and source.endswith("rises")


@pytest.fixture(scope="module")
def body(tmp_path_factory):
    geometry = geometry_from_height(1.75, "male")
    table = anthropometry_table(MASS, 1.75, "male", geometry)
    path = tmp_path_factory.mktemp("body") / "model.xml"
    path.write_text(build_mjcf(table, geometry, model_name="t"))
    mj, pm = load_mujoco(path), load_pinocchio(path)
    return mj, pm, coordinate_map(mj, pm, cv.COORDINATES)


def test_lateral_push_on_the_foot_is_external_valgus_loading(body):
    """Upright, weightless apart from the load: the ground pushes the right foot laterally
    (toward -y, away from the midline). That bends the knee into valgus: the external knee
    abduction moment is positive, the internal (generalised) one negative."""
    mj, pm, cmap = body
    n = 1
    q = np.zeros((n, len(cmap.names)))
    q[:, 2] = 1.0
    zero = np.zeros_like(q)
    f = np.array([[0.0, -100.0, 0.0]])
    cop = np.array([[0.05, -0.1, 0.0]])
    loads = FootLoads(
        np.zeros(n),
        {"right": f, "left": np.zeros((n, 3))},
        {"right": cop, "left": np.zeros((n, 3))},
        {"right": np.zeros(n), "left": np.zeros(n)},
        {"right": np.ones(n, bool), "left": np.zeros(n, bool)},
    )
    pm.gravity.linear[:] = 0.0
    try:
        tau = idyn.pinocchio_inverse_dynamics(
            pm, cmap, pinocchio_body_joints(mj, pm), q, zero, zero, loads
        )
    finally:
        pm.gravity.linear[:] = [0.0, 0.0, -G_M_S2]
    table = pd.DataFrame({f"{c}_Nm": tau[:, k] for k, c in enumerate(cmap.names)})
    angles = pd.DataFrame({f"{c}_rad": q[:, k] for k, c in enumerate(cmap.names)})
    kw = dict(angles=angles, body_mass_kg=MASS, height_m=1.75)
    ext = cv.publish_moments(table, ("right_knee",), convention="external", frame="jcs", **kw)
    internal = cv.publish_moments(table, ("right_knee",), convention="internal", frame="jcs", **kw)
    assert table["right_knee_valgus_Nm"].iloc[0] < -1.0
    assert ext["right_knee_valgus_ext_Nm"].iloc[0] > 1.0
    assert_allclose(ext["right_knee_valgus_ext_Nm"], -internal["right_knee_valgus_int_Nm"])
    assert_allclose(ext["right_knee_valgus_ext_Nm_kg"], ext["right_knee_valgus_ext_Nm"] / MASS)
    assert_allclose(
        ext["right_knee_valgus_ext_pct_BWh"],
        100 * ext["right_knee_valgus_ext_Nm"] / (BW * 1.75),
    )
    # Upright, every frame coincides: the distal frame gives the same numbers.
    distal = cv.publish_moments(table, ("right_knee",), convention="external", frame="distal", **kw)
    assert_allclose(distal.to_numpy(), ext.to_numpy(), atol=1e-9)


def test_distal_frame_projection_is_the_moment_vector_on_the_distal_axes():
    rng = np.random.default_rng(0)
    for joint in ("right_knee", "left_ankle"):
        q = rng.uniform(-0.6, 0.6, (20, 3))
        m = rng.normal(size=(20, 3))  # moment vectors in the proximal frame
        p = cv._frame_projection(joint, q)
        for k in range(20):
            rel = cv.joint_rotation(joint, q[k])
            axes = idyn.cardan_axes_world(joint, rel, q[k])  # proximal frame = world here
            tau = axes @ m[k]
            distal = np.array([m[k] @ (rel @ ax) for _, ax in cv.JOINT_HINGES[joint]])
            assert_allclose(p[k] @ tau, distal, atol=1e-12)


def test_band_and_labels_name_the_convention():
    assert cv.band_columns("right_knee_valgus_ext_Nm") == (
        "right_knee_valgus_ext_cop_lo_Nm",
        "right_knee_valgus_ext_cop_hi_Nm",
    )
    assert cv.band_columns("x_ext_pct_BWh")[1] == "x_ext_cop_hi_pct_BWh"
    label = cv.moment_label("right_knee_valgus", "external", "jcs")
    assert label.startswith("external knee abduction (valgus) moment (JCS)")
    with pytest.raises(ValueError):
        cv.moment_tag("clinical")


def noisy_samples(t, pos, rate_hz=200.0, noise_m=0.001, seed=3):
    """COM samples of a capture at ``rate_hz`` with white position noise (seeded)."""
    step = int(round(1.0 / (rate_hz * DT)))
    rng = np.random.default_rng(seed)
    return t[::step], pos[::step] + rng.normal(0.0, noise_m, pos[::step].shape)


def test_take_off_is_where_the_com_turns_ballistic():
    from aclmoments.estimation.grf import TAKEOFF_COARSE, consistent_takeoff

    t = np.arange(0.0, 0.5, DT)
    pos, _ = landing(t, t0=0.1, t1=0.35)
    args = (t, pos, MASS, np.zeros(len(t), bool), 100, 130, len(t))
    # Coarse to fine finds the same end and scores fewer candidates. The first seed is
    # noisy_samples' default: its full search is the end checked first.
    for seed in (3, 4, 5):
        fit_t, fit_pos = noisy_samples(t, pos, seed=seed)
        kw = dict(fit_time_s=fit_t, fit_com_m=fit_pos)
        every, every_info = consistent_takeoff(*args, **kw)
        if seed == 3:
            assert abs(t[min(every, len(t) - 1)] - 0.35) <= 0.015
            assert every_info["takeoff_candidates"] > 10
        fast, fast_info = consistent_takeoff(*args, coarse=TAKEOFF_COARSE, **kw)
        assert fast == every
        assert every_info["takeoff_candidates_scored"] == every_info["takeoff_candidates"]
        assert fast_info["takeoff_candidates_scored"] < every_info["takeoff_candidates"] / 2


def test_gcv_fit_of_noisy_lab_samples_recovers_the_peak():
    t = np.arange(0.0, 0.5, DT)
    pos, truth = landing(t)
    fit_t, fit_pos = noisy_samples(t, pos)
    loaded = (t >= 0.1) & (t <= 0.35)
    force, info = consistent_grf(
        t, pos, MASS, loaded, smoothing="gcv", fit_time_s=fit_t, fit_com_m=fit_pos
    )
    assert info["consistent_smoothing_source"] == "generalised cross-validation"
    assert info["consistent_fit_samples"] == len(fit_t)
    assert force[:, 2].max() == pytest.approx(truth[:, 2].max(), rel=0.05)
    # Residual of the order of the position noise (1 mm), not fitted to zero.
    assert 0.0005 < info["consistent_fit_rms_m"] < 0.0015


def _summary_grf(t, contact, fz, **extra):
    """A grf.parquet-like table of the injured (right) foot for the kinematics summary."""
    return pd.DataFrame(
        {
            "time_s": t,
            "right_contact": contact,
            "grf_vertical_N": fz,
            "grf_ap_N": 0.0,
            "grf_ml_N": 0.0,
            **extra,
        }  # fmt: skip
    )


def test_peak_context_reports_impulse_mean_and_near_ic_flag():
    from aclmoments.outputs.tables import kinematics_summary_row, peak_context

    t = np.arange(0.0, 0.3, DT)
    fz = np.where((t >= 0.1) & (t < 0.2), 2.0 * BW, 0.0)
    ctx = peak_context(t, fz, 100, 200, 100, MASS)
    assert ctx["vertical_impulse_Ns"] == pytest.approx(2.0 * BW * 0.099, rel=1e-9)
    assert ctx["mean_vertical_grf_50ms_at_max_BW"] == pytest.approx(2.0)
    contact = fz > 0
    grf = _summary_grf(t, contact, fz, friction_clipped=contact & (t < 0.105))
    kin = pd.DataFrame(
        {f"right_knee_{a}_rad": np.zeros(len(t)) for a in ("flexion", "valgus", "int_rotation")}
    )
    case = {"case_id": "x", "injured_side": "right", "body_mass_kg": MASS}
    row = kinematics_summary_row(case, kin, grf, {"ic_time_s": 0.1}, ic_peak_window_s=0.02)
    assert row["peak_near_ic"] is True  # a flat force peaks at its first sample: at IC
    assert row["friction_clipped_samples"] == 5


def _shares(left, right):
    from aclmoments.estimation.grf import share_forces

    total = np.tile([0.0, 0.0, BW], (len(left), 1))
    forces, both = share_forces(total, {"left": np.asarray(left), "right": np.asarray(right)})
    return forces["left"][:, 2] / BW, forces["right"][:, 2] / BW, both


def test_double_support_transfers_the_load_without_a_step():
    n = 100
    left, right = np.zeros(n, bool), np.zeros(n, bool)
    right[:60] = True
    left[40:] = True  # the load goes from the right foot to the left one
    l_share, r_share, both = _shares(left, right)
    assert_allclose(l_share + r_share, 1.0)
    assert both.sum() == 20
    assert np.all(np.diff(l_share[35:65]) >= 0)
    assert np.abs(np.diff(r_share)).max() < 0.06  # no step at either end


def test_a_brief_touch_of_the_other_foot_takes_a_share_that_rises_and_falls():
    n = 100
    left, right = np.zeros(n, bool), np.ones(n, bool)
    left[40:60] = True  # the left foot touches down and lifts while the right one stays
    l_share, r_share, _ = _shares(left, right)
    assert_allclose(l_share + r_share, 1.0)
    assert l_share.max() == pytest.approx(0.5, abs=0.01)
    assert l_share[39] == 0.0 and l_share[60] == 0.0
    assert np.abs(np.diff(r_share)).max() < 0.1  # the right foot's force never steps


def test_table1_times_are_from_ic_when_the_stance_starts_a_frame_before_it():
    """The stance may start one pose frame before IC (grf.ic_lead_frames): the peak's time,
    the contact duration and the angle ranges of Table 1 still count from IC."""
    from aclmoments.outputs.tables import kinematics_summary_row

    t = np.arange(0.0, 0.3, DT)
    contact = (t >= 0.08) & (t < 0.2)  # IC given at 0.1 s
    fz = np.where(contact, BW * (1.0 + np.exp(-(((t - 0.13) / 0.01) ** 2))), 0.0)
    grf = _summary_grf(t, contact, fz)
    flexion = np.where(t < 0.1, 1.0, 0.5)  # rad: only the pre-IC frame is at 1 rad
    kin = pd.DataFrame(
        {
            "right_knee_flexion_rad": flexion,
            "right_knee_valgus_rad": 0.0,
            "right_knee_int_rotation_rad": 0.0,
        }  # fmt: skip
    )
    case = {"case_id": "x", "injured_side": "right", "body_mass_kg": MASS}
    row = kinematics_summary_row(case, kin, grf, {"ic_time_s": 0.1}, ic_peak_window_s=0.02)
    assert row["time_of_max_from_ic_s"] == pytest.approx(0.03, abs=1.5 * DT)
    assert row["contact_duration_s"] == pytest.approx(0.099, abs=1.5 * DT)
    assert row["knee_flexion_max_deg"] == pytest.approx(np.rad2deg(0.5))
    assert row["peak_near_ic"] is False
