"""Truths with a second contact (double support), a stick landing and a pitched foot obey the
laws exactly: checked from each truth's table and model by routes of their own (Pinocchio's
inverse dynamics with both feet's loads, the project's COM module, MuJoCo's mj_inverse), not
from the generator's numbers.

The designs are solved once per module (about 10-30 s each on one core)."""

from functools import cache
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from aclmoments import conventions as cv
from aclmoments.groundtruth.design import load_designs
from aclmoments.groundtruth.feet import Pitch
from aclmoments.groundtruth.generate import configured_design
from aclmoments.groundtruth.plate import truth_foot_loads
from aclmoments.groundtruth.truth import make_truth, realism_checks, truth_table
from aclmoments.physics.bodymodel import FOOT_BREADTH_PER_HEIGHT
from aclmoments.physics.com import com_kinematics, state_arrays
from aclmoments.physics.engines import load_model_text, pinocchio_body_joints
from aclmoments.physics.inverse_dynamics import pinocchio_inverse_dynamics, root_residual_wrench
from aclmoments.physics.loads import FootLoads

REPO = Path(__file__).resolve().parents[1]

G = 9.81
NEW_DESIGNS = ("stick_landing", "bilateral_drop", "other_foot_midstance", "heel_strike_cut",
               "forefoot_landing")  # fmt: skip
#: Designs whose other foot touches the ground.
DOUBLE = ("stick_landing", "bilateral_drop", "other_foot_midstance")


@cache
def _solved(name):
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["groundtruth"]
    truth = make_truth(configured_design(load_designs()[name], config))
    table = truth_table(truth)
    mj, pm, cmap = load_model_text(truth.body.mjcf)
    q, v, a = state_arrays(table)
    return {"truth": truth, "table": table, "mj": mj, "pm": pm, "cmap": cmap,
            "body_joint": pinocchio_body_joints(mj, pm), "q": q, "v": v, "a": a}  # fmt: skip


@pytest.fixture(scope="module", params=NEW_DESIGNS)
def solved(request):
    return _solved(request.param)


def _loads(table) -> FootLoads:
    return truth_foot_loads(table)


def test_new_designs_are_in_the_design_file():
    designs = load_designs()
    assert set(NEW_DESIGNS) <= set(designs)
    assert all(designs[d].other_contact is not None for d in DOUBLE)
    assert not designs["stick_landing"].take_off
    assert designs["bilateral_drop"].other_contact.touchdown_s == 0.0
    assert designs["other_foot_midstance"].other_contact.touchdown_s > 0.05
    assert Pitch.from_spec(designs["heel_strike_cut"].foot_pitch_deg, "").pivot_fraction == 0.0
    assert Pitch.from_spec(designs["forefoot_landing"].foot_pitch_deg, "").pivot_fraction == 1.0


def test_root_residual_with_both_feet_is_round_off(solved):
    """Pinocchio's inverse dynamics of the exact kinematics with both feet's truth loads
    leaves no root wrench: below 1e-2 N and N m RMS (the construction is exact up to the
    integration's round-off)."""
    tau = pinocchio_inverse_dynamics(solved["pm"], solved["cmap"], solved["body_joint"],
                                     solved["q"], solved["v"], solved["a"],
                                     _loads(solved["table"]))  # fmt: skip
    force, moment = root_residual_wrench(solved["q"], tau)
    assert np.sqrt(np.mean(np.sum(force**2, axis=1))) < 1e-2
    assert np.sqrt(np.mean(np.sum(moment**2, axis=1))) < 1e-2


def test_feet_loads_sum_to_the_momentum_rates(solved):
    """Sum over the feet of the force is M (a_com - g) and of the moment about the COM is the
    centroidal angular momentum rate, both recomputed from q, v, a by the COM module (to
    1e-3 N and N m wherever a foot is down)."""
    t = solved["table"]
    com = com_kinematics(solved["pm"], solved["cmap"], solved["body_joint"],
                         t["time_s"].to_numpy(), solved["q"], solved["v"], solved["a"])  # fmt: skip
    loads = _loads(t)
    mass = solved["truth"].mass_kg
    centre = com[[f"com_{a}_m" for a in "xyz"]].to_numpy()
    acc = com[[f"com_{a}_m_s2" for a in "xyz"]].to_numpy()
    rate = com[[f"angular_momentum_rate_{a}_Nm" for a in "xyz"]].to_numpy()
    force = sum(loads.force_N[s] for s in cv.SIDES)
    moment = sum(
        np.cross(loads.cop_m[s] - centre, loads.force_N[s])
        + np.outer(loads.free_moment_Nm[s], [0.0, 0.0, 1.0])
        for s in cv.SIDES
    )
    down = t["left_contact"].to_numpy() | t["right_contact"].to_numpy()
    assert down.sum() > 100
    np.testing.assert_allclose(force[down], mass * (acc[down] - [0.0, 0.0, -G]), atol=1e-3)
    np.testing.assert_allclose(moment[down], rate[down], atol=1e-3)


