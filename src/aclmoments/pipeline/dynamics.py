"""Stage 6 of a case: Newton-Euler inverse dynamics of the applied loads (Pinocchio, checked
against MuJoCo), the root residuals, the published knee and ankle moments and their COP
sensitivity; and the published loads as applied."""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..formats import io
from ..physics.loads import FootLoads
from .settings import DynamicsSettings
from .tables import Loads, StageTable

if TYPE_CHECKING:
    from .body import Body, Com

log = logging.getLogger(__name__)

#: The joints whose moments are published (convention, frame, N m/kg, % BW x height).
PUBLISHED_JOINTS = tuple(f"{s}_{j}" for s in cv.SIDES for j in ("knee", "ankle"))


def state(kin: StageTable):
    from ..physics.com import state_arrays

    return state_arrays(kin.data)


def hinge_moments(
    body: Body, kinematics: pd.DataFrame, applied: FootLoads, tolerance: float
) -> tuple[pd.DataFrame, dict]:
    """The hinges' generalised forces of ``kinematics`` (a kinematics.parquet table) under
    ``applied`` with the root residuals (:func:`aclmoments.physics.inverse_dynamics.
    joint_moments_table`: Pinocchio, checked against MuJoCo within ``tolerance``)."""
    from ..physics.com import state_arrays
    from ..physics.inverse_dynamics import joint_moments_table

    q, v, a = state_arrays(kinematics)
    time_s = kinematics["time_s"].to_numpy()
    return joint_moments_table(
        body.mj, body.pm, body.cmap, time_s, q, v, a, applied, tolerance=tolerance
    )


def moments_table(body: Body, kin: StageTable, applied: FootLoads, dynamics: DynamicsSettings):
    """:func:`hinge_moments` of a kinematics stage table."""
    return hinge_moments(body, kin.data, applied, dynamics.engine_tolerance)


def joint_moments(
    body: Body,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    applied: FootLoads,
    conventions: dict,
    height_m: float,
    joints: tuple[str, ...] = PUBLISHED_JOINTS,
) -> tuple[np.ndarray, pd.DataFrame]:
    """The hinges' generalised forces (N, n) under ``applied`` (Pinocchio RNEA,
    :func:`aclmoments.physics.inverse_dynamics.pinocchio_inverse_dynamics`) and the published
    moments
    of ``joints`` (convention, frame, N m/kg, % BW x height; :func:`aclmoments.conventions.
    publish_moments`): the inverse dynamics of a draw, without the engine cross-check."""
    from ..physics.inverse_dynamics import pinocchio_inverse_dynamics

    tau = pinocchio_inverse_dynamics(body.pm, body.cmap, body.joints, q, v, a, applied)
    names = body.cmap.names
    published = cv.publish_moments(
        {f"{c}_Nm": tau[:, k] for k, c in enumerate(names)},
        joints,
        convention=conventions["moment_convention"],
        frame=conventions["moment_frame"],
        angles={f"{c}_rad": q[:, k] for k, c in enumerate(names)},
        body_mass_kg=body.mass_kg,
        height_m=height_m,
    )
    return tau, published


def inverse_dynamics(
    case: dict,
    body: Body,
    kin: StageTable,
    com: Com,
    loads_result: Loads,
    settings: DynamicsSettings,
    body_mass_kg: float,
) -> dict[str, StageTable]:
    """Newton-Euler inverse dynamics of the applied loads (Pinocchio, checked against MuJoCo)
    with the root residuals, the published knee and ankle moments and their COP-sensitivity
    band -> ``newton_euler``; and ``applied_loads``, the loads exactly as applied (per foot:
    force, COP, free moment, contact; world frame), so that the moments recompute from the
    published files alone."""
    from ..physics.inverse_dynamics import cop_band_columns, cop_sensitivity, residual_summary

    cid = case["case_id"]
    applied, applied_table = loads_result.applied, loads_result.applied_table
    moments, agreement = moments_table(body, kin, applied, settings)
    log.info("case %s: Pinocchio vs MuJoCo inverse dynamics: %s", cid, agreement)
    residuals = residual_summary(moments, applied_table, float(com.table.data["com_z_m"].mean()))
    conv = settings.conventions
    publish = dict(
        joints=PUBLISHED_JOINTS,
        convention=conv["moment_convention"],
        frame=conv["moment_frame"],
        angles=kin.data,
        body_mass_kg=float(body_mass_kg),
        height_m=float(case["height_m"]),
    )
    published = cv.publish_moments(moments, **publish)
    q, v, a = state(kin)
    info = loads_result.diagnostics
    shifts = cop_sensitivity(
        body.mj, body.pm, body.cmap, q, v, a, applied, case["injured_side"],
        info["heading_anterior"], info["heading_medial"], settings.cop_shift_m,
    )  # fmt: skip
    band = cop_band_columns(shifts, body.cmap.names, published, **publish)
    moments = moments.join(published).join(band)
    log.info("case %s: root residuals over contact: %s", cid, residuals)
    frame = kin.meta.get("frame", io.WORLD_FRAME)
    newton_euler = StageTable(
        moments,
        "newton_euler",
        frame + "; {coordinate}_Nm: generalised forces of the hinges (internal moments, "
        "proximal on distal, joint coordinate system); {coordinate}_ext_Nm / _int_Nm: the "
        "published moments (see moment_convention, moment_frame); residual: world frame, "
        "moment about the pelvis origin",
        params={"tolerance": settings.engine_tolerance, "cop_shift_m": settings.cop_shift_m,
                **conv},
        extra={
            "load_bandwidth": loads_result.bandwidth,
            "engine_agreement": agreement,
            "residuals": residuals,
            **cv.moment_metadata(conv["moment_convention"], conv["moment_frame"]),
            "cop_band": f"_cop_min/_cop_max: COP moved +-{settings.cop_shift_m} m AP and ML",
            # A keypoint case's moment axes that its keypoints do not fix (importing).
            **{k: kin.meta[k] for k in ("observation_limits",) if kin.meta.get(k)},
        },
    )  # fmt: skip
    published_loads = StageTable(
        applied.to_table(),
        "applied_loads",
        frame + "; the loads of newton_euler.parquet and simulation.parquet as applied: per "
        "foot, force on the foot (N), centre of pressure on the ground (m), free moment about "
        "the vertical (N m), contact flag",
        params={"load_bandwidth": loads_result.bandwidth},
        extra={"body_mass_kg": body.mass_kg},
    )
    return {"newton_euler": newton_euler, "applied_loads": published_loads}
