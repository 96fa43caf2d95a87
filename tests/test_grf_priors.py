"""Known answers of the load estimator's priors: the lever rule of double support, the lead
of the stance before a frame-quantised IC, the impact window of the roughness penalty, the
lean prior of the horizontal force (a linear inverted pendulum), the flight noise of the
rate of angular momentum, the precision-weighted COP and the bounded free moment."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from settings_presets import plain_grf

from aclmoments.estimation.grf import (
    G_M_S2,
    SOLE_POINTS,
    compute_grf,
    consistent_grf,
    contact_envelope,
    fit_cop_offset,
    flight_hdot_noise,
    fuse_cop,
    share_forces,
    support_point,
)

MASS = 70.0
BW = MASS * G_M_S2
DT = 0.001


def _feet(n, left_xy, right_xy, z_left=0.0, z_right=0.0):
    """Sole points of two flat feet 0.24 m long (heel at x - 0.12), at heights z."""
    out = {}
    for side, (x, y), z in (("left", left_xy, z_left), ("right", right_xy, z_right)):
        zz = np.broadcast_to(np.asarray(z, float), (n,))
        pts = {
            "heel": (x - 0.06, y),
            "toe": (x + 0.18, y),
            "forefoot_medial": (x + 0.12, y + (0.04 if side == "right" else -0.04)),
            "forefoot_lateral": (x + 0.12, y - (0.04 if side == "right" else -0.04)),
        }
        out[side] = {
            p: np.column_stack([np.full(n, px), np.full(n, py), zz]) for p, (px, py) in pts.items()
        }
    return out


def _com_table(t, pos, vel=None, acc=None, hdot=None):
    n = len(t)
    pos = np.broadcast_to(np.asarray(pos, float), (n, 3))
    vel = np.zeros((n, 3)) if vel is None else np.broadcast_to(vel, (n, 3))
    acc = np.zeros((n, 3)) if acc is None else np.broadcast_to(acc, (n, 3))
    hdot = np.zeros((n, 3)) if hdot is None else np.broadcast_to(hdot, (n, 3))
    data = {"time_s": t}
    for k, a in enumerate("xyz"):
        data[f"com_{a}_m"] = pos[:, k]
        data[f"com_{a}_m_s"] = vel[:, k]
        data[f"com_{a}_m_s2"] = acc[:, k]
        data[f"angular_momentum_rate_{a}_Nm"] = hdot[:, k]
    return pd.DataFrame(data)


# --------------------------------------------------------------------------------------------
# Double support: the lever rule
# --------------------------------------------------------------------------------------------


def test_contact_envelope_ramps_in_and_out_and_is_one_at_the_trial_edges():
    contact = np.zeros(100, bool)
    contact[20:60] = True
    env = contact_envelope(contact, 10)
    assert np.all(env[~contact] == 0.0)
    assert_allclose(env[29:51], 1.0)
    assert np.all(np.diff(env[20:30]) > 0) and np.all(np.diff(env[50:60]) < 0)
    assert 0 < env[20] < 0.05 and 0 < env[59] < 0.05
    edge = np.ones(50, bool)
    assert_allclose(contact_envelope(edge, 10), 1.0)  # no ramp at the trial's ends


def test_lever_rule_shares_by_the_other_foots_distance():
    n = 200
    contact = {"left": np.ones(n, bool), "right": np.ones(n, bool)}
    total = np.tile([0.0, 0.0, BW], (n, 1))
    # The COM 0.1 m from the left foot and 0.3 m from the right: 3/4 on the left.
    dist = {"left": np.full(n, 0.1), "right": np.full(n, 0.3)}
    forces, both = share_forces(total, contact, dist, ramp_samples=20)
    assert both.all()
    assert_allclose(forces["left"][:, 2], 0.75 * BW, rtol=1e-12)
    assert_allclose(forces["left"] + forces["right"], total, rtol=1e-12)


def test_a_swing_foot_near_the_ground_far_from_the_com_takes_little_and_no_step():
    n = 300
    right = np.ones(n, bool)
    left = np.zeros(n, bool)
    left[100:220] = True  # detected "contact" of a swing foot passing near the ground
    total = np.tile([0.0, 0.0, 2.0 * BW], (n, 1))
    dist = {"left": np.full(n, 0.6), "right": np.full(n, 0.1)}
    forces, _ = share_forces(total, {"left": left, "right": right}, dist, ramp_samples=20)
    share_left = forces["left"][:, 2] / total[:, 2]
    assert share_left.max() == pytest.approx(0.1 / 0.7, rel=1e-9)  # (1/0.6) / (1/0.6 + 1/0.1)
    # ... and it rises and falls over the ramp: no step larger than 2 % of the force.
    assert np.abs(np.diff(forces["right"][:, 2])).max() < 0.02 * total[0, 2]


def test_quiet_standing_with_the_lever_rule_is_symmetric():
    n = 50
    t = np.arange(n) * DT
    sole = _feet(n, (0.0, 0.12), (0.0, -0.12))
    com = _com_table(t, (0.06, 0.0, 0.95))
    table, info = compute_grf(t, com, sole, MASS, "right", plain_grf(double_support="lever"))
    assert_allclose(table["left_grf_z_N"], 0.5 * BW, rtol=1e-9)
    assert_allclose(table["right_grf_z_N"], 0.5 * BW, rtol=1e-9)
    assert info["double_support_rule"] == "lever"


def test_support_point_is_the_lever_weighted_foot_midpoint():
    n = 4
    sole = _feet(n, (0.0, 0.2), (0.0, -0.2))
    com = np.tile([0.06, 0.1, 1.0], (n, 1))  # 0.1 m from the left midpoint, 0.3 m from the right
    contact = {"left": np.ones(n, bool), "right": np.ones(n, bool)}
    p = support_point(sole, contact, com, ground_m=0.0)
    assert_allclose(p[:, 1], (0.2 / 0.1 - 0.2 / 0.3) / (1 / 0.1 + 1 / 0.3), rtol=1e-12)
    assert_allclose(p[:, 0], 0.06, rtol=1e-12)
    contact["right"][:] = False
    assert_allclose(support_point(sole, contact, com, 0.0)[:, 1], 0.2)


# --------------------------------------------------------------------------------------------
# Stance lead before a frame-quantised IC
# --------------------------------------------------------------------------------------------


def test_the_stance_starts_one_pose_frame_before_a_given_ic():
    n = 400
    t = np.arange(n) * DT
    ic = 0.2
    z = np.where(t < ic - 0.03, 0.3, 0.0)  # the foot comes down 30 ms before IC
    sole = _feet(n, (0.0, 0.12), (0.5, -0.12), z_left=0.5, z_right=z)
    com = _com_table(t, (0.5, 0.0, 0.95))
    frames = np.arange(0.0, t[-1] + 1e-9, 0.02)  # 50 Hz pose frames
    raw = (frames, np.tile([0.5, 0.0, 0.95], (len(frames), 1)))
    settings = plain_grf(estimator="consistent", ic_lead_frames=1.0)
    table, info = compute_grf(
        t, com, sole, MASS, "right", settings, ic_time_s=ic, contact_end_s=0.35, raw_com=raw
    )
    first = t[np.argmax(table["right_contact"].to_numpy())]
    assert first == pytest.approx(ic - 0.02, abs=1.5 * DT)
    assert info["stance_lead_s"] == pytest.approx(0.02, abs=1.5 * DT)
    assert info["ic_time_s"] == ic  # IC itself is the given one
    assert_allclose(table["time_from_ic_s"], t - ic)


def test_a_take_off_in_a_short_record_tail_ends_the_stance_where_the_com_turns_ballistic():
    # The record ends 60 ms after take-off and the filtered COM acceleration is biased toward
    # zero there (the odd reflection of a zero-lag filter near the record's end), so the
    # averaged Newton force stays near body weight and the foot does not rise far: force and
    # height leave the stance open. The raw COM samples are ballistic after take-off, and the
    # stance ends where the fit says so.
    t = np.arange(0.0, 0.41, DT)
    pos, fz, on = impact_landing(t, t0=0.1, t1=0.35)
    acc = np.gradient(np.gradient(pos, DT, axis=0), DT, axis=0)
    acc[t > 0.35] = 0.0  # the filter's edge bias: Newton force = body weight
    n = len(t)
    sole = _feet(n, (0.0, 0.3), (0.0, -0.12), z_left=0.5, z_right=0.0)
    com = _com_table(t, pos, acc=acc)
    frames = slice(None, None, 5)  # 200 Hz
    rng = np.random.default_rng(7)
    raw = (t[frames], pos[frames] + rng.normal(0.0, 0.001, pos[frames].shape))
    settings = plain_grf(estimator="consistent", consistent_smoothing=1e-3)
    table, info = compute_grf(t, com, sole, MASS, "right", settings, ic_time_s=0.1, raw_com=raw)
    end = t[np.flatnonzero(table["right_contact"].to_numpy())[-1]]
    assert "take-off that best explains the COM path" in info["contact_end_source"]
    assert end == pytest.approx(0.35, abs=0.015)
    assert "did not end it" in info["stance_rule"]


# --------------------------------------------------------------------------------------------
# The consistent fit: impact window and lean prior
# --------------------------------------------------------------------------------------------


def impact_landing(t, t0=0.1, t1=0.35):
    """A landing with an impact transient: a 3.5 BW peak 20 ms after contact over a 1.5 BW
    half-sine plateau; exact COM positions by integration."""
    s = np.clip(t - t0, 0, None)
    on = (t >= t0) & (t <= t1)
    plateau = 1.5 * np.sin(np.pi * (t - t0) / (t1 - t0))
    impact = 2.5 * (s / 0.02) ** 2 * np.exp(2 * (1 - s / 0.02)) * (s < 0.1)
    fz = np.where(on, (plateau + impact) * BW, 0.0)
    acc = np.stack([np.zeros_like(t), np.zeros_like(t), fz / MASS - G_M_S2], axis=1)
    vel = np.array([0.0, 0.0, -2.0]) + np.cumsum(acc, axis=0) * DT
    pos = np.array([0.0, 0.0, 1.0]) + np.cumsum(vel, axis=0) * DT
    return pos, fz, on


def test_the_impact_window_recovers_a_sharp_impact_peak():
    t = np.arange(0.0, 0.45, DT)
    pos, fz, on = impact_landing(t)
    frames = slice(None, None, 5)  # 200 Hz
    peak = fz.max()
    fit = {"fit_time_s": t[frames], "fit_com_m": pos[frames], "smoothing": 1e-3}
    plain, _ = consistent_grf(t, pos, MASS, on, **fit)
    relieved, _ = consistent_grf(t, pos, MASS, on, impact=(0.04, 0.01), **fit)
    err_plain = abs(plain[:, 2].max() / peak - 1)
    err_relieved = abs(relieved[:, 2].max() / peak - 1)
    rms_plain = np.sqrt(np.mean((plain[on, 2] - fz[on]) ** 2)) / BW
    rms_relieved = np.sqrt(np.mean((relieved[on, 2] - fz[on]) ** 2)) / BW
    # Measured: peak 23 % low and 0.57 BW RMS without the window, 19 % and 0.25 BW with it
    # (exact positions: the roughness penalty alone smooths the impact).
    assert err_relieved < err_plain - 0.02
    assert rms_relieved < 0.5 * rms_plain
    assert rms_relieved < 0.3


def test_the_lean_prior_recovers_a_linear_inverted_pendulum():
    """x'' = (g / z) x at constant height: the force F = M g (x / z, 0, 1) points from the
    support point at the origin through the COM, which is what the lean prior says; with
    exact positions the prior changes nothing and with noisy ones it removes the noise."""
    z0 = 1.0
    omega = np.sqrt(G_M_S2 / z0)
    t = np.arange(0.0, 0.3, DT)
    x = 0.02 * np.cosh(omega * t) + 0.1 / omega * np.sinh(omega * t)
    pos = np.column_stack([x, np.zeros_like(t), np.full_like(t, z0)])
    true_fx = MASS * G_M_S2 * x / z0
    loaded = np.ones(len(t), bool)
    support = np.zeros((len(t), 3))
    frames = slice(None, None, 20)  # 50 Hz
    rng = np.random.default_rng(3)
    noisy = pos[frames] + rng.normal(0.0, 0.01, pos[frames].shape)

    def fit(com, weight):
        f, _ = consistent_grf(
            t,
            pos,
            MASS,
            loaded,
            smoothing=1e-2,
            fit_time_s=t[frames],
            fit_com_m=com,
            support_point_m=support,
            lean_weight=weight,
        )
        return np.sqrt(np.mean((f[:, 0] - true_fx) ** 2)) / BW

    assert fit(pos[frames], 1e-2) < 0.01  # exact data: the prior holds, no bias
    without, with_prior = fit(noisy, 0.0), fit(noisy, 1e-2)
    assert with_prior < 0.5 * without


# --------------------------------------------------------------------------------------------
# COP: flight noise of dH/dt, precision-weighted COP, bounded free moment
# --------------------------------------------------------------------------------------------


def test_flight_hdot_noise_is_the_robust_sd_of_the_flight_samples():
    rng = np.random.default_rng(0)
    hdot = rng.normal(0.0, 50.0, (4000, 3))
    flight = np.zeros(4000, bool)
    flight[:2000] = True
    hdot[~flight] += 5000.0  # stance samples are not looked at
    assert flight_hdot_noise(hdot, flight) == pytest.approx(50.0, rel=0.05)
    assert flight_hdot_noise(hdot, np.zeros(4000, bool)) is None


def test_fused_cop_weighs_the_two_estimates_by_their_precision():
    prior = np.array([[0.0, 0.0, 0.0]])
    am = np.array([[0.1, -0.1, 0.0]])
    # Equal SDs: the midpoint; a noiseless angular-momentum COP wins; a noisy one loses.
    assert_allclose(fuse_cop(prior, am, 0.05, np.array([0.05])), [[0.05, -0.05, 0.0]])
    assert_allclose(fuse_cop(prior, am, 0.05, np.array([0.0])), am)
    assert_allclose(fuse_cop(prior, am, 0.05, np.array([5.0])), prior, atol=1e-4)


def test_the_cop_offset_fit_recovers_a_smooth_offset_through_noise():
    # A heel-to-toe prior path and a true COP 1-3 cm off it along a quadratic in time; the
    # measured COP carries 4 cm of white noise per sample. Fitted over the contact, the
    # offset comes back to a few millimetres; averaged per sample with the prior (SD 0.1 m),
    # the noise stays.
    n = 200
    tau = np.linspace(-1.0, 1.0, n)
    prior = np.column_stack([np.linspace(-0.06, 0.18, n), np.zeros(n), np.zeros(n)])
    offset = np.column_stack([-0.015 + 0.01 * tau, 0.01 + 0.02 * tau**2])
    truth = prior.copy()
    truth[:, :2] += offset
    rng = np.random.default_rng(3)
    measured = truth.copy()
    measured[:, :2] += rng.normal(0.0, 0.04, (n, 2))
    weight = np.full(n, 1.0 / 0.04**2)
    fitted = fit_cop_offset(prior, measured, weight, [(0, n)], 2, 1.0)
    fused = fuse_cop(prior, measured, 0.1, np.full(n, 0.04))

    def rms(cop):
        return np.sqrt(np.mean(np.sum((cop[:, :2] - truth[:, :2]) ** 2, axis=1)))

    assert rms(fitted) < 0.005 and rms(fused) > 0.03
    assert_allclose(fitted[:, 2], prior[:, 2])  # the height is the prior's
    # Without noise and with a weak prior the quadratic offset is exact; two runs are fitted
    # each on its own; a run of two samples keeps the prior.
    # (The offset restricted to a run is a quadratic in the run's own time too.)
    exact = fit_cop_offset(prior, truth, np.ones(n), [(0, 100), (100, 198), (198, 200)], 2, 1e3)
    assert_allclose(exact[:198, :2] - prior[:198, :2], offset[:198], atol=1e-6)
    assert_allclose(exact[198:], prior[198:])
    # A strong prior on the coefficients keeps the prior path.
    assert_allclose(fit_cop_offset(prior, truth, np.ones(n), [(0, n)], 2, 1e-9), prior, atol=1e-9)


def test_the_pipeline_fits_the_cop_offset_over_the_contact_with_the_flight_noise():
    # One right-foot stance (0.1-0.5 s) after a flight, the left foot in the air. The true
    # COP runs 1-2 cm off the foot point's heel-to-toe progression; the rate of angular
    # momentum carries 40 N m of noise, in flight too (where the noise is measured). The
    # offset fit (the default) finds the COP to under 1 cm; the per-sample average with the
    # foot point leaves several times that.
    t = np.arange(0.0, 0.5, DT)
    n = len(t)
    stance = t >= 0.1
    sole = _feet(n, (0.0, 0.12), (0.0, -0.12), z_left=0.4, z_right=np.where(stance, 0.0, 0.3))
    com_pos = np.column_stack([0.05 + 0.4 * (t - 0.1), np.full(n, -0.08), np.full(n, 0.95)])
    acc = np.zeros((n, 3))
    acc[~stance, 2] = -G_M_S2
    s = np.clip((t - 0.1) / 0.4, 0.0, 1.0)
    acc[stance, 0] = -2.0 + 4.0 * s[stance]
    acc[stance, 2] = 6.0 * np.sin(np.pi * s[stance])
    force = MASS * (acc + np.array([0.0, 0.0, G_M_S2]))
    tau = 2.0 * s - 1.0
    heel, toe = np.array([-0.06, -0.12]), np.array([0.18, -0.12])
    cop = np.zeros((n, 3))
    cop[:, :2] = heel + s[:, None] * (toe - heel)
    cop[:, 0] += -0.01 + 0.01 * tau
    cop[:, 1] += 0.02 * tau**2 - 0.005
    hdot = np.cross(cop - com_pos, force)
    rng = np.random.default_rng(5)
    hdot[:, :2] += rng.normal(0.0, 40.0, (n, 2))
    com = _com_table(t, com_pos, acc=acc, hdot=hdot)
    errors = {}
    for order in (2, None):
        settings = plain_grf(cop_method="angular_momentum", cop_offset_order=order,
                             cop_prior_sd_m=0.1, free_moment_limit_m=0.01)  # fmt: skip
        table, info = compute_grf(t, com, sole, MASS, "right", settings)
        got = table[["right_cop_x_m", "right_cop_y_m"]].to_numpy()
        inner = stance & (t > 0.12) & (t < 0.48)
        errors[order] = np.sqrt(np.mean(np.sum((got[inner] - cop[inner, :2]) ** 2, axis=1)))
    assert info["flight_hdot_noise_Nm"] == pytest.approx(40.0, rel=0.2)
    assert errors[2] < 0.01 and errors[2] < errors[None] / 2, errors


def test_a_contact_open_at_the_record_end_does_not_roll_to_the_toe():
    # Two flat-foot contacts of the right foot: one that ends with a take-off (0.1-0.3 s) and
    # one that lasts to the last sample (0.5-1.0 s, a landing that ends standing). The
    # heel-to-toe progression is kept where the take-off is seen; the open contact, whose
    # take-off the record does not hold, bears at mid-sole, not at the toe by the last
    # sample, whatever a video track's scatter does to its sole points' heights.
    from aclmoments.estimation.cop import OPEN_CONTACT_COP_FRACTION as HOLD
    from aclmoments.estimation.cop import cop_foot_point, hold_open_contacts

    t = np.arange(0.0, 1.0, DT)
    n = len(t)
    contact = ((t >= 0.1) & (t < 0.3)) | (t >= 0.5)
    sole = _feet(n, (0.0, 0.12), (0.0, -0.12), z_right=np.where(contact, 0.0, 0.2))["right"]
    ground = np.zeros(n)
    rolled = cop_foot_point(t, contact, sole["heel"], sole["toe"], ground, 0.0, 1.0)
    held = hold_open_contacts(rolled, contact, sole, ground)
    assert_allclose(held[contact & (t < 0.5)], rolled[contact & (t < 0.5)])
    mid = sole["heel"] + HOLD * (sole["toe"] - sole["heel"])
    assert_allclose(held[t >= 0.5, :2], mid[t >= 0.5, :2])
    assert_allclose(held[t >= 0.5, 2], 0.0)
    assert HOLD == 0.5 and rolled[-1, 0] > held[-1, 0] + 0.05  # the progression's toe
    # Scatter of 1 cm on the sole points' heights (a video track): the same hold.
    rng = np.random.default_rng(3)
    noisy = {p: v + np.column_stack([np.zeros((n, 2)), rng.normal(0, 0.01, n)])
             for p, v in sole.items()}  # fmt: skip
    assert_allclose(hold_open_contacts(rolled, contact, noisy, ground)[t >= 0.5, :2],
                    held[t >= 0.5, :2], atol=1e-12)  # fmt: skip
    # No contact open at the end: the progression as it is.
    closed = contact & (t < 0.9)
    assert hold_open_contacts(rolled, closed, sole, ground) is rolled


def test_a_landing_on_the_forefoot_bears_there_until_the_heel_comes_down():
    # A right-foot contact at 0.1-0.4 s that begins with the heel 5 cm up (the forefoot and
    # the toe on the ground) and lowers it linearly to flat by 0.14 s: the prior COP is under
    # the forefoot points while the heel is more than FOREFOOT_HANDOVER_M up, hands over to
    # mid-sole as the heel comes down, and rolls from mid-sole to the toe by the contact's
    # last sample (the heel never struck: no start at the heel). A heel strike (the forefoot
    # 5 cm up at contact), a flat contact with 5 mm scatter and a lift below the trigger are
    # left as they are; so is a forefoot landing's contact open at the record's end after
    # heel-down (held at mid-sole).
    from aclmoments.estimation.cop import (
        FOREFOOT_HANDOVER_M,
        FOREFOOT_POINTS,
        cop_foot_point,
        cop_forefoot_first,
        forefoot_landing_times,
        hold_open_contacts,
        progression_prior,
    )
    from aclmoments.estimation.cop import OPEN_CONTACT_COP_FRACTION as MID

    t = np.arange(0.0, 0.5, DT)
    n = len(t)
    contact = (t >= 0.1) & (t < 0.4)
    lift = np.where(contact, np.clip(0.05 * (0.14 - t) / 0.04, 0.0, 0.05), 0.0)
    sole = _feet(n, (0.0, 0.12), (0.0, -0.12))["right"]
    ground = np.zeros(n)

    def lifted(points, dz, base=sole):
        return {p: v + np.column_stack([np.zeros((n, 2)), dz if p in points else 0 * dz])
                for p, v in base.items()}  # fmt: skip

    def first(cop, feet, on=contact, lift_m=0.03):
        return cop_forefoot_first(cop, on, feet, ground, lift_m, t, 1.0)

    forefoot = lifted(("heel",), lift)
    rolled = cop_foot_point(t, contact, sole["heel"], sole["toe"], ground, 0.0, 1.0)
    got = first(rolled, forefoot)
    ball = np.mean([sole[p] for p in FOREFOOT_POINTS], axis=0)  # all three on the ground
    heel, toe = sole["heel"], sole["toe"]
    up = contact & (lift > FOREFOOT_HANDOVER_M)
    handing = contact & (lift > 0) & ~up
    down = contact & (lift <= 0)
    assert up[np.flatnonzero(contact)[0]] and 35 <= up.sum() <= 37  # 36 ms at 1 kHz
    assert 2 <= handing.sum() <= 5  # the last 5 mm of the heel's 5 cm over 40 ms
    assert_allclose(got[up], ball[up], atol=1e-12)
    k = np.flatnonzero(down)
    s = (t[k] - t[k[0]]) / (t[k[-1]] - t[k[0]])
    frac = (MID + (1.0 - MID) * s)[:, None]
    assert_allclose(got[k], heel[k] + frac * (toe[k] - heel[k]), atol=1e-12)
    mid = heel + MID * (toe - heel)
    p = (lift[handing] / FOREFOOT_HANDOVER_M)[:, None]
    assert_allclose(got[handing], p * ball[handing] + (1 - p) * mid[handing], atol=1e-12)
    assert_allclose(got[~contact], rolled[~contact])
    assert rolled[up, 0].max() < ball[up, 0].min() - 0.1  # the progression starts at the heel
    # The toe alone on the ground (the ball of the foot 2 cm up too): the COP is near the toe.
    toe_first = lifted(("forefoot_medial", "forefoot_lateral"), 0.02 * (lift > 0), forefoot)
    tip = first(rolled, toe_first)
    start = np.flatnonzero(contact)[:10]
    assert np.all(tip[start, 0] > ball[start, 0] + 0.02)
    # Heel strike, a flat foot with scatter, a lift below the trigger: the progression.
    rng = np.random.default_rng(4)
    scatter = {p: v + np.column_stack([np.zeros((n, 2)), rng.normal(0, 0.005, n)])
               for p, v in sole.items()}  # fmt: skip
    for other in (lifted(FOREFOOT_POINTS, lift), scatter, lifted(("heel",), 0.5 * lift)):
        assert_allclose(first(rolled, other), rolled)
    # A contact open at the record's end: on the forefoot, then the given mid-sole hold.
    open_end = t >= 0.1
    held = hold_open_contacts(rolled, open_end, forefoot, ground)
    got_open = first(held, forefoot, open_end)
    assert_allclose(got_open[up], ball[up], atol=1e-12)
    assert_allclose(got_open[open_end & (lift <= 0)], held[open_end & (lift <= 0)])
    # The prior chain: with the trigger 0 only the open-contact hold.
    assert_allclose(progression_prior(rolled, contact, forefoot, ground, 0.0, t, 1.0),
                    hold_open_contacts(rolled, contact, forefoot, ground))  # fmt: skip
    assert_allclose(progression_prior(rolled, contact, forefoot, ground, 0.03, t, 1.0), got)
    # The GRF metadata says which contacts were held on the forefoot, and till when.
    feet = {"right": forefoot, "left": lifted(FOREFOOT_POINTS, lift)}
    on = {"right": contact, "left": contact}
    times = forefoot_landing_times(t, on, feet, plain_grf(cop_method="angular_momentum"))
    assert list(times) == ["right"] and len(times["right"]) == 1
    assert times["right"][0] == pytest.approx([0.1, 0.14], abs=1.5 * DT)
    assert forefoot_landing_times(t, on, feet, plain_grf()) == {}  # foot_point: the paper's
    assert forefoot_landing_times(t, on, feet, plain_grf(forefoot_lift_m=0.0)) == {}


def test_the_free_moment_is_bounded_by_the_sole_and_flagged():
    n = 60
    t = np.arange(n) * DT
    sole = _feet(n, (0.0, 0.12), (0.4, -0.12), z_left=0.4)
    # One foot down under the COM, a large vertical rate of angular momentum (noise).
    com = _com_table(t, (0.46, -0.12, 0.95), hdot=(0.0, 0.0, 200.0))
    settings = plain_grf(cop_method="angular_momentum", free_moment_limit_m=0.01)
    table, info = compute_grf(t, com, sole, MASS, "right", settings)
    assert_allclose(np.abs(table["right_free_moment_Nm"]), 0.01 * BW, rtol=1e-9)
    assert table["free_moment_clipped"].all()
    assert info["free_moment_clipped_samples"] == n
    assert set(SOLE_POINTS) <= set(sole["right"])
