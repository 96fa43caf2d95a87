"""Ground reaction force from whole-body kinematics: quiet standing, flight, the heading frame,
the angular-momentum centre of pressure, contact detection, the double-support split and a
flight phase of the real 16-segment model."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from settings_presets import plain_grf

from aclmoments import conventions as cv
from aclmoments.estimation.grf import compute_grf
from aclmoments.formats.pose import coordinate_columns
from aclmoments.physics import engines as en
from aclmoments.physics.bodymodel import anthropometry_table, build_mjcf, geometry_from_height
from aclmoments.physics.com import com_kinematics, state_arrays
from aclmoments.physics.sole import sole_trajectories

G = 9.81
MASS = 70.0
BW = MASS * G
DT = 0.005  # 200 Hz, a usual analysis rate
#: Every expected value below follows from the inputs by a few flops on numbers of order 1 to
#: 1e3; double-precision round-off is then ~1e-13 at most. 1e-9 (relative for forces, absolute
#: in m and N m for positions and moments) is far above that and far below any error a wrong
#: sign, axis, share or lever arm would cause (of order the quantities themselves).
EXACT = 1e-9
AM_SETTINGS = plain_grf(cop_method="angular_momentum")

#: Sole points in the foot frame (x forward, y left): heel behind the ankle, toe in front, the
#: forefoot points either side of the toe base. The medial point lies toward the midline: +y
#: for the right foot, -y for the left one.
FOOT_LOCAL = {
    "heel": (-0.05, 0.0),
    "toe": (0.20, 0.0),
    "forefoot_medial": (0.15, 0.045),
    "forefoot_lateral": (0.15, -0.045),
}


def times(n: int) -> np.ndarray:
    return np.arange(n) * DT


def foot_track(side: str, centre, n: int, yaw: float = 0.0) -> dict[str, np.ndarray]:
    """Sole points (N, 3) of a flat foot whose frame origin follows ``centre`` ((3,) or (N, 3))
    and points along ``yaw`` (rad about z)."""
    centre = np.broadcast_to(np.asarray(centre, float), (n, 3))
    c, s = np.cos(yaw), np.sin(yaw)
    out = {}
    for name, (x, y) in FOOT_LOCAL.items():
        y = y if side == "right" else -y
        out[name] = centre + np.array([c * x - s * y, s * x + c * y, 0.0])
    return out


def flat_foot(side: str, n: int, xy=(0.0, 0.0), yaw: float = 0.0, z: float = 0.0) -> dict:
    """A foot standing still, flat on the ground."""
    return foot_track(side, [xy[0], xy[1], z], n, yaw)


def swing_foot(side: str, t: np.ndarray, height: float = 0.5, speed: float = 4.0) -> dict:
    """A foot in swing: half a metre up and moving forward at 4 m/s (far beyond both contact
    thresholds, 0.06 m and 1 m/s)."""
    y = 0.1 if side == "left" else -0.1
    centre = np.stack([speed * t, np.full_like(t, y), np.full_like(t, height)], axis=1)
    return foot_track(side, centre, len(t))


def com_table(t, pos, vel=(0.0, 0.0, 0.0), acc=(0.0, 0.0, 0.0), hdot=(0.0, 0.0, 0.0)):
    """The columns of com.parquet that compute_grf reads (plus the angular momentum)."""
    n = len(t)
    arrays = {
        "_m": pos,
        "_m_s": vel,
        "_m_s2": acc,
    }
    data = {"time_s": np.asarray(t, float)}
    for suffix, values in arrays.items():
        values = np.broadcast_to(np.asarray(values, float), (n, 3))
        for k, a in enumerate("xyz"):
            data[f"com_{a}{suffix}"] = values[:, k].copy()
    hdot = np.broadcast_to(np.asarray(hdot, float), (n, 3))
    for k, a in enumerate("xyz"):
        data[f"angular_momentum_{a}_kg_m2_s"] = np.zeros(n)
        data[f"angular_momentum_rate_{a}_Nm"] = hdot[:, k].copy()
    return pd.DataFrame(data)


def world_polygon(side: str, xy, yaw: float = 0.0) -> np.ndarray:
    """The support polygon (heel, medial forefoot, toe, lateral forefoot) of a flat foot."""
    pts = flat_foot(side, 1, xy, yaw)
    return np.array([pts[p][0, :2] for p in ("heel", "forefoot_medial", "toe", "forefoot_lateral")])


def intervals_of(mask) -> list[tuple[int, int]]:
    """Runs of True as (first, last) sample indices, inclusive."""
    mask = np.asarray(mask, bool)
    padded = np.concatenate([[False], mask, [False]]).astype(int)
    edges = np.flatnonzero(np.diff(padded))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


# --------------------------------------------------------------------------------------------
# 1. Quiet standing
# --------------------------------------------------------------------------------------------


def test_quiet_standing_double_support_carries_body_weight():
    n = 60
    t = times(n)
    sole = {"left": flat_foot("left", n, (0.0, 0.12)), "right": flat_foot("right", n, (0.0, -0.12))}
    com = com_table(t, pos=(0.05, 0.0, 0.95))
    table, info = compute_grf(t, com, sole, MASS, "right", plain_grf())

    # Relative 1e-9: M (0 - g) is one product, each share an exact 0.5 (see EXACT).
    assert_allclose(table["grf_z_N"], BW, rtol=EXACT, atol=0)
    assert_allclose(table["newton_grf_z_N"], BW, rtol=EXACT, atol=0)
    for a in "xy":
        assert_allclose(table[f"grf_{a}_N"], 0.0, atol=EXACT * BW)
    assert table["double_support"].all()
    assert not table["flight"].any()
    assert table["left_contact"].all() and table["right_contact"].all()
    assert info["double_support_samples"] == n
    for a in "xyz":
        assert_allclose(
            table[f"left_grf_{a}_N"] + table[f"right_grf_{a}_N"],
            table[f"grf_{a}_N"],
            rtol=EXACT,
            atol=EXACT * BW,
        )
    # Both feet stood from the first sample, as if they touched down together: half each.
    assert_allclose(table["left_grf_z_N"], 0.5 * BW, rtol=EXACT)
    assert_allclose(table["right_grf_z_N"], 0.5 * BW, rtol=EXACT)
    assert_allclose(table["grf_vertical_N"], 0.5 * BW, rtol=EXACT)
    assert info["flight_samples"] == 0


def test_quiet_standing_single_support_cop_under_com():
    n = 60
    t = times(n)
    stance_xy = (0.3, -0.1)
    sole = {"left": swing_foot("left", t), "right": flat_foot("right", n, stance_xy)}
    com_pos = np.array([stance_xy[0] + 0.06, stance_xy[1] + 0.01, 0.95])  # over the midfoot
    com = com_table(t, pos=com_pos)
    table, info = compute_grf(t, com, sole, MASS, "right", AM_SETTINGS)

    assert table["right_contact"].all() and not table["left_contact"].any()
    assert not table["double_support"].any()
    assert_allclose(table["right_grf_z_N"], BW, rtol=EXACT)
    assert_allclose(table["left_grf_z_N"], 0.0, atol=0)
    # 1e-9 m and 1e-9 N m: the COP is G + (0, 0, ground - G_z) with a zero lever correction.
    assert_allclose(table["cop_x_m"], com_pos[0], atol=EXACT)
    assert_allclose(table["cop_y_m"], com_pos[1], atol=EXACT)
    assert_allclose(table["cop_z_m"], 0.0, atol=EXACT)
    assert_allclose(table["right_cop_x_m"], com_pos[0], atol=EXACT)
    assert_allclose(table["free_moment_Nm"], 0.0, atol=EXACT)
    assert not table["cop_bound_active"].any()
    assert not table["cop_fallback"].any()
    assert info["cop_method"] == "angular_momentum"


def test_foot_point_cop_runs_heel_to_toe_on_each_foot_s_own_ground():
    n = 60
    t = times(n)
    # The left foot stands 3 cm higher (within the 6 cm height threshold): its COP stays on
    # its own ground, not on the lowest sole point of the trial.
    sole = {
        "left": flat_foot("left", n, (0.1, 0.12), yaw=0.2, z=0.03),
        "right": flat_foot("right", n, (0.0, -0.12)),
    }
    settings = plain_grf(cop_start_fraction=0.2, cop_end_fraction=0.8)
    table, info = compute_grf(t, com_table(t, (0.05, 0.0, 0.95)), sole, MASS, "left", settings)
    assert info["ground_height_m"] == pytest.approx(0.0, abs=1e-12)
    frac = 0.2 + 0.6 * (t - t[0]) / (t[-1] - t[0])
    for s, z in (("left", 0.03), ("right", 0.0)):
        heel, toe = sole[s]["heel"], sole[s]["toe"]
        expected = heel + frac[:, None] * (toe - heel)
        cop = table[[f"{s}_cop_{a}_m" for a in "xyz"]].to_numpy()
        # 1e-9 m (see EXACT): one linear interpolation.
        assert_allclose(cop[:, :2], expected[:, :2], atol=EXACT)
        assert_allclose(cop[:, 2], z, atol=EXACT)
        assert_allclose(table[f"{s}_free_moment_Nm"], 0.0, atol=0)
    assert_allclose(table["cop_z_m"], 0.03, atol=EXACT)


# --------------------------------------------------------------------------------------------
# 2. Ballistic flight
# --------------------------------------------------------------------------------------------


def test_ballistic_parabola_is_flight_with_zero_force():
    n = 80
    t = times(n)
    v0 = np.array([3.0, 0.4, 1.5])
    p0 = np.array([0.0, 0.0, 1.0])
    pos = p0 + v0 * t[:, None] + 0.5 * np.array([0.0, 0.0, -G]) * t[:, None] ** 2
    vel = v0 + np.array([0.0, 0.0, -G]) * t[:, None]
    acc = np.tile([0.0, 0.0, -G], (n, 1))
    # The feet travel with the COM, 0.9 m below it: never slower than 3 m/s.
    sole = {
        s: foot_track(s, pos + np.array([0.0, 0.1 if s == "left" else -0.1, -0.9]), n)
        for s in ("left", "right")
    }
    table, info = compute_grf(t, com_table(t, pos, vel, acc), sole, MASS, "left", plain_grf())

    assert table["flight"].all()
    assert not table["left_contact"].any() and not table["right_contact"].any()
    assert not table["double_support"].any()
    force_cols = [f"{s}grf_{a}_N" for s in ("", "left_", "right_") for a in "xyz"]
    force_cols += ["grf_vertical_N", "grf_ap_N", "grf_ml_N", "free_moment_Nm"]
    for col in force_cols:
        assert_allclose(table[col], 0.0, atol=0, err_msg=col)
    # a = g exactly: M (a - g) is zero up to round-off of g - g (exactly zero here); 1e-9.
    assert_allclose(table["newton_grf_z_N"], 0.0, atol=EXACT)
    assert info["flight_samples"] == n
    for a in "xyz":
        assert abs(info[f"flight_mean_error_{a}_m_s2"]) < EXACT
    assert info["flight_rms_error_m_s2"] < EXACT
    assert info["flight_rms_force_N"] < EXACT * BW
    assert info["flight_core_samples"] > 0
    assert info["flight_core_mean_com_acc_z_m_s2"] == pytest.approx(-G, abs=EXACT)
    assert info["flight_mean_com_acc_z_m_s2"] == pytest.approx(-G, abs=EXACT)
    assert info["ic_time_s"] is None
    assert "time_from_ic_s" not in table


# --------------------------------------------------------------------------------------------
# 3. and 4. Heading frame
# --------------------------------------------------------------------------------------------


def stance_case(direction: float, acc_along: float, acc_left: float, injured: str, n: int = 50):
    """The injured foot flat on the ground, the other one in swing; the COM travels along the
    horizontal ``direction`` (rad from +x) with an acceleration ``acc_along`` along it and
    ``acc_left`` toward the body's left, a_z = 0."""
    t = times(n)
    u = np.array([np.cos(direction), np.sin(direction), 0.0])
    left = np.cross([0.0, 0.0, 1.0], u)
    acc = acc_along * u + acc_left * left
    v0 = 4.0 * u
    vel = v0 + acc * t[:, None]
    pos = np.array([0.0, 0.0, 0.95]) + v0 * t[:, None] + 0.5 * acc * t[:, None] ** 2
    other = "left" if injured == "right" else "right"
    sole = {injured: flat_foot(injured, n, (0.1, 0.0), yaw=direction), other: swing_foot(other, t)}
    return t, com_table(t, pos, vel, acc), sole, u, left


