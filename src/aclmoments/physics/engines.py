"""Loading the model in MuJoCo and Pinocchio, and mapping coordinates between them by name.

Both engines read the same MJCF file. Every MuJoCo joint of the model is a one-degree-of-freedom
hinge or slide named after its coordinate (``right_knee_flexion``...), so qpos and qvel share
indices. Pinocchio's MJCF parser merges the joints of one body into a composite joint named
``Composite_<first joint>`` that keeps their order. The engines also order bodies differently
from :data:`aclmoments.conventions.COORDINATES`, hence :class:`CoordinateMap`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from .. import conventions as cv


@dataclass(frozen=True)
class CoordinateMap:
    """Indices of the named coordinates (in :data:`cv.COORDINATES` order) in both engines.

    ``mujoco[k]`` is the qpos (= qvel) index of coordinate k, ``pinocchio[k]`` its index in
    Pinocchio's q (= v, all joints having one degree of freedom).
    """

    names: tuple[str, ...]
    mujoco: np.ndarray
    pinocchio: np.ndarray

    def to_mujoco(self, named: np.ndarray) -> np.ndarray:
        """(..., n) in named order -> (..., nq) in MuJoCo order."""
        named = np.asarray(named, float)
        out = np.zeros(named.shape[:-1] + (len(self.names),))
        out[..., self.mujoco] = named
        return out

    def to_pinocchio(self, named: np.ndarray) -> np.ndarray:
        """(..., n) in named order -> (..., nq) in Pinocchio order."""
        named = np.asarray(named, float)
        out = np.zeros(named.shape[:-1] + (len(self.names),))
        out[..., self.pinocchio] = named
        return out

    def from_mujoco(self, values: np.ndarray) -> np.ndarray:
        return np.asarray(values)[..., self.mujoco]

    def from_pinocchio(self, values: np.ndarray) -> np.ndarray:
        return np.asarray(values)[..., self.pinocchio]

    def mujoco_to_pinocchio(self, values: np.ndarray) -> np.ndarray:
        return self.to_pinocchio(self.from_mujoco(values))

    def pinocchio_to_mujoco(self, values: np.ndarray) -> np.ndarray:
        return self.to_mujoco(self.from_pinocchio(values))


def load_mujoco(path: str | Path) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(path))


def load_pinocchio(path: str | Path) -> pin.Model:
    return pin.buildModelFromMJCF(str(path))


def coordinate_map(
    mj: mujoco.MjModel, pm: pin.Model, names: tuple[str, ...] = cv.COORDINATES
) -> CoordinateMap:
    """Build the map; raises ValueError if the two models do not have the same joints."""
    if mj.nq != mj.nv or pm.nq != pm.nv or mj.nq != pm.nq or mj.nq != len(names):
        raise ValueError(
            f"models differ: MuJoCo nq={mj.nq} nv={mj.nv}, Pinocchio nq={pm.nq} nv={pm.nv}, "
            f"{len(names)} named coordinates"
        )
    mj_index = {}
    for j in range(mj.njnt):
        if int(mj.jnt_type[j]) not in (
            int(mujoco.mjtJoint.mjJNT_HINGE),
            int(mujoco.mjtJoint.mjJNT_SLIDE),
        ):
            raise ValueError(f"MuJoCo joint {mj.joint(j).name!r} is not a hinge or slide")
        mj_index[mj.joint(j).name] = int(mj.jnt_qposadr[j])
    pin_index = {}
    for j in range(1, pm.njoints):
        name = pm.names[j]
        first = name.removeprefix("Composite_")
        body = mj.jnt_bodyid[mj.joint(first).id]
        members = [
            mj.joint(int(mj.body_jntadr[body]) + k).name for k in range(int(mj.body_jntnum[body]))
        ]
        if pm.joints[j].nq != len(members):
            raise ValueError(
                f"Pinocchio joint {name!r} has {pm.joints[j].nq} coordinates, the "
                f"MuJoCo body has {len(members)}"
            )
        for k, member in enumerate(members):
            pin_index[member] = pm.joints[j].idx_q + k
    missing = [n for n in names if n not in mj_index or n not in pin_index]
    if missing:
        raise ValueError(f"coordinates missing from the model: {missing}")
    return CoordinateMap(
        names=tuple(names),
        mujoco=np.array([mj_index[n] for n in names]),
        pinocchio=np.array([pin_index[n] for n in names]),
    )


def load_model(path: str | Path) -> tuple[mujoco.MjModel, pin.Model, CoordinateMap]:
    """The model file in both engines and the map of coordinates between them."""
    mj, pm = load_mujoco(path), load_pinocchio(path)
    return mj, pm, coordinate_map(mj, pm)


def load_model_text(text: str) -> tuple[mujoco.MjModel, pin.Model, CoordinateMap]:
    """:func:`load_model` of an MJCF text (Pinocchio parses MJCF from files only, so the text
    passes through a private temporary file)."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "model.xml"
        path.write_text(text)
        return load_model(path)


def pinocchio_body_joints(mj: mujoco.MjModel, pm: pin.Model) -> dict[str, int]:
    """MuJoCo body name -> index of the Pinocchio joint that moves it."""
    out = {}
    for j in range(1, pm.njoints):
        first = pm.names[j].removeprefix("Composite_")
        out[mj.body(int(mj.jnt_bodyid[mj.joint(first).id])).name] = j
    return out


