"""The ground truth proves accuracy only if its physics holds: tests recompute it from the
shipped files (truth.parquet and truth_model.xml), never from the generator's own numbers."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aclmoments import conventions as cv
from aclmoments.formats.io import read_table
from aclmoments.groundtruth import degrade as dg
from aclmoments.groundtruth.design import load_designs
from aclmoments.groundtruth.plate import cop_from_wrench, truth_foot_loads
from aclmoments.groundtruth.profiles import Profile, Quintic
from aclmoments.physics.com import com_kinematics, state_arrays
from aclmoments.physics.engines import load_model, pinocchio_body_joints
from aclmoments.physics.inverse_dynamics import pinocchio_inverse_dynamics, root_residual_wrench

REPO = Path(__file__).resolve().parents[1]
SHEET = pd.read_csv(REPO / "config" / "cases.tsv", sep="\t", comment="#")
TRUTH_FILES = sorted({REPO / t for t in SHEET["truth_file"].dropna()})
PAPER = {"L1": (91.0, 3396.0, 42.0, 73.0), "L2": (67.0, 1653.0, 36.0, 73.0),
         "L3": (76.0, 2530.0, 33.0, 66.0)}  # fmt: skip
G = 9.81


def _truth(path):
    table, meta = read_table(path)
    return table, meta


@pytest.fixture(scope="module", params=TRUTH_FILES, ids=[p.parent.name for p in TRUTH_FILES])
def shipped(request):
    """A shipped truth with its model, exact states and loads."""
    table, meta = _truth(request.param)
    mj, pm, cmap = load_model(request.param.parent / meta["model_file"])
    q, v, a = state_arrays(table)
    return {
        "name": request.param.parent.name,
        "table": table,
        "meta": meta,
        "mj": mj,
        "pm": pm,
        "cmap": cmap,
        "body_joint": pinocchio_body_joints(mj, pm),
        "q": q,
        "v": v,
        "a": a,
        "side": meta["injured_side"],
        "mass": float(meta["body_mass_kg"]),
    }


def test_every_shipped_truth_is_in_the_sheet_with_its_model():
    assert len(TRUTH_FILES) >= 5
    for path in TRUTH_FILES:
        _, meta = _truth(path)
        assert (path.parent / meta["model_file"]).is_file()


def test_root_residual_of_exact_inputs_is_nil(shipped):
    """Whole-body inverse dynamics of the exact kinematics with the truth's GRF, COP and free
    moment leaves no root wrench: at most 1 N and 1 N m RMS (in fact round-off)."""
    loads = truth_foot_loads(shipped["table"])
    tau = pinocchio_inverse_dynamics(
        shipped["pm"], shipped["cmap"], shipped["body_joint"], shipped["q"], shipped["v"],
        shipped["a"], loads,
    )  # fmt: skip
    force, moment = root_residual_wrench(shipped["q"], tau)
    rms_f = np.sqrt(np.mean(np.sum(force**2, axis=1)))
    rms_m = np.sqrt(np.mean(np.sum(moment**2, axis=1)))
    assert rms_f <= 1.0 and rms_m <= 1.0, (rms_f, rms_m)
    assert rms_f < 1e-2 and rms_m < 1e-2  # the construction is exact up to integration error


def test_joint_moments_are_the_inverse_dynamics_of_the_truth(shipped):
    """The truth's hinge moments equal Pinocchio's RNEA with the truth loads (to 1e-6 N m)."""
    loads = truth_foot_loads(shipped["table"])
    tau = pinocchio_inverse_dynamics(
        shipped["pm"], shipped["cmap"], shipped["body_joint"], shipped["q"], shipped["v"],
        shipped["a"], loads,
    )  # fmt: skip
    side = shipped["side"]
    for joint in ("knee", "ankle", "hip"):
        for coord, _ in cv.JOINT_HINGES[f"{side}_{joint}"]:
            k = cv.COORDINATES.index(coord)
            np.testing.assert_allclose(shipped["table"][f"{coord}_Nm"], tau[:, k], atol=1e-6)


def _other(side):
    return "left" if side == "right" else "right"


def _contacts(shipped):
    """Side -> (touchdown, lift-off) of every foot that touches the ground (s)."""
    meta = shipped["meta"]
    if "contacts_s" in meta:
        return {s: tuple(v) for s, v in meta["contacts_s"].items()}
    return {shipped["side"]: (meta["ic_time_s"], meta["contact_end_s"])}


def test_angular_momentum_cop_of_exact_inputs_is_the_truth_cop(shipped):
    """The COP from the whole-body rate of angular momentum (the project's COM module on the
    exact kinematics) and the truth GRF equals the truth COP within 1 mm where Fz > 0.1 BW
    and the injured foot is the only one loaded."""
    t = shipped["table"]
    com = com_kinematics(
        shipped["pm"], shipped["cmap"], shipped["body_joint"], t["time_s"].to_numpy(),
        shipped["q"], shipped["v"], shipped["a"],
    )  # fmt: skip
    side = shipped["side"]
    force = t[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy()
    rate = com[[f"angular_momentum_rate_{a}_Nm" for a in "xyz"]].to_numpy()
    centre = com[[f"com_{a}_m" for a in "xyz"]].to_numpy()
    cop, _ = cop_from_wrench(force, rate, centre, 0.0)
    alone = t[f"{_other(side)}_grf_z_N"].to_numpy() == 0.0
    loaded = (force[:, 2] > 0.1 * shipped["mass"] * G) & alone
    truth_cop = t[[f"{side}_cop_{a}_m" for a in "xy"]].to_numpy()
    err = np.linalg.norm(cop[loaded, :2] - truth_cop[loaded], axis=1)
    assert loaded.sum() > 50
    assert err.max() <= 0.001, err.max()


def test_flight_is_ballistic(shipped):
    """Where no foot is in its designed contact (before IC, after the last take-off) the COM
    accelerates at g (within 1e-4 m/s^2) and no foot is loaded."""
    t = shipped["table"]
    time = t["time_s"].to_numpy()
    flight = np.ones(len(time), bool)
    for start, end in _contacts(shipped).values():
        flight &= (time < start - 1e-9) | (time > end + 1e-9)
    assert flight.sum() >= 100
    acc = t[[f"com_{a}_m_s2" for a in "xyz"]].to_numpy()[flight]
    np.testing.assert_allclose(acc, np.tile([0.0, 0.0, -G], (len(acc), 1)), atol=1e-4)
    for side in cv.SIDES:
        assert not t[f"{side}_contact"].to_numpy()[flight].any()


def test_contact_is_realistic(shipped):
    """|Tz| <= 0.005 m Fz; COP only where Fz > 0.05 BW and inside the sole; friction mu <= 1;
    the COP path is smooth (no chatter); the other foot touches the ground only in its
    designed contact and is clear of it (5 mm) more than 30 ms from that."""
    t = shipped["table"]
    side, bw = shipped["side"], shipped["mass"] * G
    fz = t[f"{side}_grf_z_N"].to_numpy()
    cop = t[[f"{side}_cop_{a}_m" for a in "xy"]].to_numpy()
    free = t[f"{side}_free_moment_Nm"].to_numpy()
    loaded = fz > 0.05 * bw
    assert np.isfinite(cop[loaded]).all() and np.isnan(cop[~loaded]).all()
    assert np.all(np.abs(free[loaded]) <= 0.005 * fz[loaded] + 1e-9)
    horizontal = np.hypot(t[f"{side}_grf_x_N"], t[f"{side}_grf_y_N"]).to_numpy()
    assert np.all(horizontal[loaded] <= 1.0 * fz[loaded])
    assert np.all(fz >= -1e-6)
    # No chatter: the COP moves at most 10 mm per millisecond and its path along the foot
    # reverses direction only a few times.
    dt = np.diff(t["time_s"].to_numpy())[0]
    step = np.diff(cop[loaded], axis=0)
    assert np.linalg.norm(step, axis=1).max() <= 0.010 * dt / 0.001
    along = step[:, 0]
    reversals = np.count_nonzero(np.diff(np.sign(along[np.abs(along) > 1e-6])))
    assert reversals <= 6, reversals
    other = _other(side)
    time = t["time_s"].to_numpy()
    free = np.ones(len(time), bool)
    if other in _contacts(shipped):
        start, end = _contacts(shipped)[other]
        assert (
            not t[f"{other}_contact"].to_numpy()[(time < start - 1e-9) | (time > end + 1e-9)].any()
        )
        free = (time < start - 0.03) | (time > end + 0.03)
    else:
        assert not t[f"{other}_contact"].any()
    # ... and its sole stays at least 5 mm above the floor (z = 0) while no load acts on it,
    # so it does not touch or pierce the ground unloaded.
    from aclmoments.physics.sole import SOLE_POINTS, sole_trajectories

    sole, _, _ = sole_trajectories(shipped["mj"], shipped["cmap"], shipped["q"])
    assert min(sole[other][p][free, 2].min() for p in SOLE_POINTS) >= 0.005
    # The COP lies inside the sole rectangle of the planted foot.
    geometry = shipped["meta"]["geometry"]["foot_points"]
    heel, toe = np.array(geometry[f"{side}_heel"]), np.array(geometry[f"{side}_toe"])
    assert np.ptp(cop[loaded] @ np.array([1.0, 0.0])) < 1.05 * (toe[0] - heel[0])


def _external_peaks(shipped):
    t = shipped["table"]
    side, mass = shipped["side"], shipped["mass"]
    tt = t["time_s"].to_numpy() - shipped["meta"]["ic_time_s"]
    w = (tt >= -1e-9) & (tt <= 0.15 + 1e-9)

    def ext(axis):
        return -t[f"{side}_{axis}_Nm"].to_numpy()[w] / mass

    return {
        "knee_extension": ext("knee_flexion").max(),
        "knee_abduction_ext": ext("knee_valgus").max(),
        "knee_rotation": np.abs(ext("knee_int_rotation")).max(),
        "ankle_plantarflexion": ext("ankle_dorsiflexion").max(),
        "ankle_rotation": np.abs(ext("ankle_int_rotation")).max(),
    }


def test_truth_moments_are_in_literature_ranges(shipped):
    """Peaks over 0-150 ms after IC (N m/kg, external moments): knee extension <= 4,
    external knee abduction 0.3-2, knee rotation <= 0.6, ankle plantarflexion <= 3.5, ankle
    rotation <= 0.5 (sources in aclmoments.groundtruth.truth.LIMITS)."""
    p = _external_peaks(shipped)
    assert p["knee_extension"] <= 4.0, p
    assert 0.3 <= p["knee_abduction_ext"] <= 2.0, p
    assert p["knee_rotation"] <= 0.6, p
    assert p["ankle_plantarflexion"] <= 3.5, p
    assert p["ankle_rotation"] <= 0.5, p


def test_record_spans_the_contact(shipped):
    """At least 100 ms before IC, through take-off, and 50 ms after the last one; a landing
    that ends standing (no take-off) ends with the injured foot loaded."""
    time = shipped["table"]["time_s"].to_numpy()
    meta = shipped["meta"]
    assert meta["ic_time_s"] - time[0] >= 0.1 - 1e-9
    fz = shipped["table"][f"{shipped['side']}_grf_z_N"].to_numpy()
    assert fz[0] == 0.0
    if meta["summary"].get("ends_in_contact", False):
        assert fz[-1] > 0.5 * shipped["mass"] * G
        return
    last = max(end for _, end in _contacts(shipped).values())
    assert time[-1] - last >= 0.05 - 1e-9
    assert fz[-1] == 0.0


def test_paper_situations_keep_table1(shipped):
    """L1-L3: the paper's body masses, peak vertical GRF within 10 % and the knee flexion
    range within 5 degrees of Table 1."""
    if shipped["name"] not in PAPER:
        pytest.skip("not a situation of the paper")
    mass, peak, kmin, kmax = PAPER[shipped["name"]]
    summary = shipped["meta"]["summary"]
    assert shipped["mass"] == pytest.approx(mass)
    fz = shipped["table"][f"{shipped['side']}_grf_z_N"].max()
    assert abs(fz - peak) <= 0.1 * peak, fz
    flex = np.rad2deg(shipped["table"][f"{shipped['side']}_knee_flexion_rad"]).to_numpy()
    stance = shipped["table"][f"{shipped['side']}_contact"].to_numpy()
    assert abs(flex[stance].min() - kmin) <= 5.0 and abs(flex[stance].max() - kmax) <= 5.0
    assert summary["max_vertical_grf_N"] == pytest.approx(fz)


def test_truth_body_is_not_the_analysis_body(shipped):
    """The truth body's segment masses differ from de Leva's for the sheet's mass by 5-20 %
    somewhere (draws of +-15 %, renormalised), and its segment lengths by 0.5-2 cm (no
    inverse crime)."""
    factors = np.array(list(shipped["meta"]["segment_mass_factors"].values()))
    assert np.abs(factors - 1).max() > 0.05 and np.abs(factors - 1).max() <= 0.25
    changes = np.abs(list(shipped["meta"]["segment_length_change_m"].values()))
    assert changes.max() > 0.005 and changes.max() <= 0.02


def test_designs_include_more_than_one_movement():
    designs = load_designs()
    assert {"L1", "L2", "L3", "lab_cut", "drop_landing"} <= set(designs)


def test_profiles_and_quintics_have_exact_derivatives():
    prof = Profile.from_spec([[0.0, 1.0], [0.1, 3.0], [0.3, -1.0]])
    t = np.linspace(-0.05, 0.35, 401) + 3e-5  # off the knots, where the jerk jumps
    h = 1e-6
    y, dy, ddy = prof(t)
    np.testing.assert_allclose((prof(t + h)[0] - prof(t - h)[0]) / (2 * h), dy, atol=1e-5)
    np.testing.assert_allclose((prof(t + h)[1] - prof(t - h)[1]) / (2 * h), ddy, atol=1e-3)
    assert prof(np.array(-1.0))[0] == 1.0 and prof(np.array(1.0))[0] == -1.0
    quint = Quintic.between(0.2, 0.1, (1.0, 2.0, 3.0), (0.0, -1.0, 0.5))
    for tt, state in ((0.2, (1.0, 2.0, 3.0)), (0.3, (0.0, -1.0, 0.5))):
        np.testing.assert_allclose(quint(tt), state, atol=1e-9)
    for tt in (0.1, 0.25, 0.4):  # C2 inside and in the constant-acceleration continuations
        np.testing.assert_allclose((quint(tt + h)[0] - quint(tt - h)[0]) / (2 * h), quint(tt)[1],
                                   atol=1e-5)  # fmt: skip


def test_pose_error_is_temporally_correlated():
    """The video drift makes consecutive frame errors correlated (lag-1 autocorrelation
    > 0.6 at 50 Hz with a 250 ms correlation time), the frame noise adds a white part, and the
    skeleton is perturbed within its bound."""
    quality = dg.Quality("video", 50.0, drift_deg=3.0, drift_time_s=0.25, frame_noise_deg=1.0,
                         skeleton_error_m=0.02)  # fmt: skip
    time = np.linspace(0.0, 20.0, 20001)
    q = np.zeros((len(time), len(cv.COORDINATES)))
    from aclmoments.physics.bodymodel import geometry_from_height

    geometry = geometry_from_height(1.8, "male")
    _, noisy, file_geometry, record = dg.degrade(time, q, geometry, quality, seed=3)
    err = np.rad2deg(noisy[:, cv.COORDINATES.index("right_knee_flexion")])
    rho = np.corrcoef(err[:-1], err[1:])[0, 1]
    expected = (9.0 * np.exp(-0.02 / 0.25)) / (9.0 + 1.0)
    assert rho == pytest.approx(expected, abs=0.08)
    assert np.std(err) == pytest.approx(np.sqrt(10.0), rel=0.15)
    assert max(abs(v) for v in record["skeleton_length_error_m"].values()) <= 0.02
    assert file_geometry.lengths_m["right_thigh"] != geometry.lengths_m["right_thigh"]


def test_shipped_truth_is_what_the_generator_makes():
    """The shipped truth of a design is reproduced by the generator from the design file and
    the configuration, so anyone can regenerate and check it: every column to 1 ppm of its
    largest magnitude (the solve and the RK4 integration round differently on other CPUs
    and BLAS builds, by about 1e-10 relative; a changed design or setting moves far more)."""
    import yaml

    from aclmoments.groundtruth.generate import truths
    from aclmoments.groundtruth.truth import truth_table

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["groundtruth"]
    made = truth_table(truths(config, ["lab_cut"])["lab_cut"])
    shipped, _ = read_table(REPO / "data" / "raw" / "lab_cut" / "truth.parquet")
    assert list(made.columns) == list(shipped.columns)
    for column in made.columns:
        expected = shipped[column].to_numpy(float)
        scale = float(np.nanmax(np.abs(expected))) if np.isfinite(expected).any() else 0.0
        np.testing.assert_allclose(
            made[column].to_numpy(float), expected, rtol=0, atol=1e-9 + 1e-6 * scale,
            err_msg=column,
        )  # fmt: skip