def test_constant_deceleration_gives_posterior_force():
    d = 6.5
    t, com, sole, _, _ = stance_case(0.0, -d, 0.0, "right")
    table, info = compute_grf(t, com, sole, MASS, "right", plain_grf())

    assert table["right_contact"].all() and not table["left_contact"].any()
    assert_allclose(info["heading_anterior"], [1.0, 0.0, 0.0], atol=EXACT)
    assert info["heading_source"] == "COM velocity at IC"
    # Relative 1e-9 (see EXACT): M d, M g and d / g are single products and quotients.
    assert_allclose(table["grf_ap_N"], -MASS * d, rtol=EXACT)
    assert_allclose(table["grf_vertical_N"], MASS * G, rtol=EXACT)
    assert_allclose(table["grf_ml_N"], 0.0, atol=EXACT * BW)
    assert_allclose(table["grf_ap_BW"], -d / G, rtol=EXACT)
    assert_allclose(table["grf_vertical_BW"], 1.0, rtol=EXACT)
    assert_allclose(table["grf_x_N"], -MASS * d, rtol=EXACT)


@pytest.mark.parametrize("direction_deg", [0.0, 90.0, 135.0, -60.0])
@pytest.mark.parametrize("injured", ["right", "left"])
def test_medial_lateral_signs_follow_the_injured_side_and_the_heading(direction_deg, injured):
    c, d = 2.5, 3.0
    direction = np.radians(direction_deg)
    t, com, sole, u, left = stance_case(direction, -d, c, injured)
    table, info = compute_grf(t, com, sole, MASS, injured, plain_grf())

    assert table[f"{injured}_contact"].all()
    # 1e-9: unit vectors from cos and sin, forces from one product each (see EXACT).
    assert_allclose(info["heading_anterior"], u, atol=EXACT)
    medial = left if injured == "right" else -left
    assert_allclose(info["heading_medial"], medial, atol=EXACT)
    # Acceleration toward the left: medial (+) for a right injured leg, lateral (-) for a left.
    expected_ml = MASS * c if injured == "right" else -MASS * c
    assert_allclose(table["grf_ml_N"], expected_ml, rtol=EXACT)
    assert_allclose(table["grf_ap_N"], -MASS * d, rtol=EXACT)
    assert_allclose(table["grf_vertical_N"], BW, rtol=EXACT)
    assert_allclose(table["grf_ml_BW"], expected_ml / BW, rtol=EXACT)


