"""Stages 3-4 of a case: the body model (de Leva anthropometry, the MJCF of the 16-segment
model, both engines checked) and its COM kinematics."""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..formats import io
from ..physics import bodymodel, engines
from .settings import BodySettings
from .tables import StageTable

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class Body:
    """The body model of a case: its anthropometry, the MJCF texts, and both engines' models
    of the analysis MJCF (``mj``, ``pm``, coordinate map ``cmap``, segment -> Pinocchio joint
    ``joints``), total mass (kg)."""

    anthropometry: StageTable
    geometry: object
    model_xml: str
    contact_model_xml: str
    mj: object
    pm: object
    cmap: engines.CoordinateMap
    joints: dict
    mass_kg: float

    @property
    def weight_N(self) -> float:
        return self.mass_kg * cv.G_M_S2

    @classmethod
    def of_model(cls, mj, pm, cmap: engines.CoordinateMap) -> Body:
        """The body of an existing model (e.g. a case's model.xml through
        :func:`aclmoments.physics.engines.load_model`), without its anthropometry or MJCF texts."""
        joints = engines.pinocchio_body_joints(mj, pm)
        return cls(None, None, "", "", mj, pm, cmap, joints, float(sum(mj.body_mass)))


def case_body_mass_kg(case: dict, pose: StageTable) -> float:
    """The sheet's body mass, or an OpenSim case's model mass when the sheet leaves it empty."""
    from ..formats.opensim_io import body_mass_kg

    return body_mass_kg(case["body_mass_kg"], pose.extra["quality"])


def body_model(
    case: dict,
    skeleton: dict | None,
    body_mass_kg: float,
    settings: BodySettings,
    *,
    anthropometry: tuple | None = None,
) -> Body:
    """de Leva anthropometry on the case's skeleton (or body height), the MJCF of the
    16-segment model and its foot-contact variant; MuJoCo's and Pinocchio's models of it must
    agree (mass matrices, bias forces) within ``settings.model_tolerance``.
    ``anthropometry``: a (table, geometry) to build on instead (a perturbed body)."""
    cid = case["case_id"]
    if anthropometry is None:
        anthropometry = bodymodel.case_anthropometry(
            skeleton, body_mass_kg, case["height_m"], case["sex"], settings.inertia_source
        )
    table, geometry = anthropometry
    log.info(
        "case %s: 16 segments, total mass %.12g kg (body mass %s kg), lengths from %s",
        cid, float(table["mass_kg"].sum()), body_mass_kg,
        "the skeleton" if skeleton else "body height",
    )  # fmt: skip
    model, contact_model = bodymodel.case_models(
        table,
        geometry,
        model_name=cid,
        timestep_s=settings.timestep_s,
        contact_friction=settings.contact_friction,
        contact_radius_m=settings.contact_radius_m,
    )
    mj, pm, cmap = engines.load_model_text(model)
    worst = engines.compare_engines(mj, pm, cmap)
    log.info("case %s: largest relative engine differences at 20 states: %s", cid, worst)
    if max(worst.values()) > settings.model_tolerance:
        raise RuntimeError(f"case {cid}: MuJoCo and Pinocchio disagree on the model: {worst}")
    frame = "segment frames in the upright rest pose: x anterior, y left, z up"
    table_out = StageTable(
        table,
        "anthropometry",
        frame,
        params={**case, "inertia_source": settings.inertia_source},
        extra={"geometry": bodymodel.geometry_to_json(geometry)},
    )
    joints = engines.pinocchio_body_joints(mj, pm)
    return Body(table_out, geometry, model, contact_model, mj, pm, cmap, joints,
                float(sum(mj.body_mass)))  # fmt: skip


@dataclass(frozen=True, eq=False)
class Com:
    """The COM stage's result: ``table`` (com.parquet) and the sole points of both feet
    (side -> point -> (N, 3), world frame) from the same pass, which the loads read."""

    table: StageTable
    sole: dict


def com_and_sole(
    body: Body,
    time_s: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    *,
    momentum: bool = True,
    segments: bool = True,
) -> tuple[pd.DataFrame, dict]:
    """The COM kinematics (:func:`aclmoments.physics.com.com_pass`) and the sole points of one
    pass over the frames: the table of com.parquet (angular columns NaN without
    ``momentum``, no segment columns without ``segments``) and side -> point -> (N, 3)."""
    from ..physics.com import com_pass
    from ..physics.sole import sole_points

    table, placements = com_pass(
        body.pm, body.cmap, body.joints, time_s, q, v, a, momentum=momentum, segments=segments
    )
    return table, sole_points(body.mj, placements)


def com(body: Body, kin: StageTable) -> Com:
    """Whole-body and segment COM kinematics, the angular momentum about the COM and its
    rate, and the sole points."""
    from ..physics.com import state_arrays

    time_s = kin.data["time_s"].to_numpy()
    q, v, a = state_arrays(kin.data)
    table, sole = com_and_sole(body, time_s, q, v, a)
    frame = kin.meta.get("frame", io.WORLD_FRAME)
    return Com(StageTable(table, "com", frame, extra={"total_mass_kg": body.mass_kg}), sole)


def raw_com(body: Body, pose: pd.DataFrame, coordinates: np.ndarray | None = None) -> tuple:
    """(time (F,), COM (F, 3)) of the raw pose frames (``coordinates`` (F, n) instead of the
    track's, e.g. a draw's perturbed frames): what the consistent estimator fits."""
    from ..formats.pose import coordinate_columns
    from ..physics.com import com_positions

    if coordinates is None:
        coordinates = pose[coordinate_columns()].to_numpy(float)
    return pose["time_s"].to_numpy(float), com_positions(body.pm, body.cmap, coordinates)
