"""The truth body: a 16-segment body that differs from the one the analysis will build.

The analysis of a case builds its body from the cases sheet (body mass and height) through de
Leva's tables, with segment lengths from the pose file's skeleton. A real player differs from
those tables, so the truth body of a design does too (:func:`truth_body`):

* segment masses are de Leva's, each scaled by a factor drawn uniformly in
  ``1 +- mass_mismatch_percent / 100`` and the set renormalised to the body mass (the scale
  weighs the player; how the mass is distributed is unknown); principal moments of inertia
  scale with the mass;
* segment lengths are de Leva's proportions of the height, each changed by a length drawn
  uniformly in ``+- length_mismatch_m`` (the distal joint centre moves along the segment's
  axis, the segment's COM keeps its fraction of the length), and the hip centres move
  medio-laterally by up to the same amount.

The draws are seeded by the design's ``body_seed``; the factors and lengths are recorded in
the truth file's metadata. :func:`perturbed_geometry` also makes the skeleton a pose file
carries (joint-centre errors of the capture, per draw; see :mod:`.degrade`).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd
import pinocchio as pin

from .. import conventions as cv
from ..physics.bodymodel import BodyGeometry, anthropometry_table, build_mjcf, geometry_from_height
from ..physics.engines import CoordinateMap, coordinate_map, load_mujoco, load_pinocchio

#: Segments whose length (origin to distal joint) a mismatch changes.
LENGTH_SEGMENTS = (
    "pelvis",
    "middle_trunk",
    "upper_trunk",
    *(f"{side}_{seg}" for side in cv.SIDES for seg in ("thigh", "shank", "upper_arm", "forearm")),
)
_DISTAL = {
    "pelvis": "lumbar",
    "middle_trunk": "thoracic",
    "upper_trunk": "neck",
    **{
        f"{side}_{seg}": f"{side}_{joint}"
        for side in cv.SIDES
        for seg, joint in (
            ("thigh", "knee"),
            ("shank", "ankle"),
            ("upper_arm", "elbow"),
            ("forearm", "wrist"),
        )
    },
}


def perturbed_geometry(
    geometry: BodyGeometry, length_change_m: dict[str, float], hip_shift_m: dict[str, float]
) -> BodyGeometry:
    """``geometry`` with segment lengths changed by ``length_change_m`` (segment -> m, along
    the segment's axis) and the hip centres moved medio-laterally by ``hip_shift_m`` (side ->
    m, positive = outward)."""
    centres = {k: v.copy() for k, v in geometry.joint_centres.items()}
    axes = {k: v.copy() for k, v in geometry.segment_axes.items()}
    lengths = dict(geometry.lengths_m)
    for seg, change in length_change_m.items():
        joint = _DISTAL[seg]
        old = float(np.linalg.norm(centres[joint]))
        scale = (old + change) / old
        centres[joint] = centres[joint] * scale
        axes[seg] = axes[seg] * scale
        lengths[seg] = lengths[seg] * scale
    for side, shift in hip_shift_m.items():
        outward = 1.0 if side == "left" else -1.0
        centres[f"{side}_hip"] = centres[f"{side}_hip"] + np.array([0.0, outward * shift, 0.0])
    return replace(geometry, joint_centres=centres, segment_axes=axes, lengths_m=lengths)


def draw_geometry_errors(
    rng: np.random.Generator, amplitude_m: float
) -> tuple[dict[str, float], dict[str, float]]:
    """Length changes (segment -> m) and hip shifts (side -> m), uniform in +-amplitude_m."""
    lengths = {s: float(rng.uniform(-amplitude_m, amplitude_m)) for s in LENGTH_SEGMENTS}
    hips = {s: float(rng.uniform(-amplitude_m, amplitude_m)) for s in cv.SIDES}
    return lengths, hips


@dataclass(frozen=True, eq=False)
class TruthBody:
    """The truth body of a design and its Pinocchio model.

    ``mjcf``: the model file text (no contact); ``model``/``data``: Pinocchio; ``cmap``: the
    named coordinates in Pinocchio order; ``mass_factors``: segment -> mass factor;
    ``length_change_m`` and ``hip_shift_m``: the geometry's departure from de Leva's
    proportions; ``sole_frame``: side -> Pinocchio frame id of the mid-sole point (halfway
    between heel and toe, on the sole), with the foot's orientation.
    """

    geometry: BodyGeometry
    anthropometry: pd.DataFrame
    mjcf: str
    model: pin.Model
    cmap: CoordinateMap
    mass_factors: dict[str, float]
    length_change_m: dict[str, float]
    hip_shift_m: dict[str, float]
    sole_frame: dict[str, int]
    foot_frame: dict[str, int]

    @property
    def mass_kg(self) -> float:
        return float(self.anthropometry["mass_kg"].sum())

    def sole_point(self, side: str) -> np.ndarray:
        """The mid-sole point of the foot in the foot frame (3,), m."""
        g = self.geometry
        return 0.5 * (g.foot_points[f"{side}_heel"] + g.foot_points[f"{side}_toe"])


def _mismatched_masses(table: pd.DataFrame, percent: float, rng) -> tuple[pd.DataFrame, dict]:
    factors = 1.0 + rng.uniform(-percent / 100.0, percent / 100.0, len(table))
    mass = table["mass_kg"].to_numpy(float)
    factors *= mass.sum() / (mass * factors).sum()
    out = table.copy()
    out["mass_kg"] = mass * factors
    for ax in ("xx", "yy", "zz"):
        out[f"i{ax}_kg_m2"] = table[f"i{ax}_kg_m2"].to_numpy(float) * factors
    out["source"] = out["source"] + f"; truth body: masses scaled by up to {percent:g} %"
    return out, dict(zip(table["segment"], factors.tolist(), strict=True))


def truth_body(
    *,
    body_mass_kg: float,
    height_m: float,
    sex: str,
    mass_mismatch_percent: float,
    length_mismatch_m: float,
    seed: int,
    name: str,
) -> TruthBody:
    """Build the truth body (see the module docstring)."""
    rng = np.random.default_rng([int(seed), 104729])
    lengths, hips = draw_geometry_errors(rng, length_mismatch_m)
    geometry = perturbed_geometry(geometry_from_height(height_m, sex), lengths, hips)
    table = anthropometry_table(body_mass_kg, height_m, sex, geometry)
    table, factors = _mismatched_masses(table, mass_mismatch_percent, rng)
    mjcf = build_mjcf(table, geometry, model_name=f"truth_{name}", contact=False)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "truth_model.xml"
        path.write_text(mjcf)
        model = load_pinocchio(path)
        cmap = coordinate_map(load_mujoco(path), model)
    sole, foot = {}, {}
    for side in cv.SIDES:
        fid = model.getFrameId(f"{side}_foot")
        parent = model.frames[fid]
        mid = 0.5 * (geometry.foot_points[f"{side}_heel"] + geometry.foot_points[f"{side}_toe"])
        placement = parent.placement * pin.SE3(np.eye(3), mid)
        frame = pin.Frame(
            f"{side}_mid_sole", parent.parentJoint, fid, placement, pin.FrameType.OP_FRAME
        )
        sole[side] = model.addFrame(frame)
        foot[side] = fid
    return TruthBody(geometry, table, mjcf, model, cmap, factors, lengths, hips, sole, foot)