def test_travel_along_y_makes_y_anterior():
    t, com, sole, _, _ = stance_case(np.pi / 2, 0.0, 0.0, "right")
    com["com_y_m_s2"] = 1.7  # forward acceleration along +y
    com["com_x_m_s2"] = -0.8  # toward the left of a runner heading +y
    table, info = compute_grf(t, com, sole, MASS, "right", plain_grf())
    assert_allclose(info["heading_anterior"], [0.0, 1.0, 0.0], atol=EXACT)
    assert_allclose(info["heading_medial"], [-1.0, 0.0, 0.0], atol=EXACT)
    assert_allclose(table["grf_ap_N"], MASS * 1.7, rtol=EXACT)
    assert_allclose(table["grf_ml_N"], MASS * 0.8, rtol=EXACT)


def test_heading_is_the_velocity_at_ic_not_the_mean():
    n = 80
    t = times(n)
    k_ic = 30
    # The injured (left) foot comes down at 3 m/s and stands from sample k_ic on.
    z = 3.0 * np.maximum(0.0, t[k_ic] - t)
    sole = {
        "left": foot_track("left", np.stack([np.zeros(n), np.zeros(n), z], axis=1), n),
        "right": swing_foot("right", t),
    }
    vel = np.zeros((n, 3))
    vel[:, 0] = 3.0
    vel[:, 1] = np.where(np.arange(n) < k_ic + 2, 0.0, 6.0)  # turns left after IC
    com = com_table(t, pos=(0.0, 0.0, 0.95), vel=vel)
    table, info = compute_grf(t, com, sole, MASS, "left", plain_grf())
    k0 = intervals_of(table["left_contact"])[0][0]
    assert abs(k0 - k_ic) <= 1
    assert_allclose(info["heading_anterior"], [1.0, 0.0, 0.0], atol=EXACT)

    # Without IC (the injured foot never touches) the mean horizontal velocity decides.
    table, info = compute_grf(t, com, sole, MASS, "right", plain_grf())
    assert info["ic_time_s"] is None
    mean = vel[:, :2].mean(axis=0)
    assert_allclose(info["heading_anterior"][:2], mean / np.linalg.norm(mean), atol=EXACT)
    assert info["heading_source"].startswith("mean COM velocity")


