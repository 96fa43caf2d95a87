"""The 16-segment body model: geometry, anthropometry, and its MJCF file.

Geometry
    Joint centres are expressed in the parent segment's frame in the upright rest pose (all
    segment frames aligned with the world: x anterior, y left, z up), so that at q = 0 the model
    stands in the skeleton's rest pose as re-posed by the import (see
    :mod:`aclmoments.formats.pose`).
    With a skeleton (BVH cases) they are the skeleton's; without one (CSV cases) they come from
    body height: de Leva's length proportions along the segment axes, hip joint centres
    ``HIP_HALF_WIDTH_PER_HEIGHT * H`` either side of the mid-hip point, shoulder joint centres
    ``SHOULDER_HALF_WIDTH_PER_HEIGHT * H`` either side, at the top of the upper trunk.

Foot
    The sole lies ``ANKLE_HEIGHT_PER_HEIGHT * H`` below the ankle joint centre (Winter's
    anthropometric proportion, 0.039 H), or lower if the skeleton's toe points are lower. The
    toe point is the skeleton's toe tip projected onto the sole; the heel lies ``heel_offset``
    behind the ankle, with ``heel_offset = HEEL_OFFSET_FRACTION * foot length`` and the foot
    length (de Leva's HEEL-TTIP) ``= toe x / (1 - HEEL_OFFSET_FRACTION)``; the medial and
    lateral forefoot points lie at the toe base (or at 0.75 of the toe tip's x) and half the
    foot breadth (``FOOT_BREADTH_PER_HEIGHT * H``) either side. These four points are sites of
    the model, for contact detection and the centre of pressure.

Inertia
    Masses, centre-of-mass positions and principal moments of inertia come from de Leva (1996)
    (:mod:`aclmoments.physics.anthropometry`). The centre of mass lies on the line from the
    segment's
    origin to its distal point (for the pelvis: towards the lumbar joint, for the foot: along
    the heel-toe line), and the principal axes are the segment axes.

Visual solids
    Hanavan-style solids for pictures only (no mass, no contact): an ellipsoid for the head,
    ellipsoids for the three trunk parts, capsules for the limbs, spheres for the hands and a
    box for each foot. Their radii give each solid the segment's mass at a density of
    ``DENSITY_KG_M3``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..conventions import SEGMENT_DISTAL_POINT
from ..defaults import configured
from .anthropometry import HEEL_OFFSET_FRACTION, segment_parameters

ANKLE_HEIGHT_PER_HEIGHT = 0.039
FOOT_BREADTH_PER_HEIGHT = 0.055
HIP_HALF_WIDTH_PER_HEIGHT = 0.05
SHOULDER_HALF_WIDTH_PER_HEIGHT = 0.105
DENSITY_KG_M3 = 1050.0
FOOT_POINTS = ("heel", "toe", "forefoot_medial", "forefoot_lateral")
TRUNK = ("pelvis", "middle_trunk", "upper_trunk", "head")

#: Segment -> joint at its distal end (the segment's long axis points to it).
_DISTAL_JOINT = {
    "pelvis": "lumbar",
    **{seg: p for seg, p in SEGMENT_DISTAL_POINT.items() if p in cv.JOINTS},
}


@dataclass(frozen=True)
class BodyGeometry:
    """Rest-pose geometry of the model, every vector in metres in a segment frame.

    ``joint_centres``: joint -> position in its parent segment's frame. ``segment_axes``:
    segment -> vector from its origin to its distal end. ``foot_points``: ``{side}_{point}``
    -> position in the foot's frame. ``lengths_m`` (de Leva's definitions, foot heel-to-toe)
    and ``length_source`` per segment.
    """

    joint_centres: dict[str, np.ndarray]
    segment_axes: dict[str, np.ndarray]
    foot_points: dict[str, np.ndarray]
    lengths_m: dict[str, float]
    length_source: dict[str, str]
    heel_offset_m: dict[str, float]


def _foot(side: str, toe_tip: np.ndarray, toe_base: np.ndarray | None, height_m: float):
    sole_z = min(-ANKLE_HEIGHT_PER_HEIGHT * height_m, float(toe_tip[2]))
    if toe_base is not None:
        sole_z = min(sole_z, float(toe_base[2]))
    length = float(toe_tip[0]) / (1.0 - HEEL_OFFSET_FRACTION)
    heel_offset = HEEL_OFFSET_FRACTION * length
    base = toe_base if toe_base is not None else 0.75 * np.asarray(toe_tip)
    half_breadth = 0.5 * FOOT_BREADTH_PER_HEIGHT * height_m
    medial = -1.0 if side == "left" else 1.0
    points = {
        f"{side}_heel": np.array([-heel_offset, 0.0, sole_z]),
        f"{side}_toe": np.array([toe_tip[0], toe_tip[1], sole_z]),
        f"{side}_forefoot_medial": np.array([base[0], base[1] + medial * half_breadth, sole_z]),
        f"{side}_forefoot_lateral": np.array([base[0], base[1] - medial * half_breadth, sole_z]),
    }
    axis = points[f"{side}_toe"] - points[f"{side}_heel"]
    return points, length, heel_offset, axis


def geometry_from_skeleton(skeleton: dict, height_m: float) -> BodyGeometry:
    """Geometry from the skeleton block of pose.parquet's metadata (BVH cases)."""
    centres = {j: np.array(skeleton["joint_centres"][j]["position_m"], float) for j in cv.JOINTS}
    landmarks = {k: np.array(v["position_m"], float) for k, v in skeleton["landmarks"].items()}
    lengths = dict(skeleton["segment_lengths_m"])
    axes = {seg: centres[j] for seg, j in _DISTAL_JOINT.items()}
    # The distal joint of a segment lies in the child's parent frame: the segment's own frame.
    axes["head"] = landmarks["head_vertex"]
    feet = {}
    heel = {}
    for side in cv.SIDES:
        axes[f"{side}_hand"] = landmarks[f"{side}_hand_tip"]
        points, length, offset, axis = _foot(
            side, landmarks[f"{side}_toe_tip"], landmarks.get(f"{side}_toe_base"), height_m
        )
        feet.update(points)
        lengths[f"{side}_foot"] = length
        heel[side] = offset
        axes[f"{side}_foot"] = axis
    return BodyGeometry(centres, axes, feet, lengths, {s: "skeleton" for s in lengths}, heel)


