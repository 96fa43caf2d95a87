"""Known answers of the split of the total force over the sole points of both feet
(``grf.double_support: contact_points``) and of the stance of a foot that stays on the ground:
quiet standing on two feet, the statics of two supports recovered from a clean angular momentum,
a foot hovering beside a planted one, the COP inside the sole and the friction pyramid, and a
stick landing whose stance lasts to the end of the record."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from settings_presets import plain_grf
from test_grf_priors import _com_table, _feet

from aclmoments.estimation.contact_points import availability, split_over_sole_points
from aclmoments.estimation.grf import (
    G_M_S2,
    SOLE_POINTS,
    GrfSettings,
    compute_grf,
    takeoff_candidates,
)
from aclmoments.pipeline.settings import schema_defaults

MASS = 70.0
BW = MASS * G_M_S2
DT = 0.001


def _split(total, sole, com, hdot=None, noise=None, contact=None, n=None, mu=1.0, scale=0.01):
    n = len(total)
    contact = contact or {s: np.ones(n, bool) for s in ("left", "right")}
    floor = {s: np.zeros(n) for s in ("left", "right")}
    return split_over_sole_points(total, hdot, com, sole, contact, floor, BW, mu, scale, noise)


def test_quiet_standing_on_two_level_feet_shares_body_weight_equally():
    # Two feet side by side, level, the COM midway above them and no angular momentum: by
    # symmetry each foot takes half the body weight, COP at its own points' centroid.
    n = 3
    sole = _feet(n, (0.0, 0.12), (0.0, -0.12))
    total = np.tile([0.0, 0.0, BW], (n, 1))
    com = np.tile([0.06, 0.0, 1.0], (n, 1))
    out = _split(total, sole, com, hdot=np.zeros((n, 3)), noise=1.0)
    for s in ("left", "right"):
        assert_allclose(out["force"][s][:, 2], 0.5 * BW, rtol=1e-3)
        assert_allclose(out["force"][s][:, :2], 0.0, atol=1e-3 * BW)
    assert_allclose(out["residual_force_N"], 0.0, atol=1e-2)


def test_a_clean_angular_momentum_gives_the_statics_of_two_supports():
    # Feet 0.4 m apart along y, the COM 0.1 m from the left foot's line: with zero rate of
    # angular momentum the moment balance about the COM gives the lever rule of point feet
    # (left 3/4, right 1/4 of the weight), whatever the prior says, up to where inside each
    # foot's breadth (+-4 cm) the COPs lie (0.01 in share); the balance itself holds to
    # round-off on a clean pose (noise 0.1 N m).
    n = 2
    sole = _feet(n, (0.0, 0.2), (0.0, -0.2))
    pts_x = np.mean([sole["left"][p][0, 0] for p in SOLE_POINTS])
    com = np.tile([pts_x, 0.1, 1.0], (n, 1))
    total = np.tile([0.0, 0.0, BW], (n, 1))
    out = _split(total, sole, com, hdot=np.zeros((n, 3)), noise=0.1)
    assert_allclose(out["share"]["left"], 0.75, atol=0.01)
    assert_allclose(out["share"]["right"], 0.25, atol=0.01)
    # The moment about the COM of the feet's loads is the (zero) rate of angular momentum.
    moment = np.zeros((n, 3))
    for s in ("left", "right"):
        r = out["cop"][s] - com
        moment += np.cross(r, out["force"][s]) + out["free_moment"][s][:, None] * [0, 0, 1]
    assert_allclose(moment, 0.0, atol=1e-3)


def test_a_foot_hovering_beside_a_planted_one_takes_almost_nothing():
    # The other foot of a stick landing: 2 cm and 3 cm above the ground, detected "in contact"
    # by the 6 cm band. Without angular momentum information (no flight noise) the prior
    # decides: the prior SD falls as exp(-h / scale), the share as its square: below 3 % at
    # 2 cm and 0.5 % at 3 cm.
    n = 2
    for height, most in ((0.02, 0.03), (0.03, 0.005)):
        sole = _feet(n, (0.0, 0.15), (0.0, -0.15), z_left=height, z_right=0.0)
        total = np.tile([50.0, 0.0, 1.2 * BW], (n, 1))
        out = _split(total, sole, np.tile([0.05, 0.0, 1.0], (n, 1)))
        assert 0.0 < out["share"]["left"][0] < most
        assert_allclose(out["force"]["left"] + out["force"]["right"], total, atol=1e-2)


def test_the_cop_lies_in_the_sole_and_every_point_force_in_its_friction_pyramid():
    rng = np.random.default_rng(3)
    n = 40
    sole = _feet(n, (0.0, 0.15), (0.3, -0.1), z_left=rng.uniform(0, 0.02, n))
    total = np.column_stack(
        [rng.normal(0, 0.3 * BW, n), rng.normal(0, 0.2 * BW, n), rng.uniform(0.5, 3.0, n) * BW]
    )
    com = np.column_stack([rng.normal(0.15, 0.1, n), rng.normal(0, 0.1, n), np.ones(n)])
    hdot = rng.normal(0, 50.0, (n, 3))
    out = _split(total, sole, com, hdot=hdot, noise=20.0, mu=0.8)
    for s in ("left", "right"):
        xs = np.stack([sole[s][p][:, 0] for p in SOLE_POINTS])
        ys = np.stack([sole[s][p][:, 1] for p in SOLE_POINTS])
        loaded = out["force"][s][:, 2] > 1e-6 * BW
        cop = out["cop"][s][loaded]
        assert np.all(cop[:, 0] >= xs.min(axis=0)[loaded] - 1e-9)
        assert np.all(cop[:, 0] <= xs.max(axis=0)[loaded] + 1e-9)
        assert np.all(cop[:, 1] >= ys.min(axis=0)[loaded] - 1e-9)
        assert np.all(cop[:, 1] <= ys.max(axis=0)[loaded] + 1e-9)
        f = out["force"][s]
        assert np.all(f[:, 2] >= 0)
        # The sum of pyramid forces keeps |F_x| + |F_y| <= mu F_z.
        assert np.all(np.abs(f[:, 0]) + np.abs(f[:, 1]) <= 0.8 * f[:, 2] + 1e-6)
    carried = out["force"]["left"] + out["force"]["right"]
    within = np.abs(total[:, 0]) + np.abs(total[:, 1]) <= 0.8 * total[:, 2]
    assert_allclose(carried[within], total[within], atol=0.05)


def test_availability_is_relative_to_the_lowest_point_in_contact():
    h = np.array([[0.05, 0.0], [0.06, 0.01], [0.09, 0.5]])
    usable = np.array([[True, True], [True, True], [True, False]])
    a = availability(h, usable, 0.01)
    assert_allclose(a[:, 0], np.exp(-np.array([0.0, 1.0, 4.0])))
    assert_allclose(a[:, 1], [1.0, np.exp(-1.0), 0.0])


def _take_off_setup(n, other_down_from=None):
    """The right foot's sole points (``_feet``, flat on the ground), the settings
    (``takeoff_rise_s`` 0.1 s) and the other foot's contact (N,) bool, down from sample
    ``other_down_from`` on (never with None)."""
    sole = _feet(n, (0.0, 0.2), (0.0, -0.1))["right"]
    other = np.zeros(n, bool)
    if other_down_from is not None:
        other[other_down_from:] = True
    return sole, plain_grf(takeoff_rise_s=0.1), other


def test_a_stance_cannot_end_while_the_foot_stays_on_the_ground_and_the_other_is_down():
    sole, settings, other = _take_off_setup(400, 200)
    allowed = takeoff_candidates(sole, other, 0.0, DT, settings)
    # Nor within takeoff_rise_s (100 samples) before the other foot's touchdown: a stance is
    # never handed over to the other foot as it lands.
    assert allowed[:100].all() and not allowed[100:].any()
    # The foot rises from sample 350 on: only ends within takeoff_rise_s of that may end the
    # stance while the other foot is down.
    lifted = {p: v.copy() for p, v in sole.items()}
    for v in lifted.values():
        v[350:, 2] = 0.1
    allowed = takeoff_candidates(lifted, other, 0.0, DT, settings)
    assert allowed[:100].all() and not allowed[100:250].any() and allowed[250:-1].all()


def _with_height(sole, z):
    """The sole points of one foot (``_feet``) with their heights shifted by ``z`` (N,)."""
    return {p: np.column_stack([v[:, :2], v[:, 2] + z]) for p, v in sole.items()}


def test_a_planted_foot_whose_track_drifts_up_as_the_other_lands_keeps_its_stance():
    # The planted foot's track drifts up 9 cm over 0.3 s (a video track's planted foot: out
    # of the band about the trial's ground by 0.3 s) while the other foot is down from 0.2
    # s. Drifting 3 cm per 0.1 s it never rises a band's height (6 cm) above where it stood
    # over the 0.1 s before: no end while the other foot is down. The same foot lifting 10
    # cm in 0.1 s from 0.35 s leaves the ground: the ends up to 0.1 s before it has risen a
    # band's height above where it stood (at 0.365 s) may end the stance.
    n = 500
    sole, settings, other = _take_off_setup(n, 200)
    i = np.arange(n)
    drift = 0.09 * np.clip((i - 100) / 300, 0.0, 1.0)
    allowed = takeoff_candidates(_with_height(sole, drift), other, 0.0, DT, settings)
    assert allowed[:100].all() and not allowed[100:-1].any()
    lift = drift + np.where(i >= 350, np.minimum((i - 350) * 0.001, 0.1), 0.0)
    allowed = takeoff_candidates(_with_height(sole, lift), other, 0.0, DT, settings)
    assert not allowed[100:250].any() and allowed[270:350].all()


def test_a_foot_that_drops_out_of_detection_without_lifting_has_not_taken_off():
    # The foot's detected contact has a gap at 0.30-0.33 s (a video track's speed noise), the
    # other foot in the air. Its track scatters by 1 cm (SD 0.7 cm) while down and never
    # rises above that before it is detected down again: no end before the gap. At lab
    # scatter (1 mm) a 2 cm lift in the gap is a lift-off: ends before it may end the stance.
    # With no later contact (detected off to the end of the record) every end may (the
    # record can end before the foot clears anything).
    n = 500
    sole, settings, other = _take_off_setup(n)
    own = np.ones(n, bool)
    own[300:330] = False
    i = np.arange(n)
    scatter = 0.01 * (1.0 + np.sin(2 * np.pi * i / 37.0))
    allowed = takeoff_candidates(_with_height(sole, scatter), other, 0.0, DT, settings, own)
    assert not allowed[:299].any() and allowed[330:-1].all()
    lab = 0.001 * (1.0 + np.sin(2 * np.pi * i / 37.0))
    lab[300:330] += 0.02 * np.sin(np.pi * (i[300:330] - 300) / 30.0)
    allowed = takeoff_candidates(_with_height(sole, lab), other, 0.0, DT, settings, own)
    assert allowed[200:305].all()
    own[300:] = False
    allowed = takeoff_candidates(_with_height(sole, scatter), other, 0.0, DT, settings, own)
    assert allowed[:-1].all()


def _stick_landing(t, t0=0.1, tau=0.05, v0=-1.5):
    """A landing that ends standing: the COM falls onto the foot at ``v0`` and comes to rest
    as a critically damped mass, with the vertical force rising from zero at contact."""
    g = G_M_S2
    s = np.clip(t - t0, 0, None)
    a_coef = g * tau**2 - 2 * v0 * tau
    b_coef = a_coef / tau + v0
    e = np.exp(-s / tau)
    before = t < t0
    z = np.where(
        before,
        1.0 + v0 * (t - t0) - 0.5 * g * (t - t0) ** 2,
        1.0 - a_coef + (a_coef + b_coef * s) * e,
    )
    vz = np.where(before, v0 - g * (t - t0), (b_coef - (a_coef + b_coef * s) / tau) * e)
    az = np.where(before, -g, e * (a_coef / tau**2 - 2 * b_coef / tau + b_coef * s / tau**2))
    zeros = np.zeros_like(t)
    stack = lambda c: np.stack([zeros, zeros, c], axis=1)  # noqa: E731
    return stack(z), stack(vz), stack(az), MASS * (az + g)


@pytest.mark.parametrize("double_support", ["contact_points", "lever"])
def test_a_stick_landing_is_one_stance_to_the_end_of_the_record(double_support):
    # The injured (right) foot lands at 0.1 s and stays; the other foot comes down to hover
    # 2 cm above the ground from 0.25 s (inside the 6 cm contact band, and slow). The stance
    # lasts to the end of the record with either rule; the sole-point split also keeps the
    # load on the planted foot (the lever rule hands half of it to the hovering foot).
    t = np.arange(0.0, 0.9, DT)
    pos, vel, acc, fz = _stick_landing(t)
    n = len(t)
    z_left = np.where(t < 0.25, 0.3 - (t / 0.25) * 0.28, 0.02)
    z_right = np.where(t < 0.1, 1.5 * (0.1 - t), 0.0)
    sole = _feet(n, (0.0, 0.3), (0.0, -0.12), z_left=z_left, z_right=z_right)
    frames = slice(None, None, 5)
    rng = np.random.default_rng(7)
    raw = (t[frames], pos[frames] + rng.normal(0.0, 0.001, pos[frames].shape))
    settings = GrfSettings.from_config(
        {**schema_defaults()["grf"], "double_support": double_support}
    )
    table, info = compute_grf(
        t, _com_table(t, pos, vel, acc), sole, MASS, "right", settings, raw_com=raw
    )
    right = table["right_contact"].to_numpy()
    assert right[-1] and right[t >= 0.1].all()
    stance = t >= 0.1
    err = table["right_grf_z_N"].to_numpy() - fz
    rms_bw = np.sqrt(np.mean(err[stance] ** 2)) / BW
    if double_support == "contact_points":
        assert rms_bw < 0.12
        assert table["left_grf_z_N"].max() < 0.05 * BW
    else:
        assert table["left_grf_z_N"].max() > 0.3 * BW  # the failure the split removes


def _video_stick_landing(z_right, z_left, slide=None):
    """A stick landing as a video track gives it (right foot planted from 0.1 s): the
    differentiated COM dips to free fall for 90 ms (0.33-0.42 s), so the averaged Newton
    force ends the stance there, while the raw COM frames (the fit's data) follow the true,
    supported path. ``z_right``, ``z_left`` (N,): the feet's tracked heights; ``slide``
    (N,): the right foot's tracked forward drift. Returns t, the true vertical force, the
    grf table and its diagnostics."""
    t = np.arange(0.0, 0.9, DT)
    pos, vel, acc, fz = _stick_landing(t)
    acc_video = acc.copy()
    acc_video[(t >= 0.33) & (t < 0.42), 2] = -G_M_S2
    sole = _feet(len(t), (0.0, 0.3), (0.0, -0.12), z_left=z_left(t), z_right=z_right(t))
    if slide is not None:
        for point in sole["right"].values():
            point[:, 0] += slide(t)
    frames = slice(None, None, 5)
    rng = np.random.default_rng(7)
    raw = (t[frames], pos[frames] + rng.normal(0.0, 0.001, pos[frames].shape))
    settings = GrfSettings.from_config(schema_defaults()["grf"])
    table, info = compute_grf(
        t, _com_table(t, pos, vel, acc_video), sole, MASS, "right", settings, raw_com=raw
    )
    return t, fz, table, info


def _planted(t):
    return np.where(t < 0.1, 1.5 * (0.1 - t), 0.0)


def _lands_at_056(t):
    return np.where(t < 0.56, 0.3 * (0.56 - t) / 0.56, 0.0)


def test_a_stance_the_force_rule_ends_under_a_planted_foot_is_kept_by_the_fit():
    # The track lifts the planted foot 8 cm out of the contact band over 0.34-0.44 s; the
    # other foot stays in the air to 0.56 s. The foot is detected down again before the
    # other foot lands, so the take-off search decides: the COM is not ballistic after
    # 0.34 s, and the stance lasts to the end of the record with the force of the landing
    # (the force rule alone ends it at the dip and leaves a 70 ms flight under a planted
    # foot).
    def lifted(t):
        bump = (t >= 0.34) & (t < 0.44)
        return _planted(t) + np.where(bump, 0.08 * np.sin(np.pi * (t - 0.34) / 0.1) ** 2, 0.0)

    t, fz, table, info = _video_stick_landing(lifted, _lands_at_056)
    right = table["right_contact"].to_numpy()
    assert right[(t >= 0.1)].all(), info["contact_intervals_s"]
    assert info["contact_end_source"].startswith("end of the trial")
    single = (t >= 0.1) & (t < 0.56)
    err = table["right_grf_z_N"].to_numpy() - fz
    assert np.sqrt(np.mean(err[single] ** 2)) / BW < 0.15


def test_a_planted_foot_that_never_leaves_the_contact_band_keeps_its_stance():
    # Now the planted foot's track slides at up to 1.9 m/s (3 cm at 10 Hz, inside the
    # contact band all along) over 0.32-0.45 s, so the speed criterion loses it, and the
    # other foot's track touches the ground for 60 ms at 0.38-0.44 s, before the injured
    # foot is detected down again, while that foot is in the air to 0.56 s. The force rule
    # ends the stance at the dip; the foot never left the band before it was seen down
    # again, so the end is searched on the fit: one stance to the end of the record, and
    # the total force of the landing.
    def early_touch(t):
        return np.where((t >= 0.38) & (t < 0.44), 0.0, _lands_at_056(t))

    def slide(t):
        return np.where((t >= 0.32) & (t < 0.45), 0.03 * np.sin(2 * np.pi * 10.0 * (t - 0.32)), 0.0)

    t, fz, table, info = _video_stick_landing(_planted, early_touch, slide)
    right = table["right_contact"].to_numpy()
    assert right[(t >= 0.1)].all(), info["contact_intervals_s"]
    total = table["right_grf_z_N"].to_numpy() + table["left_grf_z_N"].to_numpy()
    stance = t >= 0.1
    assert np.sqrt(np.mean((total - fz)[stance] ** 2)) / BW < 0.15


def test_the_flight_noise_of_a_ballistic_com_is_the_pose_noise():
    # Two flight runs of a ballistic COM with white noise of 2 mm on every axis: the COM less
    # the fall under gravity is a line per run, and the residuals' RMS with the lines'
    # degrees of freedom taken off estimates the noise (to about 10 % with 200 frames).
    from aclmoments.estimation.consistent_fit import GRAVITY, flight_noise_m

    rng = np.random.default_rng(11)
    t = np.arange(0.0, 1.0, 0.005)
    loaded = (t > 0.4) & (t < 0.6)
    pos = np.array([0.0, 0.0, 1.0]) + np.outer(t, [3.0, 0.2, 1.0]) + 0.5 * np.outer(t**2, GRAVITY)
    pos = pos + rng.normal(0.0, 0.002, pos.shape)
    targets = pos - 0.5 * np.outer(t**2, GRAVITY)
    noise, frames = flight_noise_m(t, targets, loaded)
    assert frames == int((~loaded).sum()) - 4  # the margins next to the loaded run
    assert noise == pytest.approx(0.002, rel=0.1)
    assert flight_noise_m(t[:6], targets[:6], loaded[:6])[0] is None


def test_the_discrepancy_weight_leaves_the_residual_at_the_flight_noise():
    from test_grf_priors import impact_landing

    from aclmoments.estimation.consistent_fit import consistent_grf

    t = np.arange(0.0, 0.45, DT)
    pos, fz, on = impact_landing(t)
    frames = slice(None, None, 5)
    rng = np.random.default_rng(5)
    raw = pos[frames] + rng.normal(0.0, 0.001, pos[frames].shape)
    force, info = consistent_grf(
        t, pos, MASS, on, 0.005, "discrepancy", t[frames], raw, smoothing_fallback=None
    )
    assert info["consistent_smoothing_source"].startswith("discrepancy principle")
    assert info["consistent_flight_noise_m"] == pytest.approx(0.001, rel=0.25)
    assert info["consistent_fit_rms_at_weight_m"] <= info["consistent_flight_noise_m"]
    # With no flight, the fallback weight is taken and said so; without one it is an error.
    everywhere = np.ones(len(t), bool)
    _, info = consistent_grf(
        t, pos, MASS, everywhere, 0.005, "discrepancy", t[frames], raw, smoothing_fallback=1e-2
    )
    assert info["consistent_smoothing"] == 1e-2
    assert "fallback" in info["consistent_smoothing_source"]
    with pytest.raises(ValueError, match="no flight"):
        consistent_grf(t, pos, MASS, everywhere, 0.005, "discrepancy", t[frames], raw)


def test_a_configured_weight_is_scored_against_the_flight_noise():
    # The same landing with a configured weight: the diagnostics give the fit's residual over
    # the COM noise that flight measures. The lightest weight leaves the residual at the noise
    # (ratio about 0.9); heavier ones leave roughness the force does not follow (the ratio
    # rises with the weight). A COM error locked to the stance (a 6 mm wave over the contact,
    # as the rigid-segment COM of a skin-marker pose carries) is invisible to the score: the
    # flight noise is unchanged and a light weight fits the wave as force (ratio unchanged,
    # force error up). That is why the score is recorded and no default is chosen by it.
    from test_grf_priors import impact_landing

    from aclmoments.estimation.consistent_fit import consistent_grf

    t = np.arange(0.0, 0.45, DT)
    pos, fz, on = impact_landing(t)
    frames = slice(None, None, 5)
    raw = pos[frames] + np.random.default_rng(5).normal(0.0, 0.001, pos[frames].shape)
    loaded = np.flatnonzero(on[frames])
    phase = np.linspace(0.0, np.pi, len(loaded))
    locked = raw.copy()
    locked[loaded, 2] += 0.006 * np.sin(phase) * np.sin(3 * phase)

    def fit(weight, com):
        force, info = consistent_grf(t, pos, MASS, on, 0.005, weight, t[frames], com)
        return info, np.sqrt(np.mean((force[:, 2] - fz)[on] ** 2)) / BW

    ratios = []
    for weight in (1e-9, 1e-4, 1e-2):
        info, _ = fit(weight, raw)
        assert info["consistent_smoothing_source"] == "configured"
        assert info["consistent_flight_noise_m"] == pytest.approx(0.001, rel=0.25)
        noise = info["consistent_flight_noise_m"]
        assert info["consistent_fit_rms_to_flight_noise"] == pytest.approx(
            info["consistent_fit_rms_m"] / noise
        )
        ratios.append(info["consistent_fit_rms_to_flight_noise"])
    assert 0.6 < ratios[0] < 1.2
    assert ratios[0] < ratios[1] < ratios[2]
    (clean, clean_err), (wave, wave_err) = fit(1e-9, raw), fit(1e-9, locked)
    assert wave["consistent_flight_noise_m"] == pytest.approx(clean["consistent_flight_noise_m"])
    assert wave["consistent_fit_rms_to_flight_noise"] == pytest.approx(
        clean["consistent_fit_rms_to_flight_noise"], rel=0.05
    )
    assert wave_err > clean_err + 0.1
    # Without flight frames there is no noise to score against.
    _, none = consistent_grf(t, pos, MASS, np.ones(len(t), bool), 0.005, 1e-2, t[frames], raw)
    assert none["consistent_flight_noise_m"] is None
    assert none["consistent_fit_rms_to_flight_noise"] is None


def test_momentum_consistency_is_zero_for_a_force_and_com_that_obey_newton():
    from aclmoments.estimation.grf import momentum_consistency

    t = np.arange(0.0, 0.9, DT)
    pos, vel, acc, fz = _stick_landing(t)
    loaded = t >= 0.1
    (row,) = momentum_consistency(t, fz, vel[:, 2], MASS, loaded)
    assert row["difference_BW"] == pytest.approx(0.0, abs=1e-3)
    assert row["com_momentum_change_BW"] == pytest.approx(
        MASS * (vel[-1, 2] - vel[99, 2]) / (t[-1] - t[99]) / BW
    )
    # 10 % too much force is 0.1 BW of mean force too much over a contact that holds the
    # body up (mean force 1 BW).
    (row,) = momentum_consistency(t, 1.1 * fz, vel[:, 2], MASS, loaded)
    assert row["difference_BW"] == pytest.approx(0.1 * np.mean(fz[99:]) / BW, rel=0.02)


def test_the_ic_of_a_measured_force_is_the_plates_own_onset():
    # The filtered force crosses the contact threshold before the plate does (the zero-lag
    # filter spreads a landing's impact earlier): the plate's own first loaded sample is the
    # IC when it belongs to the filtered force's first stance; otherwise the filtered start.
    from aclmoments.pipeline.loads import plate_ic

    ic, source = plate_ic((0.397, 0.66), {"stance_start_s": 0.4033})
    assert ic == 0.4033 and "unfiltered" in source
    assert plate_ic((0.397, 0.66), {"stance_start_s": 0.2})[0] == 0.397  # an earlier contact
    assert plate_ic((0.397, 0.66), {"stance_start_s": None})[0] == 0.397
    assert plate_ic((0.397, 0.66), {})[0] == 0.397


def test_a_split_that_does_not_converge_falls_back_to_the_height_prior_and_says_so():
    from unittest import mock

    import aclmoments.estimation.contact_points as cp

    n = 2
    sole = _feet(n, (0.0, 0.15), (0.0, -0.15), z_left=0.01, z_right=0.0)
    total = np.tile([0.0, 0.0, BW], (n, 1))
    failing = mock.patch.object(cp, "nnls", side_effect=RuntimeError("too many iterations"))
    with failing:
        out = _split(total, sole, np.tile([0.0, 0.0, 1.0], (n, 1)))
    assert out["fallback"].all()
    # Four points per foot, the left ones 1 cm up: shares exp(-2) : 1 of the squared prior SD.
    assert_allclose(out["share"]["left"], np.exp(-2.0) / (1.0 + np.exp(-2.0)))
    assert_allclose(out["force"]["left"] + out["force"]["right"], total, atol=1e-9)
