"""The 16-segment body model: mass, MuJoCo against Pinocchio, geometry against the BVH
skeleton, centre-of-mass kinematics and the contact variant."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd
import pinocchio as pin
import pytest
from bvh_factory import POSER_JOINTS, make_bvh
from numpy.testing import assert_allclose, assert_array_equal

from aclmoments import conventions as cv
from aclmoments.formats.bvh import BvhMotion, forward_kinematics, parse_bvh
from aclmoments.formats.pose import (
    PoseTrack,
    coordinate_columns,
    file_to_model_axes,
    import_bvh,
    load_preset,
)
from aclmoments.physics import anthropometry as anth
from aclmoments.physics import bodymodel as bm
from aclmoments.physics import com
from aclmoments.physics import engines as en

POSER = load_preset("poser")
CM = 0.01
N_COORD = len(cv.COORDINATES)
#: Body mass (kg) and height (m) of the test subjects: ordinary values, not de Leva's means.
SUBJECTS = {"male": (78.4, 1.80), "female": (58.5, 1.66)}
#: de Leva (1996) segment and endpoints of every model segment (side-less name), written out
#: here rather than taken from the package.
DE_LEVA_ROWS = {
    "pelvis": ("lower_trunk", "OMPH", "MIDH"),
    "middle_trunk": ("middle_trunk", "XYPH", "OMPH"),
    "upper_trunk": ("upper_trunk", "SUPR", "XYPH"),
    "head": ("head", "VERT", "CERV"),
    "thigh": ("thigh", "HJC", "KJC"),
    "shank": ("shank", "KJC", "AJC"),
    "foot": ("foot", "HEEL", "TTIP"),
    "upper_arm": ("upper_arm", "SJC", "EJC"),
    "forearm": ("forearm", "EJC", "WJC"),
    "hand": ("hand", "WJC", "MET3"),
}
ARM_JOINTS = tuple(f"{s}_{j}" for s in cv.SIDES for j in ("elbow", "wrist"))
#: Model joint centres and end points -> the BVH point of the Poser figure at the same place.
BVH_POINTS = {
    **POSER.joints,
    "head_end": "head/end",
    "left_hand_end": "lHand/end",
    "right_hand_end": "rHand/end",
}
#: Frame 1: single channel rotations with known clinical meaning (see test_bvh_import.KNOWN),
#: the arms lowered from the T-pose so that the shoulders are far from gimbal lock.
KNOWN_FRAME = {
    "hip": {"Xposition": 3.0, "Yposition": 93.0, "Zposition": -4.0, "Yrotation": 30.0},
    "abdomen": {"Xrotation": 20.0},
    "lThigh": {"Xrotation": -40.0},
    "lShin": {"Xrotation": 30.0},
    "rShin": {"Zrotation": 10.0},
    "lFoot": {"Xrotation": -15.0},
    "rFoot": {"Zrotation": 12.0},
    "lShldr": {"Zrotation": -80.0},
    "rShldr": {"Zrotation": 80.0},
}
#: BVH joints whose rotation the rigid model segments cannot follow (folded into a segment):
#: left at zero in the random frames so that the model must reproduce the file exactly.
FOLDED = ("neck", "head", "lCollar", "rCollar", "lToe", "rToe")
#: BVH joints given random rotations in the random frames.
ROTATED = tuple(name for name, _, _ in POSER_JOINTS if name not in FOLDED)


def _random_frame(rng: np.random.Generator) -> dict[str, dict[str, float]]:
    frame = {
        "hip": {
            "Xposition": rng.uniform(-20, 20),
            "Yposition": rng.uniform(80, 100),
            "Zposition": rng.uniform(-20, 20),
        }
    }
    for name in ROTATED:
        channels = frame.setdefault(name, {})
        for axis in "XYZ":
            channels[f"{axis}rotation"] = rng.uniform(-25.0, 25.0)
    # Arms down (shoulder adduction near 0, far from the gimbal lock of the T-pose).
    frame["lShldr"]["Zrotation"] -= 80.0
    frame["rShldr"]["Zrotation"] += 80.0
    return frame


@dataclass(frozen=True)
class Poser:
    motion: BvhMotion
    track: PoseTrack


@dataclass(frozen=True)
class Model:
    path: Path
    table: pd.DataFrame
    geometry: bm.BodyGeometry
    mj: mujoco.MjModel
    pm: pin.Model
    cmap: en.CoordinateMap
    body_joint: dict[str, int]


@pytest.fixture(scope="module")
def poser() -> Poser:
    rng = np.random.default_rng(11)
    frames = [{}, KNOWN_FRAME, _random_frame(rng), _random_frame(rng)]
    motion = parse_bvh(make_bvh(frames), source="poser.bvh")
    track = import_bvh(motion, POSER, metres_per_unit=CM, up_axis="+y")
    return Poser(motion, track)


def make_geometry(source: str, sex: str, skeleton: dict) -> bm.BodyGeometry:
    height = SUBJECTS[sex][1]
    if source == "skeleton":
        return bm.geometry_from_skeleton(skeleton, height)
    return bm.geometry_from_height(height, sex)


def write_model(
    directory: Path, sex: str, geometry: bm.BodyGeometry, *, contact: bool = False
) -> Model:
    mass, height = SUBJECTS[sex]
    table = bm.anthropometry_table(mass, height, sex, geometry)
    path = directory / "model.xml"
    path.write_text(bm.build_mjcf(table, geometry, model_name="test_body", contact=contact))
    mj = en.load_mujoco(path)
    pm = en.load_pinocchio(path)
    cmap = en.coordinate_map(mj, pm)
    return Model(path, table, geometry, mj, pm, cmap, en.pinocchio_body_joints(mj, pm))


@pytest.fixture(scope="module", params=["skeleton", "height"])
def model(request, poser, tmp_path_factory) -> Model:
    geometry = make_geometry(request.param, "male", poser.track.skeleton)
    return write_model(tmp_path_factory.mktemp(request.param), "male", geometry)


@pytest.fixture(scope="module")
def skeleton_model(poser, tmp_path_factory) -> Model:
    geometry = make_geometry("skeleton", "female", poser.track.skeleton)
    return write_model(tmp_path_factory.mktemp("skeleton_female"), "female", geometry)


def relative_difference(x: np.ndarray, y: np.ndarray) -> float:
    """Largest difference relative to the largest entry (zero entries do not blow it up)."""
    scale = max(np.abs(x).max(), np.abs(y).max(), 1e-300)
    return float(np.abs(x - y).max() / scale)


def site_positions(m: Model, q: np.ndarray, names) -> dict[str, np.ndarray]:
    """World positions of MuJoCo sites at the named coordinates q (cv.COORDINATES order)."""
    d = mujoco.MjData(m.mj)
    d.qpos[:] = m.cmap.to_mujoco(q)
    mujoco.mj_kinematics(m.mj, d)
    return {name: d.site(name).xpos.copy() for name in names}


def site_name(point: str) -> str:
    return point if point.endswith("_end") else f"{point}_centre"


# --------------------------------------------------------------------------------------------
# 1. Mass
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("source", ["skeleton", "height"])
@pytest.mark.parametrize("sex", ["male", "female"])
def test_table_total_mass_equals_body_mass(sex, source, poser):
    mass, height = SUBJECTS[sex]
    table = bm.anthropometry_table(
        mass, height, sex, make_geometry(source, sex, poser.track.skeleton)
    )
    assert list(table["segment"]) == list(cv.SEGMENTS)
    # Sixteen float64 masses: their sum carries at most ~16 eps = 4e-15 relative rounding.
    assert table["mass_kg"].sum() == pytest.approx(mass, rel=1e-12, abs=0.0)


@pytest.mark.parametrize("source", ["skeleton", "height"])
@pytest.mark.parametrize("sex", ["male", "female"])
def test_model_total_mass_equals_body_mass(sex, source, poser, tmp_path):
    m = write_model(tmp_path, sex, make_geometry(source, sex, poser.track.skeleton))
    mass = SUBJECTS[sex][0]
    # What both engines read from model.xml. Same bound as for the table: 16 float64 masses sum
    # to the body mass within ~4e-15 relative, unless the file itself loses precision.
    assert m.mj.body_mass[0] == 0.0
    assert m.mj.body_mass.sum() == pytest.approx(mass, rel=1e-12, abs=0.0)
    pin_mass = sum(m.pm.inertias[j].mass for j in range(1, m.pm.njoints))
    assert pin_mass == pytest.approx(mass, rel=1e-12, abs=0.0)


@pytest.mark.parametrize("source", ["skeleton", "height"])
@pytest.mark.parametrize(("sex", "total_percent"), [("male", 100.00), ("female", 99.99)])
def test_mass_fractions_are_de_levas(sex, total_percent, source, poser):
    de_leva = anth.load_de_leva_table().set_index(
        ["sex", "de_leva_segment", "origin_landmark", "other_landmark"]
    )["mass_percent"]
    percent = {}
    for seg in cv.SEGMENTS:
        base = seg.split("_", 1)[1] if seg.startswith(("left_", "right_")) else seg
        percent[seg] = float(de_leva.loc[(sex, *DE_LEVA_ROWS[base])])
    # The table's percentages sum to 100.00 (male) and 99.99 (female); exact to print precision.
    assert sum(percent.values()) == pytest.approx(total_percent, abs=1e-9)
    mass, height = SUBJECTS[sex]
    table = bm.anthropometry_table(
        mass, height, sex, make_geometry(source, sex, poser.track.skeleton)
    )
    got = table.set_index("segment")["mass_kg"] / mass
    expected = pd.Series({s: p / total_percent for s, p in percent.items()})
    # A product and a quotient of float64 numbers: a few eps relative; 1e-12 is a wide margin.
    assert_allclose(got.loc[list(cv.SEGMENTS)], expected.loc[list(cv.SEGMENTS)], rtol=1e-12)
    if sex == "male":  # an anchor read off de Leva's Table 4 by hand
        assert 100.0 * got["left_thigh"] == pytest.approx(14.16, rel=1e-12)
        assert 100.0 * got["right_thigh"] == pytest.approx(14.16, rel=1e-12)


# --------------------------------------------------------------------------------------------
# 2. MuJoCo and Pinocchio on the same file
# --------------------------------------------------------------------------------------------


def own_index_map(m: Model) -> tuple[np.ndarray, np.ndarray]:
    """qvel indices of cv.COORDINATES in MuJoCo and Pinocchio, from the XML file itself.

    Pinocchio merges the joints of one MJCF body into one composite joint named after the
    first of them, keeping their order; MuJoCo gives each named joint its own dof.
    """
    pin_index = {}
    for body in ET.parse(m.path).getroot().iter("body"):
        members = [joint.get("name") for joint in body.findall("joint")]
        name = f"Composite_{members[0]}" if len(members) > 1 else members[0]
        jid = m.pm.getJointId(name)
        assert jid < m.pm.njoints, f"Pinocchio has no joint {name}"
        assert m.pm.joints[jid].nv == len(members)
        for k, member in enumerate(members):
            pin_index[member] = m.pm.joints[jid].idx_v + k
    mj_index = [int(m.mj.joint(name).dofadr[0]) for name in cv.COORDINATES]
    return np.array(mj_index), np.array([pin_index[name] for name in cv.COORDINATES])


def test_engines_have_the_same_51_coordinates(model):
    assert (model.mj.nq, model.mj.nv, model.pm.nq, model.pm.nv) == (51, 51, 51, 51)
    assert N_COORD == 51
    names = {model.mj.joint(j).name for j in range(model.mj.njnt)}
    assert names == set(cv.COORDINATES)
    mj_index, pin_index = own_index_map(model)
    assert sorted(mj_index) == list(range(51))
    assert sorted(pin_index) == list(range(51))
    assert_array_equal(model.cmap.mujoco, mj_index)
    assert_array_equal(model.cmap.pinocchio, pin_index)


def test_compare_engines_agree(model):
    worst = en.compare_engines(model.mj, model.pm, model.cmap, n_states=20, seed=3)
    # Both engines evaluate the same tree in float64 by recursive algorithms; rounding gives
    # ~1e-15 relative. A modelling difference between the parsers (an axis sign, an inertia
    # frame, a body offset) is of the order of the quantity itself, so 1e-9 separates the two.
    assert set(worst) == {"M", "bias", "com", "Jcom"}
    for key, value in worst.items():
        assert value < 1e-9, key


def test_mass_matrix_bias_and_com_agree_by_direct_computation(model):
    mj, pm = model.mj, model.pm
    mj_index, pin_index = own_index_map(model)
    d_mj, d_pin = mujoco.MjData(mj), pm.createData()
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.uniform(-1.0, 1.0, N_COORD)
        v = rng.uniform(-2.0, 2.0, N_COORD)
        q_mj, v_mj = np.zeros(mj.nq), np.zeros(mj.nv)
        q_mj[mj_index], v_mj[mj_index] = q, v
        q_pin, v_pin = np.zeros(pm.nq), np.zeros(pm.nv)
        q_pin[pin_index], v_pin[pin_index] = q, v

        d_mj.qpos[:], d_mj.qvel[:] = q_mj, v_mj
        mujoco.mj_forward(mj, d_mj)
        m_mj = np.zeros((mj.nv, mj.nv))
        mujoco.mj_fullM(mj, d_mj, m_mj)
        m_pin = pin.crba(pm, d_pin, q_pin)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        m_mj, m_pin = m_mj[np.ix_(mj_index, mj_index)], m_pin[np.ix_(pin_index, pin_index)]
        # Tolerance as in test_compare_engines_agree.
        assert relative_difference(m_mj, m_pin) < 1e-9
        assert_allclose(m_mj, m_mj.T, rtol=0, atol=1e-12 * np.abs(m_mj).max())
        assert np.linalg.eigvalsh(m_mj).min() > 0.0

        # The mass matrix from its definition, sum_b m_b Jp^T Jp + Jr^T I_b Jr, with each
        # body's COM Jacobians and world inertia from MuJoCo's kinematics (not its CRB).
        m_def = np.zeros((mj.nv, mj.nv))
        jacp, jacr = np.zeros((3, mj.nv)), np.zeros((3, mj.nv))
        for b in range(1, mj.nbody):
            mujoco.mj_jacBodyCom(mj, d_mj, jacp, jacr, b)
            rot = d_mj.ximat[b].reshape(3, 3)
            inertia = rot @ np.diag(mj.body_inertia[b]) @ rot.T
            m_def += mj.body_mass[b] * jacp.T @ jacp + jacr.T @ inertia @ jacr
        assert relative_difference(m_def[np.ix_(mj_index, mj_index)], m_mj) < 1e-9

        bias_pin = pin.rnea(pm, d_pin, q_pin, v_pin, np.zeros(pm.nv))[pin_index]
        assert relative_difference(d_mj.qfrc_bias[mj_index], bias_pin) < 1e-9
        com_pin = pin.centerOfMass(pm, d_pin, q_pin)
        assert relative_difference(d_mj.subtree_com[0], com_pin) < 1e-9


# --------------------------------------------------------------------------------------------
# 3. Geometry against the BVH skeleton
# --------------------------------------------------------------------------------------------


def bvh_points(poser: Poser, rest: bool) -> dict[str, np.ndarray]:
    """World positions (F, 3), model axes, metres, of the BVH points named in BVH_POINTS."""
    pos, _ = forward_kinematics(poser.motion, rest=rest)
    a = file_to_model_axes("+y", POSER.forward_axis)
    return {
        point: CM * np.einsum("ij,fj->fi", a, pos[:, poser.motion.index(name)])
        for point, name in BVH_POINTS.items()
    }


def test_rest_pose_sites_reproduce_the_skeleton(poser, tmp_path):
    m = write_model(tmp_path, "male", make_geometry("skeleton", "male", poser.track.skeleton))
    rest = {k: v[0] for k, v in bvh_points(poser, rest=True).items()}
    mid_hip = 0.5 * (rest["left_hip"] + rest["right_hip"])
    names = [site_name(p) for p in BVH_POINTS] + ["pelvis_origin"]
    sites = site_positions(m, np.zeros(N_COORD), names)
    # Offsets are whole centimetres, so the model file holds them exactly and only float64
    # rounding of sums of a few terms remains (~1e-16 m).
    assert_allclose(sites["pelvis_origin"], 0.0, atol=1e-12)
    trunk_and_legs = [p for p in BVH_POINTS if p not in ARM_JOINTS and "hand" not in p]
    assert "left_shoulder" in trunk_and_legs and "head_end" in trunk_and_legs
    for point in trunk_and_legs:
        assert_allclose(sites[site_name(point)], rest[point] - mid_hip, atol=1e-12, err_msg=point)
    # The T-pose arms of the file hang in the model's rest pose: same lengths, pointing down.
    for side in cv.SIDES:
        chain = [f"{side}_shoulder", f"{side}_elbow", f"{side}_wrist", f"{side}_hand_end"]
        for proximal, distal in zip(chain[:-1], chain[1:], strict=True):
            length = np.linalg.norm(rest[distal] - rest[proximal])
            down = sites[site_name(distal)] - sites[site_name(proximal)]
            assert_allclose(down, [0.0, 0.0, -length], atol=1e-12, err_msg=distal)
    assert_allclose(np.linalg.norm(rest["left_elbow"] - rest["left_shoulder"]), 0.29, rtol=1e-12)


@pytest.mark.parametrize("frame", [1, 2, 3], ids=["known_rotations", "random_1", "random_2"])
def test_imported_coordinates_put_the_model_on_the_bvh_joints(poser, frame, tmp_path):
    m = write_model(tmp_path, "male", make_geometry("skeleton", "male", poser.track.skeleton))
    q = poser.track.data[coordinate_columns()].to_numpy()[frame]
    if frame == 1:  # the clinical meaning of the known frame (see test_bvh_import.KNOWN)
        deg = dict(zip(cv.COORDINATES, np.rad2deg(q), strict=True))
        assert deg["left_knee_flexion"] == pytest.approx(30.0, abs=1e-9)
        assert deg["left_hip_flexion"] == pytest.approx(40.0, abs=1e-9)
        assert deg["right_knee_valgus"] == pytest.approx(-10.0, abs=1e-9)
        assert deg["pelvis_rotation"] == pytest.approx(30.0, abs=1e-9)
    target = {k: v[frame] for k, v in bvh_points(poser, rest=False).items()}
    sites = site_positions(m, q, [site_name(p) for p in BVH_POINTS] + ["pelvis_origin"])
    # Angles are recovered from rotation matrices by arcsin/arctan2 away from gimbal lock
    # (~1e-15 rad) and the chain is < 2 m long, so errors are ~1e-15 m; 1e-9 m still fails
    # any sign or axis error by many orders of magnitude. The BVH text's 8 decimals are the
    # same for both sides (both read the parsed file).
    assert_allclose(
        sites["pelvis_origin"], 0.5 * (target["left_hip"] + target["right_hip"]), atol=1e-9
    )
    for point in BVH_POINTS:
        assert_allclose(sites[site_name(point)], target[point], atol=1e-9, err_msg=point)


# --------------------------------------------------------------------------------------------
# 4. Centre-of-mass kinematics
# --------------------------------------------------------------------------------------------


def com_frame(m: Model, time_s, q, v, a) -> dict[str, np.ndarray]:
    df = com.com_kinematics(m.pm, m.cmap, m.body_joint, np.asarray(time_s), q, v, a)
    assert list(df.columns) == com.com_columns()
    out = {}
    for key, suffix in (("G", "m"), ("vG", "m_s"), ("aG", "m_s2")):
        out[key] = df[[f"com_{x}_{suffix}" for x in "xyz"]].to_numpy()
    out["H"] = df[[f"angular_momentum_{x}_kg_m2_s" for x in "xyz"]].to_numpy()
    out["dH"] = df[[f"angular_momentum_rate_{x}_Nm" for x in "xyz"]].to_numpy()
    out["segments"] = np.stack(
        [df[[f"{s}_com_{x}_m" for x in "xyz"]].to_numpy() for s in cv.SEGMENTS], axis=1
    )
    return out


def mujoco_mass_properties(m: Model, q: np.ndarray):
    """Whole-body COM, segment COMs (16, 3) and the whole-body inertia about the vertical
    through the COM, from MuJoCo's body poses and the file's inertials."""
    mj = m.mj
    d = mujoco.MjData(mj)
    d.qpos[:] = m.cmap.to_mujoco(q)
    mujoco.mj_kinematics(mj, d)
    masses = mj.body_mass[1:]
    centres = d.xipos[1:].copy()
    g = masses @ centres / masses.sum()
    izz = 0.0
    for b in range(1, mj.nbody):
        rot = d.ximat[b].reshape(3, 3)
        world_inertia = rot @ np.diag(mj.body_inertia[b]) @ rot.T
        r = d.xipos[b] - g
        izz += world_inertia[2, 2] + mj.body_mass[b] * (r[0] ** 2 + r[1] ** 2)
    segments = np.stack([d.body(s).xipos for s in cv.SEGMENTS])
    return g, segments, izz


def test_static_pose_has_no_com_motion_and_no_angular_momentum(skeleton_model):
    rng = np.random.default_rng(21)
    q = rng.uniform(-1.0, 1.0, (4, N_COORD))
    zero = np.zeros_like(q)
    out = com_frame(skeleton_model, np.arange(4) * 0.01, q, zero, zero)
    # With v = a = 0 every term is a product with exact zeros: the results are 0 up to signed
    # zeros; 1e-12 allows for nothing but rounding.
    for key in ("vG", "aG", "H", "dH"):
        assert_allclose(out[key], 0.0, atol=1e-12, err_msg=key)
    for k in range(4):
        g, segments, _ = mujoco_mass_properties(skeleton_model, q[k])
        # Positions ~1 m computed by two engines: rounding ~1e-15 m.
        assert_allclose(out["G"][k], g, atol=1e-12)
        assert_allclose(out["segments"][k], segments, atol=1e-12)


def test_pure_translation_moves_the_com_at_that_velocity(skeleton_model):
    rng = np.random.default_rng(22)
    u = np.array([1.3, -0.7, 0.4])  # m/s
    t = np.linspace(0.0, 0.5, 6)
    q = np.tile(rng.uniform(-1.0, 1.0, N_COORD), (len(t), 1))
    q[:, :3] += np.outer(t, u)
    v = np.zeros_like(q)
    v[:, :3] = u
    out = com_frame(skeleton_model, t, q, v, np.zeros_like(q))
    # v_G = J_G v with J_G's translation block the identity: rounding ~1e-16 m/s; the rest is
    # exactly zero (Jdot_G v vanishes for a translation) up to rounding.
    assert_allclose(out["vG"], np.tile(u, (len(t), 1)), rtol=0, atol=1e-12)
    assert_allclose(out["aG"], 0.0, atol=1e-12)
    # A translating rigid body has no angular momentum about its COM.
    assert_allclose(out["H"], 0.0, atol=1e-12)
    assert_allclose(out["dH"], 0.0, atol=1e-12)
    assert_allclose(out["G"] - out["G"][0], np.outer(t, u), atol=1e-12)


def test_rigid_rotation_about_vertical_gives_centripetal_acceleration(skeleton_model):
    rng = np.random.default_rng(23)
    w = 2.5  # rad/s about world z
    t = np.linspace(0.0, 1.0, 9)
    k_rot = cv.COORDINATES.index("pelvis_rotation")
    q0 = rng.uniform(-1.0, 1.0, N_COORD)
    q0[cv.COORDINATES.index("pelvis_x")] = q0[cv.COORDINATES.index("pelvis_y")] = 0.0
    q = np.tile(q0, (len(t), 1))
    q[:, k_rot] = q0[k_rot] + w * t
    v = np.zeros_like(q)
    v[:, k_rot] = w
    out = com_frame(skeleton_model, t, q, v, np.zeros_like(q))
    omega = np.array([0.0, 0.0, w])
    for k in range(len(t)):
        g, _, izz = mujoco_mass_properties(skeleton_model, q[k])
        # Horizontal offset from the axis ~0.3 m, w^2 ~ 6: accelerations ~2 m/s^2 computed to
        # ~1e-15 relative; 1e-12 m/s^2 (and 1e-12 relative below) is rounding margin only.
        assert_allclose(out["G"][k], g, atol=1e-12)
        assert_allclose(out["vG"][k], np.cross(omega, g), atol=1e-12)
        assert_allclose(out["aG"][k, :2], -(w**2) * g[:2], atol=1e-12)
        assert abs(out["aG"][k, 2]) < 1e-12
        h = out["H"][k]
        assert h[2] == pytest.approx(w * izz, rel=1e-12)
        # Constant angular velocity of a rigid body: dH_G/dt = omega x H_G (z component 0).
        scale = np.abs(h).max() * w
        assert_allclose(out["dH"][k], np.cross(omega, h), rtol=0, atol=1e-12 * scale)
    # The whole-body moment of inertia does not change under a rotation about the vertical.
    assert np.ptp(out["H"][:, 2]) < 1e-12 * abs(out["H"][0, 2])


def _sinusoids(rng: np.random.Generator):
    amplitude = rng.uniform(0.05, 0.3, (2, N_COORD))
    amplitude[:, :3] *= 0.3  # root translations in m
    omega = 2 * np.pi * rng.uniform(0.5, 2.0, (2, N_COORD))
    phase = rng.uniform(0.0, 2 * np.pi, (2, N_COORD))
    q0 = rng.uniform(-0.5, 0.5, N_COORD)

    def trajectory(t):
        arg = omega * np.asarray(t, float)[:, None, None] + phase
        q = q0 + (amplitude * np.sin(arg)).sum(axis=1)
        v = (amplitude * omega * np.cos(arg)).sum(axis=1)
        a = (-amplitude * omega**2 * np.sin(arg)).sum(axis=1)
        return q, v, a

    return trajectory


def test_com_derivatives_match_finite_differences(skeleton_model):
    trajectory = _sinusoids(np.random.default_rng(24))
    t = np.linspace(0.1, 0.9, 9)
    h = 1e-3  # s
    out = com_frame(skeleton_model, t, *trajectory(t))
    shifted = {
        k: com_frame(skeleton_model, t + k * h, *trajectory(t + k * h)) for k in (-2, -1, 1, 2)
    }
    shifted[0] = out
    # COM positions from MuJoCo, independently of Pinocchio's.
    g = {}
    for k in (-2, -1, 0, 1, 2):
        q_k = trajectory(t + k * h)[0]
        g[k] = np.stack([mujoco_mass_properties(skeleton_model, q)[0] for q in q_k])
    assert_allclose(out["G"], g[0], atol=1e-12)
    # Five-point stencils: the error of the second derivative is h^4/90 |G^(6)|, of the first
    # h^4/30 |G^(5)|. The coordinates oscillate at <= 2 Hz (omega <= 4 pi rad/s) on segments
    # < 1 m from the COM, so |G^(n)| <~ (4 pi)^n m: 4e-8 m/s^2 and 1e-8 m/s at h = 1 ms;
    # rounding adds (64/12) eps |G| / h^2 ~ 1e-9. Tolerances are ~20 times that, still
    # 1e-7 of the accelerations (~10 m/s^2) and velocities (~1 m/s).
    acc = (-g[2] + 16 * g[1] - 30 * g[0] + 16 * g[-1] - g[-2]) / (12 * h**2)
    vel = (-g[2] + 8 * g[1] - 8 * g[-1] + g[-2]) / (12 * h)
    assert np.abs(out["aG"]).max() > 1.0
    assert_allclose(out["aG"], acc, rtol=0, atol=1e-6)
    assert_allclose(out["vG"], vel, rtol=0, atol=2e-7)
    # Angular momentum rate against the difference of the angular momentum, same stencil:
    # |H| ~ 40 kg m^2/s, |H^(5)| <~ 40 (4 pi)^5 -> h^4/30 |H^(5)| ~ 4e-7 Nm at h = 1 ms
    # (7e-7 seen: harmonics); 1e-5 Nm is still 3e-8 of the rates (~400 Nm).
    hh = {k: shifted[k]["H"] for k in shifted}
    rate = (-hh[2] + 8 * hh[1] - 8 * hh[-1] + hh[-2]) / (12 * h)
    assert np.abs(out["dH"]).max() > 1.0
    assert_allclose(out["dH"], rate, rtol=0, atol=1e-5)


# --------------------------------------------------------------------------------------------
# 5. The contact variant
# --------------------------------------------------------------------------------------------


def test_contact_model_adds_floor_and_foot_spheres_only(poser, tmp_path):
    geometry = make_geometry("skeleton", "male", poser.track.skeleton)
    (tmp_path / "analysis").mkdir()
    (tmp_path / "contact").mkdir()
    plain = write_model(tmp_path / "analysis", "male", geometry)
    touch = write_model(tmp_path / "contact", "male", geometry, contact=True)
    mj = touch.mj

    # The analysis model has no collision geometry at all.
    assert not np.any(plain.mj.geom_contype) and not np.any(plain.mj.geom_conaffinity)

    floor = mj.geom("floor")
    assert floor.type[0] == mujoco.mjtGeom.mjGEOM_PLANE
    assert floor.bodyid[0] == 0
    radius = 0.02  # build_mjcf's default contact_radius_m
    for side in cv.SIDES:
        foot = mj.body(f"{side}_foot").id
        spheres = [
            g
            for g in range(mj.ngeom)
            if mj.geom_bodyid[g] == foot
            and mj.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
            and (mj.geom_contype[g] or mj.geom_conaffinity[g])
        ]
        assert len(spheres) == 4
        for point in bm.FOOT_POINTS:
            sphere = mj.geom(f"{side}_{point}_contact")
            assert sphere.id in spheres
            assert sphere.size[0] == pytest.approx(radius)
            # Each sphere touches the sole at its foot point. The file stores 10 significant
            # digits, so positions of ~0.1 m carry up to ~1e-11 m of rounding.
            assert_allclose(sphere.pos - mj.site(f"{side}_{point}").pos, [0, 0, radius], atol=1e-9)
    colliding = [g for g in range(mj.ngeom) if mj.geom_contype[g] or mj.geom_conaffinity[g]]
    assert len(colliding) == 1 + 4 * len(cv.SIDES)

    assert (mj.nq, mj.nv) == (plain.mj.nq, plain.mj.nv) == (51, 51)
    assert_allclose(mj.body_mass, plain.mj.body_mass, rtol=0, atol=0)
    rng = np.random.default_rng(31)
    q = rng.uniform(-1.0, 1.0, N_COORD)
    mass = []
    for m in (plain, touch):
        d = mujoco.MjData(m.mj)
        d.qpos[:] = m.cmap.to_mujoco(q)
        mujoco.mj_forward(m.mj, d)
        full = np.zeros((m.mj.nv, m.mj.nv))
        mujoco.mj_fullM(m.mj, d, full)
        mass.append(full[np.ix_(m.cmap.mujoco, m.cmap.mujoco)])
    # The spheres are massless and the inertials are the same text: the same matrix up to
    # rounding (~1e-16 relative).
    assert relative_difference(mass[0], mass[1]) < 1e-12

    # Standing with the soles 5 mm below the floor the spheres touch it; the analysis model,
    # in the same pose, has no contacts.
    stand = np.zeros(N_COORD)
    sole = geometry.foot_points["left_heel"][2] + geometry.joint_centres["left_ankle"][2]
    sole += geometry.joint_centres["left_knee"][2] + geometry.joint_centres["left_hip"][2]
    stand[cv.COORDINATES.index("pelvis_z")] = -sole - 0.005
    for m, n_contacts in ((plain, 0), (touch, 4 * len(cv.SIDES))):
        d = mujoco.MjData(m.mj)
        d.qpos[:] = m.cmap.to_mujoco(stand)
        mujoco.mj_forward(m.mj, d)
        assert d.ncon == n_contacts