def geometry_from_height(height_m: float, sex: str) -> BodyGeometry:
    """Geometry from body height alone (de Leva's proportions; CSV cases)."""
    table = segment_parameters(70.0, height_m, sex).set_index("segment")
    length = table["length_m"].to_dict()
    up = np.array([0.0, 0.0, 1.0])
    centres = {
        "lumbar": length["pelvis"] * up,
        "thoracic": length["middle_trunk"] * up,
        "neck": length["upper_trunk"] * up,
    }
    axes = {
        "pelvis": centres["lumbar"],
        "middle_trunk": centres["thoracic"],
        "upper_trunk": centres["neck"],
        "head": length["head"] * up,
    }
    feet = {}
    heel = {}
    for side in cv.SIDES:
        s = 1.0 if side == "left" else -1.0
        centres[f"{side}_hip"] = np.array([0.0, s * HIP_HALF_WIDTH_PER_HEIGHT * height_m, 0.0])
        centres[f"{side}_shoulder"] = np.array(
            [0.0, s * SHOULDER_HALF_WIDTH_PER_HEIGHT * height_m, length["upper_trunk"]]
        )
        for joint, seg in (
            ("knee", "thigh"),
            ("ankle", "shank"),
            ("elbow", "upper_arm"),
            ("wrist", "forearm"),
        ):
            centres[f"{side}_{joint}"] = -length[f"{side}_{seg}"] * up
            axes[f"{side}_{seg}"] = centres[f"{side}_{joint}"]
        axes[f"{side}_hand"] = -length[f"{side}_hand"] * up
        foot_length = length[f"{side}_foot"]
        toe = np.array(
            [(1.0 - HEEL_OFFSET_FRACTION) * foot_length, 0.0, -ANKLE_HEIGHT_PER_HEIGHT * height_m]
        )
        points, _, offset, axis = _foot(side, toe, None, height_m)
        feet.update(points)
        heel[side] = offset
        axes[f"{side}_foot"] = axis
    return BodyGeometry(centres, axes, feet, length, {s: "height_proportion" for s in length}, heel)