# --------------------------------------------------------------------------------------------
# 5. Angular-momentum centre of pressure
# --------------------------------------------------------------------------------------------


def angular_momentum_case(cop_xy: np.ndarray, free_moment: np.ndarray, xy, yaw: float):
    """Right foot flat at ``xy``/``yaw``, left in swing; COM acceleration, position and dH/dt
    chosen so that the single foot's load is (F, p, T) with F = M (a - g)."""
    n = len(cop_xy)
    t = times(n)
    phase = t / t[-1]
    acc = np.stack([1.2 - 2.0 * phase, -0.7 + 0.5 * phase, 2.0 + 3.0 * np.sin(3 * phase)], axis=1)
    com_pos = np.stack(
        [xy[0] + 0.3 * phase - 0.1, xy[1] + 0.05 * np.cos(2 * phase), 0.9 + 0.1 * phase], axis=1
    )
    force = MASS * (acc - np.array([0.0, 0.0, -G]))
    cop = np.column_stack([cop_xy, np.zeros(n)])
    hdot = np.cross(cop - com_pos, force)
    hdot[:, 2] += free_moment
    sole = {"left": swing_foot("left", t), "right": flat_foot("right", n, xy, yaw)}
    com = com_table(t, com_pos, vel=(2.0, 0.0, 0.0), acc=acc, hdot=hdot)
    return t, com, sole, force, com_pos