def mujoco_dynamics(
    mj: mujoco.MjModel, q: np.ndarray, v: np.ndarray, data: mujoco.MjData | None = None
) -> dict[str, np.ndarray]:
    """Mass matrix, bias forces, whole-body COM and its Jacobian from MuJoCo (MuJoCo order)."""
    d = data or mujoco.MjData(mj)
    d.qpos[:] = q
    d.qvel[:] = v
    mujoco.mj_forward(mj, d)
    mass = np.zeros((mj.nv, mj.nv))
    mujoco.mj_fullM(mj, d, mass)
    jac = np.zeros((3, mj.nv))
    mujoco.mj_jacSubtreeCom(mj, d, jac, 0)
    return {"M": mass, "bias": d.qfrc_bias.copy(), "com": d.subtree_com[0].copy(), "Jcom": jac}


def pinocchio_dynamics(
    pm: pin.Model, q: np.ndarray, v: np.ndarray, data: pin.Data | None = None
) -> dict[str, np.ndarray]:
    """The same quantities from Pinocchio (Pinocchio order)."""
    d = data or pm.createData()
    mass = pin.crba(pm, d, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    bias = pin.rnea(pm, d, q, v, np.zeros(pm.nv))
    com = pin.centerOfMass(pm, d, q).copy()
    jac = pin.jacobianCenterOfMass(pm, d, q).copy()
    return {"M": mass, "bias": bias, "com": com, "Jcom": jac}


def compare_engines(
    mj: mujoco.MjModel, pm: pin.Model, cmap: CoordinateMap, *, n_states: int = 20, seed: int = 0
) -> dict[str, float]:
    """Largest relative difference of M, bias forces, COM and COM Jacobian at random states.

    Differences are relative to the largest entry of each quantity (so that zero entries do not
    blow up the ratio). Coordinates are uniform in +-1 (m or rad), velocities in +-2 per s.
    """
    rng = np.random.default_rng(seed)
    worst = {"M": 0.0, "bias": 0.0, "com": 0.0, "Jcom": 0.0}
    d_mj, d_pin = mujoco.MjData(mj), pm.createData()
    n = len(cmap.names)
    for _ in range(n_states):
        q, v = rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)
        a = mujoco_dynamics(mj, cmap.to_mujoco(q), cmap.to_mujoco(v), d_mj)
        b = pinocchio_dynamics(pm, cmap.to_pinocchio(q), cmap.to_pinocchio(v), d_pin)
        perm_mj, perm_pin = cmap.mujoco, cmap.pinocchio
        pairs = {
            "M": (a["M"][np.ix_(perm_mj, perm_mj)], b["M"][np.ix_(perm_pin, perm_pin)]),
            "bias": (a["bias"][perm_mj], b["bias"][perm_pin]),
            "com": (a["com"], b["com"]),
            "Jcom": (a["Jcom"][:, perm_mj], b["Jcom"][:, perm_pin]),
        }
        for key, (x, y) in pairs.items():
            scale = max(np.abs(x).max(), np.abs(y).max(), 1e-300)
            worst[key] = max(worst[key], float(np.abs(x - y).max() / scale))
    return worst


def site_and_body_trajectories(
    mj: mujoco.MjModel,
    cmap: CoordinateMap,
    q: np.ndarray,
    sites: tuple[str, ...] = (),
    bodies: tuple[str, ...] = (),
) -> tuple[dict[str, np.ndarray], dict[str, tuple]]:
    """World positions (N, 3) of ``sites``, and (position (N, 3), rotation (N, 3, 3)) of the
    frames of ``bodies``, over the named coordinates ``q`` (N, n)."""
    d = mujoco.MjData(mj)
    n = len(q)
    site_ids = [mj.site(s).id for s in sites]
    body_ids = [mj.body(b).id for b in bodies]
    site_pos = np.empty((len(sites), n, 3))
    body_pos = np.empty((len(bodies), n, 3))
    body_rot = np.empty((len(bodies), n, 3, 3))
    qpos = cmap.to_mujoco(q)
    for k in range(n):
        d.qpos[:] = qpos[k]
        mujoco.mj_kinematics(mj, d)
        for i, sid in enumerate(site_ids):
            site_pos[i, k] = d.site_xpos[sid]
        for i, bid in enumerate(body_ids):
            body_pos[i, k] = d.xpos[bid]
            body_rot[i, k] = d.xmat[bid].reshape(3, 3)
    return (
        {s: site_pos[i] for i, s in enumerate(sites)},
        {b: (body_pos[i], body_rot[i]) for i, b in enumerate(bodies)},
    )


def sites_at(
    mj: mujoco.MjModel, cmap: CoordinateMap, time_s: np.ndarray, q: np.ndarray, times_s
) -> list[dict[str, np.ndarray]]:
    """World positions of every site of the model at the given instants (nearest sample of
    the named coordinates ``q`` (N, n) at ``time_s`` (N,)): one dict site -> (3,) per instant."""
    t = np.asarray(time_s, float)
    picked = np.asarray(q)[[int(abs(t - when).argmin()) for when in times_s]]
    names = tuple(mj.site(i).name for i in range(mj.nsite))
    sites, _ = site_and_body_trajectories(mj, cmap, picked, sites=names)
    return [{name: sites[name][k] for name in names} for k in range(len(times_s))]