def anthropometry_table(
    mass_kg: float, height_m: float, sex: str, geometry: BodyGeometry
) -> pd.DataFrame:
    """de Leva's parameters on the case's geometry: one row per segment (see the module doc).

    Columns: segment, parent, de_leva_segment, mass_kg, length_m, com_{x,y,z}_m (segment
    frame, from the segment origin), i{xx,yy,zz}_kg_m2 (principal, about the COM, segment
    axes), length_source, source.
    """
    table = segment_parameters(
        mass_kg,
        height_m,
        sex,
        segment_lengths_m={s: geometry.lengths_m[s] for s in cv.SEGMENTS},
        sources={s: geometry.length_source[s] for s in cv.SEGMENTS},
    )
    order = {seg: k for k, seg in enumerate(table["segment"])}
    coms = table[["com_x_m", "com_y_m", "com_z_m"]].to_numpy(float)
    placed = []
    for seg in cv.SEGMENTS:
        com = coms[order[seg]]
        axis = geometry.segment_axes[seg]
        if seg.endswith("_foot"):
            # de Leva's foot COM lies on the heel-toe line at a fraction of HEEL-TTIP.
            side = seg.removesuffix("_foot")
            heel = geometry.foot_points[f"{side}_heel"]
            frac = (com[0] + geometry.heel_offset_m[side]) / geometry.lengths_m[seg]
            com = heel + frac * axis
        else:
            com = np.linalg.norm(com) * axis / np.linalg.norm(axis)
        placed.append(com + 0.0)
    out = table.iloc[[order[seg] for seg in cv.SEGMENTS]].reset_index(drop=True)
    out[["com_x_m", "com_y_m", "com_z_m"]] = np.array(placed)
    return out


# --------------------------------------------------------------------------------------------
# MJCF
# --------------------------------------------------------------------------------------------


def _fmt(values) -> str:
    return " ".join(f"{float(v):.17g}" for v in np.atleast_1d(values))


def solid_shape(seg: str, mass: float, axis: np.ndarray, geometry: BodyGeometry) -> dict:
    """The Hanavan-style solid of a segment: MJCF geom attributes and its inertia.

    Limbs are cylinders (drawn as capsules) of the segment's length whose radius gives the
    segment's mass at ``DENSITY_KG_M3``; the head and trunk parts ellipsoids of the same volume
    (width 1.5 times depth for the trunk, 0.85 for the head); hands spheres of the same volume;
    feet boxes spanning heel to toe, the forefoot breadth and the ankle height. ``inertia``
    (3,): principal moments of a uniform solid of the segment's mass about its own centre,
    along the segment axes (kg m^2); for the tilted pelvis axis and the toe-out of the foot the
    small rotation of the solid is neglected.
    """
    length = float(np.linalg.norm(axis))
    radius = float(np.sqrt(mass / (DENSITY_KG_M3 * np.pi * max(length, 1e-3))))
    if seg.endswith("_foot"):
        side = seg.removesuffix("_foot")
        heel, toe = geometry.foot_points[f"{side}_heel"], geometry.foot_points[f"{side}_toe"]
        medial = geometry.foot_points[f"{side}_forefoot_medial"]
        lateral = geometry.foot_points[f"{side}_forefoot_lateral"]
        half = np.array(
            [0.5 * np.linalg.norm(toe - heel), 0.5 * abs(medial[1] - lateral[1]), -0.5 * heel[2]]
        )
        yaw = np.arctan2(*(toe - heel)[[1, 0]])
        inertia = (
            mass
            / 3.0
            * np.array(
                [
                    half[1] ** 2 + half[2] ** 2,
                    half[0] ** 2 + half[2] ** 2,
                    half[0] ** 2 + half[1] ** 2,
                ]
            )
        )
        return {
            "attrs": {
                "type": "box",
                "pos": _fmt(0.5 * (heel + toe) + np.array([0.0, 0.0, half[2]])),
                "size": _fmt(half),
                "euler": _fmt([0, 0, yaw]),
                "rgba": "0.3 0.3 0.35 1",
            },
            "inertia": inertia,
        }
    if seg.endswith("_hand"):
        r = (3 * mass / (4 * np.pi * DENSITY_KG_M3)) ** (1 / 3)
        return {
            "attrs": {
                "type": "sphere",
                "size": _fmt(r),
                "pos": _fmt(0.5 * axis),
                "rgba": "0.85 0.7 0.6 1",
            },
            "inertia": np.full(3, 0.4 * mass * r**2),
        }
    if seg in TRUNK:
        ratio = 0.85 if seg == "head" else 1.5
        # (2/3) pi a b L = pi r^2 L: the ellipsoid has the cylinder's volume.
        depth = radius * np.sqrt(1.5 / ratio)
        a, b, c = depth, depth * ratio, 0.5 * length
        return {
            "attrs": {
                "type": "ellipsoid",
                "size": _fmt([a, b, c]),
                "pos": _fmt(0.5 * axis),
                "zaxis": _fmt(axis),
                "rgba": "0.55 0.6 0.75 1" if seg != "head" else "0.85 0.7 0.6 1",
            },
            "inertia": mass / 5.0 * np.array([b**2 + c**2, a**2 + c**2, a**2 + b**2]),
        }
    transverse = mass * (3 * radius**2 + length**2) / 12.0
    return {
        "attrs": {
            "type": "capsule",
            "fromto": _fmt(np.concatenate([np.zeros(3), axis])),
            "size": _fmt(min(radius, 0.3 * length)),
            "rgba": "0.55 0.6 0.75 1",
        },
        "inertia": np.array([transverse, transverse, 0.5 * mass * radius**2]),
    }