def _sole_frames(solved):
    """Each foot's frame (position (N, 3), rotation (N, 3, 3)) and its sole's rectangle in
    it (heel x, toe x, half breadth, sole z)."""
    from aclmoments.physics.sole import sole_trajectories

    _, feet, _ = sole_trajectories(solved["mj"], solved["cmap"], solved["q"])
    g = solved["truth"].body.geometry.foot_points
    half = 0.5 * FOOT_BREADTH_PER_HEIGHT * solved["truth"].design.height_m
    rect = {s: (g[f"{s}_heel"][0], g[f"{s}_toe"][0], half, g[f"{s}_heel"][2]) for s in cv.SIDES}
    return feet, rect


def test_each_cop_is_inside_the_part_of_its_sole_on_the_ground(solved):
    """Where a foot carries more than 0.05 BW its COP is under its sole (the rectangle heel to
    toe, +- half the breadth, to 0.1 mm) at a point of the sole within 1 mm of the sole's
    lowest corner (the whole flat sole, or the edge a pitched foot rests on); its vertical
    force is >= 0, its horizontal force inside a friction cone of mu = 1 and its free moment
    within 0.005 m Fz."""
    t = solved["table"]
    feet, rect = _sole_frames(solved)
    bw = solved["truth"].mass_kg * G
    for side in cv.SIDES:
        fz = t[f"{side}_grf_z_N"].to_numpy()
        assert np.all(fz >= -1e-6)
        loaded = fz > 0.05 * bw
        if not loaded.any():
            continue
        horizontal = np.hypot(t[f"{side}_grf_x_N"], t[f"{side}_grf_y_N"]).to_numpy()
        assert np.all(horizontal[loaded] <= fz[loaded])
        free = t[f"{side}_free_moment_Nm"].to_numpy()
        assert np.all(np.abs(free[loaded]) <= 0.005 * fz[loaded] + 1e-9)
        cop = t[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy()[loaded]
        origin, rotation = (x[loaded] for x in feet[side])
        heel, toe, half, z_sole = rect[side]
        # The point of the sole plane below (or above) the COP, in the foot frame.
        normal = rotation[:, :, 2]
        local = np.einsum("kji,kj->ki", rotation, cop - origin)
        depth = (local[:, 2] - z_sole) / normal[:, 2]
        point = cop - depth[:, None] * np.array([0.0, 0.0, 1.0])
        local = np.einsum("kji,kj->ki", rotation, point - origin)
        assert np.all(local[:, 0] >= heel - 1e-4) and np.all(local[:, 0] <= toe + 1e-4)
        assert np.all(np.abs(local[:, 1]) <= half + 1e-4)
        corners = np.array([[x, y, z_sole] for x in (heel, toe) for y in (-half, half)])
        lowest = np.min(origin[:, None, 2] + np.einsum("kij,cj->kci", rotation, corners)[:, :, 2],
                        axis=1)  # fmt: skip
        assert np.all(point[:, 2] - lowest <= 1e-3)


def test_pitched_contacts_roll_over_the_edge(solved):
    """Heel strike: the COP starts at the heel and moves toward the toe; forefoot landing: it
    starts at the toe and moves toward the heel; while the foot is pitched its sole's other
    end is off the ground (>= 5 mm up at the largest pitch)."""
    name = solved["truth"].design.name
    if name not in ("heel_strike_cut", "forefoot_landing"):
        pytest.skip("flat landing")
    t = solved["table"]
    side = solved["truth"].side
    feet, rect = _sole_frames(solved)
    heel, toe, _, _ = rect[side]
    loaded = np.isfinite(t[f"{side}_cop_x_m"].to_numpy())
    cop = t[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy()[loaded]
    origin, rotation = (x[loaded] for x in feet[side])
    along = np.einsum("kji,kj->ki", rotation, cop - origin)[:, 0]
    first, later = along[:10].mean(), along[len(along) // 2]
    if name == "heel_strike_cut":
        assert abs(first - heel) < 1e-3 and later > first + 0.05
    else:
        assert abs(first - toe) < 1e-3 and later < first - 0.05
    pitch = np.rad2deg(np.arctan2(-rotation[:, 2, 0], rotation[:, 0, 0]))
    assert np.abs(pitch[:5]).max() > 5.0


def test_injured_knee_moment_matches_mujoco_inverse_with_both_feet(solved):
    """The injured knee's truth moments equal MuJoCo's mj_inverse of the exact motion minus
    J^T of both feet's wrenches (applied with mj_applyFT), to 1e-6 N m plus 1e-8 relative."""
    t = solved["table"]
    mj, cmap = solved["mj"], solved["cmap"]
    loads = _loads(t)
    side = solved["truth"].side
    data = mujoco.MjData(mj)
    qpos, qvel, qacc = (cmap.to_mujoco(x) for x in (solved["q"], solved["v"], solved["a"]))
    coords = [c for c, _ in cv.JOINT_HINGES[f"{side}_knee"]]
    idx = [cv.COORDINATES.index(c) for c in coords]
    rows = np.arange(0, len(t), 3)
    external = np.zeros(mj.nv)
    out = np.zeros((len(rows), len(idx)))
    for j, k in enumerate(rows):
        data.qpos[:], data.qvel[:], data.qacc[:] = qpos[k], qvel[k], qacc[k]
        mujoco.mj_inverse(mj, data)
        external[:] = 0.0
        for s in cv.SIDES:
            force = loads.force_N[s][k]
            if not force.any():
                continue
            point = loads.cop_m[s][k]
            torque = np.array([0.0, 0.0, loads.free_moment_Nm[s][k]])
            mujoco.mj_applyFT(mj, data, force, torque, point, mj.body(f"{s}_foot").id, external)
        full = cmap.from_mujoco((data.qfrc_inverse - external)[None, :])[0]
        out[j] = full[idx]
    expected = t[[f"{c}_Nm" for c in coords]].to_numpy()[rows]
    np.testing.assert_allclose(out, expected, atol=1e-6, rtol=1e-8)


def test_the_other_leg_moments_use_only_the_other_foot(solved):
    """In double support the other knee's moment changes with the other foot's wrench only:
    recomputing with the injured foot's load removed leaves it unchanged (to 1e-9 N m), and
    the injured knee's likewise."""
    if solved["truth"].design.name not in DOUBLE:
        pytest.skip("single support")
    t = solved["table"]
    loads = _loads(t)
    side = solved["truth"].side
    other = "left" if side == "right" else "right"
    args = (solved["pm"], solved["cmap"], solved["body_joint"], solved["q"], solved["v"],
            solved["a"])  # fmt: skip
    full = pinocchio_inverse_dynamics(*args, loads)
    for removed, kept in ((side, other), (other, side)):
        force = dict(loads.force_N)
        force[removed] = np.zeros_like(force[removed])
        free = dict(loads.free_moment_Nm)
        free[removed] = np.zeros_like(free[removed])
        partial = pinocchio_inverse_dynamics(
            *args, FootLoads(loads.time_s, force, loads.cop_m, free, loads.contact)
        )
        for coord, _ in cv.JOINT_HINGES[f"{kept}_knee"]:
            k = cv.COORDINATES.index(coord)
            np.testing.assert_allclose(partial[:, k], full[:, k], atol=1e-9)


def test_double_support_shares_the_load_as_designed(solved):
    """Both feet carry load at once where the design puts the other foot down (more than
    0.05 BW each over at least 20 ms), and a touchdown of the other foot does not end the
    injured foot's stance (its contact is one interval)."""
    if solved["truth"].design.name not in DOUBLE:
        pytest.skip("single support")
    t = solved["table"]
    bw = solved["truth"].mass_kg * G
    both = (t["left_grf_z_N"] > 0.05 * bw) & (t["right_grf_z_N"] > 0.05 * bw)
    assert both.sum() >= 20
    contact = t[f"{solved['truth'].side}_contact"].to_numpy().astype(int)
    assert np.count_nonzero(np.diff(contact) == 1) <= 1


def test_stick_landing_ends_standing(solved):
    """The stick landing has no take-off: the injured foot is loaded at the end of the
    record, the COM ends at rest (< 0.1 m/s) and the feet carry the body weight (10 %)."""
    if solved["truth"].design.name != "stick_landing":
        pytest.skip("not a stick landing")
    t = solved["table"]
    side = solved["truth"].side
    bw = solved["truth"].mass_kg * G
    assert t[f"{side}_contact"].iloc[-1]
    speed = np.linalg.norm(t[[f"com_{a}_m_s" for a in "xyz"]].to_numpy()[-1])
    assert speed < 0.1
    assert abs(t["grf_z_N"].iloc[-1] / bw - 1.0) < 0.1


def test_new_truths_pass_their_realism_checks(solved):
    """Every realism check of the truth passes (loads in literature ranges, external knee
    abduction 0.3-2 N m/kg, no sole below the floor, the other foot clear of it unloaded)."""
    failed = [c for c in realism_checks(solved["truth"]) if not c["pass"]]
    assert not failed, failed


def test_knee_abduction_moments_span_acl_risk_magnitudes():
    """Across the new designs the peak external knee abduction moment over 0-150 ms after IC
    is 0.3-1.5 N m/kg (the largest above 0.6), the largest frontal-plane magnitude (adduction
    included) reaches 1 N m/kg, and in at least two designs the moment changes sign."""
    peaks, magnitudes, changes = [], [], 0
    for name in NEW_DESIGNS:
        s = _solved(name)
        t = s["table"]
        tt = t["time_s"].to_numpy() - s["truth"].motion.ic_s
        w = (tt >= 0.0) & (tt <= 0.15)
        ext = -t[f"{s['truth'].side}_knee_valgus_Nm"].to_numpy()[w] / s["truth"].mass_kg
        peaks.append(ext.max())
        magnitudes.append(np.abs(ext).max())
        changes += ext.min() < -0.1 and ext.max() > 0.1
    assert min(peaks) >= 0.3 and max(peaks) <= 1.5 and max(peaks) >= 0.6, peaks
    assert 1.0 <= max(magnitudes) <= 1.5, magnitudes
    assert changes >= 2


def test_new_designs_meet_their_targets(solved):
    """The design's targets (peak vertical GRF of the injured foot in BW within 10 %, knee
    flexion extremes within 5 deg) are what the truth does."""
    from aclmoments.groundtruth.truth import table1_summary

    truth = solved["truth"]
    summary = table1_summary(truth)
    targets = truth.design.targets
    assert targets
    for key, value in targets.items():
        if key.endswith("_BW"):
            assert summary[key] == pytest.approx(value, rel=0.1), key
        else:
            assert abs(summary[key] - value) <= 5.0, key


def test_bad_contact_designs_are_refused():
    """A pitch that changes sign or pitches again after flat, a COP off the pivot edge while
    pitched, a scaled vertical profile that does not end at zero and an unknown field of the
    other contact are refused with the design's name."""
    import dataclasses

    from aclmoments.groundtruth.body import truth_body
    from aclmoments.groundtruth.design import design_from_dict
    from aclmoments.groundtruth.motion import design_targets

    with pytest.raises(ValueError, match="changes sign"):
        Pitch.from_spec([[0.0, 10.0], [0.05, -5.0]], "design 'x'")
    with pytest.raises(ValueError, match="stay 0"):
        Pitch.from_spec([[0.0, 10.0], [0.05, 0.0], [0.1, 5.0]], "design 'x'")
    with pytest.raises(ValueError, match="other_contact: unknown fields"):
        design_from_dict("x", {"description": "", "body_mass_kg": 70.0, "height_m": 1.8,
                               "other_contact": {"touchdown_s": 0.1, "speed": 1.0}})  # fmt: skip
    heel = load_designs()["heel_strike_cut"]
    body = truth_body(
        body_mass_kg=heel.body_mass_kg, height_m=heel.height_m, sex=heel.sex,
        mass_mismatch_percent=0.0, length_mismatch_m=0.0, seed=0, name="x",
    )  # fmt: skip
    with pytest.raises(ValueError, match="heel_strike_cut.*cop_fraction must stay at the heel"):
        design_targets(dataclasses.replace(heel, cop_fraction=0.5), body)
    stick = load_designs()["stick_landing"]
    profiles = (stick.vertical_grf_bw[1], stick.vertical_grf_bw[0])
    with pytest.raises(ValueError, match="stick_landing.*scaled one"):
        design_targets(dataclasses.replace(stick, vertical_grf_bw=profiles), body)