def test_angular_momentum_cop_recovers_a_known_cop_and_free_moment():
    n = 40
    xy, yaw = (0.4, -0.15), 0.3
    poly = world_polygon("right", xy, yaw)
    s = np.linspace(0.0, 1.0, n)
    # From near the heel to near the toe, wandering medio-laterally: inside the quadrilateral
    # (a convex combination of its corners with every weight positive).
    weights = np.stack(
        [0.7 - 0.6 * s, 0.1 + 0.1 * np.sin(5 * s), 0.1 + 0.6 * s, 0.1 + 0.1 * np.cos(4 * s)],
        axis=1,
    )
    weights /= weights.sum(axis=1, keepdims=True)
    cop_xy = weights @ poly
    free_moment = 3.5 * np.sin(4 * s) - 1.0
    t, com, sole, force, _ = angular_momentum_case(cop_xy, free_moment, xy, yaw)
    table, _ = compute_grf(t, com, sole, MASS, "right", AM_SETTINGS)

    assert table["right_contact"].all() and not table["left_contact"].any()
    # 1e-9 m and 1e-9 N m (see EXACT): three cross products and a division by F_z ~ 1e3 N.
    assert_allclose(table["cop_x_m"], cop_xy[:, 0], atol=EXACT)
    assert_allclose(table["cop_y_m"], cop_xy[:, 1], atol=EXACT)
    assert_allclose(table["cop_z_m"], 0.0, atol=EXACT)
    assert_allclose(table["free_moment_Nm"], free_moment, atol=EXACT)
    assert_allclose(table[["right_grf_x_N", "right_grf_y_N", "right_grf_z_N"]], force, rtol=EXACT)
    assert not table["cop_bound_active"].any()
    assert not table["cop_fallback"].any()


def test_angular_momentum_cop_outside_the_foot_moves_to_the_nearest_boundary_point():
    n = 40
    xy, yaw = (0.4, -0.15), 0.3
    poly = world_polygon("right", xy, yaw)  # heel, medial forefoot, toe, lateral forefoot
    heel, medial, toe = poly[0], poly[1], poly[2]
    # First half: 4 cm straight ahead of the toe along the foot axis. The foot is symmetric
    # about its axis, so the axis lies inside the toe's normal cone: the toe is the nearest.
    axis = (toe - heel) / np.linalg.norm(toe - heel)
    ahead = toe + 0.04 * axis
    # Second half: 3 cm out of the middle of the heel-medial edge along its outward normal:
    # the nearest point is the middle of that edge.
    edge = medial - heel
    normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
    centroid = poly.mean(axis=0)
    midpoint = 0.5 * (heel + medial)
    if np.dot(normal, midpoint - centroid) < 0:
        normal = -normal
    beside = midpoint + 0.03 * normal
    half = n // 2
    cop_xy = np.vstack([np.tile(ahead, (half, 1)), np.tile(beside, (n - half, 1))])
    expected = np.vstack([np.tile(toe, (half, 1)), np.tile(midpoint, (n - half, 1))])
    free_moment = np.full(n, 1.5)
    t, com, sole, force, com_pos = angular_momentum_case(cop_xy, free_moment, xy, yaw)
    table, info = compute_grf(t, com, sole, MASS, "right", AM_SETTINGS)

    assert table["cop_bound_active"].all()
    assert info["cop_bound_active_samples"] == n
    # 1e-9 m: the projection onto an edge is a few flops (see EXACT).
    assert_allclose(table[["cop_x_m", "cop_y_m"]], expected, atol=EXACT)
    assert_allclose(table["cop_z_m"], 0.0, atol=EXACT)
    # The free moment is recomputed with the moved COP: dH_z = ((p' - G) x F)_z + T'.
    moved = np.column_stack([expected, np.zeros(n)])
    hdot_z = com["angular_momentum_rate_z_Nm"].to_numpy()
    expected_free = hdot_z - np.cross(moved - com_pos, force)[:, 2]
    assert_allclose(table["free_moment_Nm"], expected_free, atol=1e-8)  # ~1e3 N x 1 m terms


def test_angular_momentum_falls_back_to_foot_point_under_low_vertical_force():
    n = 40
    t = times(n)
    sole = {"left": swing_foot("left", t), "right": flat_foot("right", n, (0.0, 0.0))}
    acc = (0.0, 0.0, -0.95 * G)  # F_z = 0.05 BW, below min_vertical_force_bw = 0.1
    com = com_table(t, pos=(0.05, 0.0, 0.9), acc=acc, hdot=(5.0, -3.0, 2.0))
    table, info = compute_grf(t, com, sole, MASS, "right", AM_SETTINGS)
    assert table["cop_fallback"].all()
    assert info["cop_fallback_samples"] == n
    assert not table["cop_bound_active"].any()
    # The foot point; the contact lasts to the record's end (no take-off to roll toward), so
    # the foot point is held at mid-sole, halfway from heel to toe. No free moment.
    mid = 0.5 * (np.array(FOOT_LOCAL["heel"]) + np.array(FOOT_LOCAL["toe"]))
    assert_allclose(table["cop_x_m"], mid[0], atol=EXACT)
    assert_allclose(table["cop_y_m"], mid[1], atol=EXACT)
    assert_allclose(table["free_moment_Nm"], 0.0, atol=0)