def solid_inertia_table(anthropometry: pd.DataFrame, geometry: BodyGeometry) -> pd.DataFrame:
    """de Leva's principal moments beside those of the Hanavan-style solids, per segment."""
    rows = []
    for _, row in anthropometry.iterrows():
        seg = row["segment"]
        solid = solid_shape(seg, float(row["mass_kg"]), geometry.segment_axes[seg], geometry)
        out = {"segment": seg, "mass_kg": float(row["mass_kg"]), "solid": solid["attrs"]["type"]}
        for k, ax in enumerate(("xx", "yy", "zz")):
            de_leva = float(row[f"i{ax}_kg_m2"])
            out[f"i{ax}_de_leva_kg_m2"] = de_leva
            out[f"i{ax}_solid_kg_m2"] = float(solid["inertia"][k])
            out[f"i{ax}_solid_to_de_leva"] = float(solid["inertia"][k]) / de_leva
        rows.append(out)
    return pd.DataFrame(rows)


def with_solid_inertia(anthropometry: pd.DataFrame, geometry: BodyGeometry) -> pd.DataFrame:
    """The table with the principal moments of inertia taken from the solids (masses and
    centres of mass stay de Leva's); the ``source`` column says so."""
    table = anthropometry.copy()
    solids = solid_inertia_table(anthropometry, geometry)
    for ax in ("xx", "yy", "zz"):
        table[f"i{ax}_kg_m2"] = solids[f"i{ax}_solid_kg_m2"].to_numpy()
    table["source"] = table["source"] + "; inertia from Hanavan-style solids"
    return table


def _visual_geoms(
    body: ET.Element, seg: str, mass: float, axis: np.ndarray, geometry: BodyGeometry
) -> None:
    common = {"contype": "0", "conaffinity": "0", "group": "1", "mass": "0"}
    attrs = solid_shape(seg, mass, axis, geometry)["attrs"]
    ET.SubElement(body, "geom", name=f"{seg}_solid", **attrs, **common)


def build_mjcf(
    anthropometry: pd.DataFrame,
    geometry: BodyGeometry,
    *,
    model_name: str,
    contact: bool = False,
    timestep_s: float | None = None,
    contact_friction: float | None = None,
    contact_radius_m: float | None = None,
) -> str:
    """The MJCF text of the model.

    Bodies are the segments, with explicit inertials; the root body ``pelvis`` has the slides
    ``pelvis_x/y/z`` then the hinges ``pelvis_rotation/tilt/list``; every other body has the
    three hinges of its joint in Cardan order with the per-side axes of
    :mod:`aclmoments.conventions`. Sites ``pelvis_origin`` (mid-hip), ``{joint}_centre`` at
    every joint centre, ``head_end`` and ``{side}_hand_end`` at the distal ends,
    ``{segment}_com`` at every segment COM, and ``{side}_{heel,toe,forefoot_medial,
    forefoot_lateral}`` on the soles. No joint limits. Without ``contact`` the model has no
    contact at all; with it, spheres of ``contact_radius_m`` touching the sole at the four foot
    points collide with a floor plane at z = 0.
    """
    if contact_friction is None:
        contact_friction = configured("body_model", "contact_friction")
    if contact_radius_m is None:
        contact_radius_m = configured("body_model", "contact_radius_m")
    if timestep_s is None:
        timestep_s = configured("body_model", "timestep_s")
    rows = {r["segment"]: r for r in anthropometry.to_dict("records")}
    root = ET.Element("mujoco", model=model_name)
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    ET.SubElement(
        root,
        "option",
        timestep=_fmt(timestep_s),
        gravity=_fmt(cv.GRAVITY_M_S2),
        integrator="implicitfast",
    )
    visual = ET.SubElement(root, "visual")
    ET.SubElement(
        visual, "headlight", ambient="0.6 0.6 0.6", diffuse="0.6 0.6 0.6", specular="0.1 0.1 0.1"
    )
    default = ET.SubElement(root, "default")
    ET.SubElement(default, "joint", limited="false", damping="0", armature="0")
    ET.SubElement(default, "geom", contype="0", conaffinity="0")
    ET.SubElement(default, "site", size="0.01", group="3")
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(
        world,
        "light",
        name="sun",
        directional="true",
        pos="0 0 5",
        dir="0.3 0.3 -1",
        diffuse="0.5 0.5 0.5",
    )
    if contact:
        ET.SubElement(
            world,
            "geom",
            name="floor",
            type="plane",
            size="0 0 1",
            contype="1",
            conaffinity="1",
            friction=_fmt([contact_friction, 0.005, 0.0001]),
            rgba="0.8 0.8 0.8 1",
        )
    bodies = {"world": world}
    for seg in cv.SEGMENTS:
        joint = cv.SEGMENT_PROXIMAL_JOINT[seg]
        parent = bodies[cv.SEGMENT_PARENT[seg]]
        pos = np.zeros(3) if joint is None else geometry.joint_centres[joint]
        body = ET.SubElement(parent, "body", name=seg, pos=_fmt(pos))
        bodies[seg] = body
        if joint is None:
            for name, axis in zip(cv.ROOT_TRANSLATIONS, np.eye(3), strict=True):
                ET.SubElement(body, "joint", name=name, type="slide", axis=_fmt(axis))
            for name, axis in cv.ROOT_ROTATIONS:
                ET.SubElement(body, "joint", name=name, type="hinge", axis=_fmt(axis))
        else:
            for name, axis in cv.JOINT_HINGES[joint]:
                ET.SubElement(body, "joint", name=name, type="hinge", axis=_fmt(axis))
            ET.SubElement(body, "site", name=f"{joint}_centre", pos="0 0 0")
        row = rows[seg]
        com = np.array([row["com_x_m"], row["com_y_m"], row["com_z_m"]], float)
        ET.SubElement(
            body,
            "inertial",
            pos=_fmt(com),
            mass=_fmt(row["mass_kg"]),
            diaginertia=_fmt([row["ixx_kg_m2"], row["iyy_kg_m2"], row["izz_kg_m2"]]),
        )
        ET.SubElement(body, "site", name=f"{seg}_com", pos=_fmt(com))
        if seg == "pelvis":
            ET.SubElement(body, "site", name="pelvis_origin", pos="0 0 0")
        if seg == "head" or seg.endswith("_hand"):
            ET.SubElement(body, "site", name=f"{seg}_end", pos=_fmt(geometry.segment_axes[seg]))
        _visual_geoms(body, seg, float(row["mass_kg"]), geometry.segment_axes[seg], geometry)
        if seg.endswith("_foot"):
            side = seg.removesuffix("_foot")
            for point in FOOT_POINTS:
                p = geometry.foot_points[f"{side}_{point}"]
                ET.SubElement(body, "site", name=f"{side}_{point}", pos=_fmt(p))
                if contact:
                    ET.SubElement(
                        body,
                        "geom",
                        name=f"{side}_{point}_contact",
                        type="sphere",
                        size=_fmt(contact_radius_m),
                        contype="1",
                        conaffinity="1",
                        pos=_fmt(p + np.array([0.0, 0.0, contact_radius_m])),
                        friction=_fmt([contact_friction, 0.005, 0.0001]),
                        mass="0",
                        rgba="0.9 0.2 0.2 1",
                    )
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def geometry_to_json(geometry: BodyGeometry) -> dict:
    """JSON-able form of the geometry (for Parquet metadata)."""
    return {
        "joint_centres": {k: v.tolist() for k, v in geometry.joint_centres.items()},
        "segment_axes": {k: v.tolist() for k, v in geometry.segment_axes.items()},
        "foot_points": {k: v.tolist() for k, v in geometry.foot_points.items()},
        "lengths_m": dict(geometry.lengths_m),
        "length_source": dict(geometry.length_source),
        "heel_offset_m": dict(geometry.heel_offset_m),
    }