def test_unknown_cop_method_is_rejected():
    n = 10
    t = times(n)
    sole = {s: flat_foot(s, n) for s in ("left", "right")}
    with pytest.raises(ValueError, match="COP method"):
        compute_grf(t, com_table(t, (0, 0, 1)), sole, MASS, "left", plain_grf(cop_method="x"))


# --------------------------------------------------------------------------------------------
# 6. Contact detection
# --------------------------------------------------------------------------------------------

T_DOWN, T_UP, N_STEP = 0.15, 0.35, 101  # 0.5 s at 200 Hz


def step_foot(side: str, t: np.ndarray, t_down: float, t_up: float, speed: float = 2.0):
    """A foot coming down at ``speed``, standing still from t_down to t_up, lifting off."""
    z = speed * (np.maximum(0.0, t_down - t) + np.maximum(0.0, t - t_up))
    centre = np.stack([np.full_like(t, 0.2), np.full_like(t, -0.1), z], axis=1)
    return foot_track(side, centre, len(t))


def contact_runs(table: pd.DataFrame, side: str) -> list[tuple[float, float]]:
    t = table["time_s"].to_numpy()
    return [(t[a], t[b]) for a, b in intervals_of(table[f"{side}_contact"])]


def step_com(t):
    return com_table(t, pos=(0.2, 0.0, 0.95), vel=(1.0, 0.0, 0.0))


def test_one_step_gives_one_contact_interval():
    t = times(N_STEP)
    sole = {"right": step_foot("right", t, T_DOWN, T_UP), "left": swing_foot("left", t)}
    table, info = compute_grf(t, step_com(t), sole, MASS, "right", plain_grf())
    runs = contact_runs(table, "right")
    assert len(runs) == 1
    # Within one sample: at the touch-down sample the central difference gives half the
    # approach speed (1 m/s), right at the threshold. The COM here is at rest (the force stays
    # one body weight), so the stance ends only where the foot has clearly risen: 0.15 m at
    # 2 m/s after lift-off.
    assert runs[0][0] == pytest.approx(T_DOWN, abs=DT + 1e-12)
    assert runs[0][1] == pytest.approx(T_UP + 0.15 / 2.0, abs=DT + 1e-12)
    assert info["contact_intervals_s"]["right"] == [list(runs[0])]
    assert info["contact_intervals_s"]["left"] == []
    assert info["ic_source"] == "detected"
    assert info["ic_time_s"] == pytest.approx(runs[0][0])
    assert info["ground_height_m"] == pytest.approx(0.0, abs=1e-12)
    assert info["ground_height_source"] == "5th percentile of the lowest sole point"
    k0 = int(np.argmax(table["right_contact"].to_numpy()))
    assert table["time_from_ic_s"].iloc[k0] == pytest.approx(0.0, abs=1e-12)
    # Out of contact, no force; in contact the whole force.
    inside = table["right_contact"].to_numpy()
    assert_allclose(table["right_grf_z_N"][~inside], 0.0, atol=0)
    assert_allclose(table["right_grf_z_N"][inside], BW, rtol=EXACT)
    assert (table["flight"].to_numpy() == ~inside).all()


def test_contact_shorter_than_min_contact_is_dropped():
    t = times(N_STEP)
    # Standing still for 0.01 s only (at most 3 samples = 0.015 s < min_contact_s = 0.03 s).
    sole = {"right": step_foot("right", t, 0.2, 0.21), "left": swing_foot("left", t)}
    table, info = compute_grf(t, step_com(t), sole, MASS, "right", plain_grf())
    assert not table["right_contact"].any()
    assert table["flight"].all()
    assert info["ic_time_s"] is None

    # The same touch with a lower min_contact_s is kept: the drop is the duration rule.
    settings = plain_grf(min_contact_s=0.004)
    table, _ = compute_grf(t, step_com(t), sole, MASS, "right", settings)
    assert table["right_contact"].any()


def sliding_foot(t: np.ndarray, t_start: float, t_stop: float) -> dict:
    """A foot flat on the ground that slides forward at 3 m/s from t_start to t_stop."""
    x = 3.0 * (np.clip(t, t_start, t_stop) - t_start)
    centre = np.stack([x, np.full_like(t, -0.1), np.zeros_like(t)], axis=1)
    return foot_track("right", centre, len(t))