def geometry_from_json(data: dict) -> BodyGeometry:
    """Inverse of :func:`geometry_to_json`."""
    arrays = {
        k: {n: np.asarray(v, float) for n, v in data[k].items()}
        for k in ("joint_centres", "segment_axes", "foot_points")
    }
    return BodyGeometry(
        arrays["joint_centres"],
        arrays["segment_axes"],
        arrays["foot_points"],
        dict(data["lengths_m"]),
        dict(data["length_source"]),
        dict(data["heel_offset_m"]),
    )


def case_anthropometry(
    skeleton: dict | None,
    body_mass_kg: float,
    height_m: float,
    sex: str,
    inertia_source: str,
) -> tuple[pd.DataFrame, BodyGeometry]:
    """de Leva anthropometry of one case on its geometry: the table and the geometry.

    Segment lengths and joint centres come from the pose file's ``skeleton`` (the import's
    metadata) when it has one, else from body height. ``inertia_source``: ``de_leva``, or
    ``solids`` for the moments of inertia of Hanavan-style solids of the same mass.
    """
    if skeleton:
        geometry = geometry_from_skeleton(skeleton, float(height_m))
    else:
        geometry = geometry_from_height(float(height_m), sex)
    table = anthropometry_table(float(body_mass_kg), float(height_m), sex, geometry)
    if inertia_source == "solids":
        table = with_solid_inertia(table, geometry)
    elif inertia_source != "de_leva":
        raise ValueError(f"unknown inertia source {inertia_source!r} (de_leva or solids)")
    return table, geometry


def case_models(
    table: pd.DataFrame,
    geometry: BodyGeometry,
    *,
    model_name: str,
    timestep_s: float,
    contact_friction: float,
    contact_radius_m: float,
) -> tuple[str, str]:
    """MJCF texts of the analysis model and of its foot-contact variant."""
    return (
        build_mjcf(table, geometry, model_name=model_name, timestep_s=timestep_s),
        build_mjcf(
            table,
            geometry,
            model_name=f"{model_name}_contact",
            contact=True,
            timestep_s=timestep_s,
            contact_friction=contact_friction,
            contact_radius_m=contact_radius_m,
        ),
    )


def inertia_comparison(
    geometry: BodyGeometry, body_mass_kg: float, height_m: float, sex: str
) -> pd.DataFrame:
    """One row per segment: de Leva's moments of inertia beside those of the solids."""
    de_leva = anthropometry_table(float(body_mass_kg), float(height_m), sex, geometry)
    return solid_inertia_table(de_leva, geometry)