def test_gap_shorter_than_min_gap_is_filled():
    t = times(N_STEP)
    # Sliding for 2 samples: 3 samples faster than 1 m/s (0.015 s < min_gap_s = 0.02 s).
    sole = {"right": sliding_foot(t, 0.2, 0.21), "left": swing_foot("left", t)}
    raw_slow = np.linalg.norm(np.gradient(sole["right"]["heel"], DT, axis=0), axis=1) < 1.0
    assert len(intervals_of(raw_slow)) == 2  # the slide does interrupt the raw detection
    table, _ = compute_grf(t, step_com(t), sole, MASS, "right", plain_grf())
    assert table["right_contact"].all()

    # A slide of 0.1 s interrupts the speed criterion, but once IC is known the stance is one
    # interval that ends on force or height only (the COM force stays one body weight here).
    sole = {"right": sliding_foot(t, 0.2, 0.3), "left": swing_foot("left", t)}
    table, _ = compute_grf(t, step_com(t), sole, MASS, "right", plain_grf())
    runs = contact_runs(table, "right")
    assert len(runs) == 1


@pytest.mark.parametrize("ic", [0.2, 0.1])  # inside the detected contact, and before it
def test_given_ic_overrides_the_detected_start(ic):
    t = times(N_STEP)
    sole = {"right": step_foot("right", t, T_DOWN, T_UP), "left": swing_foot("left", t)}
    _, detected = compute_grf(t, step_com(t), sole, MASS, "right", plain_grf())
    detected_end = detected["contact_intervals_s"]["right"][0][1]
    table, info = compute_grf(t, step_com(t), sole, MASS, "right", plain_grf(), ic_time_s=ic)
    runs = contact_runs(table, "right")
    assert len(runs) == 1
    assert runs[0][0] == pytest.approx(ic, abs=1e-12)
    assert runs[0][1] == pytest.approx(detected_end, abs=1e-12)
    assert info["ic_time_s"] == ic
    assert info["ic_source"] == "cases sheet"
    assert info["contact_end_source"].startswith("detected")
    k_ic = int(round(ic / DT))
    assert info["ic_index"] == k_ic
    assert table["time_from_ic_s"].iloc[k_ic] == pytest.approx(0.0, abs=1e-12)
    assert_allclose(table["time_from_ic_s"], t - ic, atol=1e-12)


def test_given_contact_end_ends_the_injured_contact():
    # "a given initial contact (IC) time starts its first contact and a given end time ends
    # it": with both inside a longer detected contact, the contact is exactly [IC, end].
    t = times(N_STEP)
    sole = {"right": step_foot("right", t, T_DOWN, T_UP), "left": swing_foot("left", t)}
    table, info = compute_grf(
        t, step_com(t), sole, MASS, "right", plain_grf(), ic_time_s=0.2, contact_end_s=0.3
    )
    assert info["contact_end_source"] == "cases sheet"
    runs = contact_runs(table, "right")
    assert runs == [(pytest.approx(0.2, abs=1e-12), pytest.approx(0.3, abs=1e-12))], runs


# --------------------------------------------------------------------------------------------
# 7. Double support
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("trailing", ["left", "right"])
def test_double_support_transfers_the_load_linearly(trailing):
    n = 100
    t = times(n)
    leading = "right" if trailing == "left" else "left"
    t_land, t_off = 0.1, 0.3
    # The trailing foot stands from the start and lifts off at t_off (3 m/s up); the leading
    # one comes down at 3 m/s and stands from t_land on.
    z_trail = 3.0 * np.maximum(0.0, t - t_off)
    z_lead = 3.0 * np.maximum(0.0, t_land - t)
    centre_trail = np.column_stack([np.zeros(n), np.full(n, 0.1), z_trail])
    centre_lead = np.column_stack([np.full(n, 0.6), np.full(n, -0.1), z_lead])
    sole = {
        trailing: foot_track(trailing, centre_trail, n),
        leading: foot_track(leading, centre_lead, n),
    }
    com = com_table(t, pos=(0.3, 0.0, 0.95), vel=(1.5, 0.0, 0.0))
    table, info = compute_grf(t, com, sole, MASS, leading, plain_grf())

    both = table["left_contact"].to_numpy() & table["right_contact"].to_numpy()
    assert (table["double_support"].to_numpy() == both).all()
    runs = intervals_of(both)
    assert len(runs) == 1
    a, b = runs[0]
    assert t[a] == pytest.approx(t_land, abs=DT + 1e-12)
    assert t[b] == pytest.approx(t_off, abs=DT + 1e-12)
    total = table["grf_z_N"].to_numpy()
    assert_allclose(total, BW, rtol=EXACT)
    lead = table[f"{leading}_grf_z_N"].to_numpy()[a : b + 1] / BW
    trail = table[f"{trailing}_grf_z_N"].to_numpy()[a : b + 1] / BW
    # Shares of Mg (one product each, see EXACT).
    assert_allclose(lead + trail, 1.0, rtol=EXACT)
    assert np.all(np.diff(lead) > 0)
    assert lead[0] < 0.1 and lead[-1] > 0.9
    assert_allclose(np.diff(lead), np.diff(lead).mean(), atol=EXACT)  # linear in time
    # Single support on each side carries the whole force.
    before, after = slice(0, a), slice(b + 1, n)
    assert table[f"{trailing}_contact"].to_numpy()[before].all()
    assert_allclose(table[f"{trailing}_grf_z_N"].to_numpy()[before], BW, rtol=EXACT)
    assert_allclose(table[f"{leading}_grf_z_N"].to_numpy()[after], BW, rtol=EXACT)
    # The reported (injured = leading) foot's vertical force is its share.
    assert_allclose(table["grf_vertical_N"].to_numpy()[a : b + 1], lead * BW, rtol=EXACT)
    assert info["double_support_samples"] == b - a + 1


# --------------------------------------------------------------------------------------------
# 8. The real model in flight
# --------------------------------------------------------------------------------------------


def test_real_model_in_flight_has_zero_grf(tmp_path):
    geometry = geometry_from_height(1.75, "male")
    xml = build_mjcf(anthropometry_table(70.0, 1.75, "male", geometry), geometry, model_name="t")
    path = tmp_path / "model.xml"
    path.write_text(xml)
    mj, pm = en.load_mujoco(path), en.load_pinocchio(path)
    cmap = en.coordinate_map(mj, pm)

    n = 81
    t = times(n)
    cols = coordinate_columns()
    q = np.zeros((n, len(cols)))
    v = np.zeros_like(q)
    a = np.zeros_like(q)
    ix, iz = cv.COORDINATES.index("pelvis_x"), cv.COORDINATES.index("pelvis_z")
    vx, z0, vz = 3.0, 1.3, 1.5
    q[:, ix], v[:, ix] = vx * t, vx
    q[:, iz], v[:, iz], a[:, iz] = z0 + vz * t - 0.5 * G * t**2, vz - G * t, -G
    columns = {"time_s": t}
    for k, c in enumerate(cols):
        columns.update({c: q[:, k], f"{c}_s": v[:, k], f"{c}_s2": a[:, k]})
    kin = pd.DataFrame(columns)

    com = com_kinematics(pm, cmap, en.pinocchio_body_joints(mj, pm), t, *state_arrays(kin))
    sole, _, mass = sole_trajectories(mj, cmap, state_arrays(kin)[0])
    assert mass == pytest.approx(70.0, rel=1e-9)
    table, info = compute_grf(t, com, sole, mass, "right", plain_grf())

    assert table["flight"].all()
    for s in ("left", "right"):
        assert not table[f"{s}_contact"].any()
        assert_allclose(table[[f"{s}_grf_{ax}_N" for ax in "xyz"]], 0.0, atol=0)
    # 1e-8 m/s^2: the COM acceleration goes through the model's Jacobians (about a hundred
    # flops on values of order 1 to 10), so it equals -g up to round-off ~1e-14.
    assert info["flight_samples"] == n
    assert info["flight_rms_error_m_s2"] < 1e-8
    for ax in "xyz":
        assert abs(info[f"flight_mean_error_{ax}_m_s2"]) < 1e-8
    assert info["flight_core_mean_com_acc_z_m_s2"] == pytest.approx(-G, abs=1e-8)
    assert_allclose(table["newton_grf_z_N"], 0.0, atol=1e-8 * mass)


@pytest.mark.parametrize("seed", range(6))
def test_the_bounded_fit_is_the_bounded_least_squares_answer(seed):
    """The bounded solve of the consistent fit against SciPy's BVLS on penalised problems
    shaped like it (two free unknowns, then bounded ones): where the unconstrained minimum is
    feasible (it is returned from the normal equations) and where the target pushes many
    unknowns below their bound (BVLS), and for a penalty too small for the normal
    equations."""
    from scipy.optimize import lsq_linear

    from aclmoments.estimation.grf import _penalised_solve

    rng = np.random.default_rng(seed)
    n_rows, n = 40, 30
    design = rng.normal(size=(n_rows, n))
    d2 = np.diff(np.eye(n), 2, axis=0)
    lower = np.full(n, 0.0)
    lower[:2] = -np.inf
    feasible = design @ np.concatenate([[0.3, -0.2], rng.uniform(1.0, 2.0, n - 2)])
    pushed = design @ rng.normal(size=n)  # many unknowns < 0
    for target, lam in ((feasible, 0.1), (pushed, 0.1), (feasible, 1e-9)):
        a_mat = np.vstack([design, np.sqrt(lam) * d2])
        rhs = np.concatenate([target, np.zeros(len(d2))])
        expected = lsq_linear(a_mat, rhs, bounds=(lower, np.inf), method="bvls").x
        x = _penalised_solve(design, d2, target, lam, lower)
        if target is pushed:
            assert np.isclose(expected[2:], 0.0).sum() >= 3  # the bounds matter
        assert np.all(x >= lower)
        # Unique minimum of a strictly convex problem: the routes agree to rounding.
        assert_allclose(x, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    assert np.isclose(expected[2:], 0.0).sum() == 0  # the feasible target holds no bound
