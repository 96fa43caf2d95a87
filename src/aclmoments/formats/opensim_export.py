"""Exports in OpenSim's Storage text format (.mot, .sto).

Format (OpenSim's Storage files): a name line, ``version=1``, ``nRows=<rows>``,
``nColumns=<columns, time included>``, ``inDegrees=yes|no``, free comment lines, ``endheader``,
then a tab-separated line of column labels starting with ``time`` and one tab-separated row
per sample.

Frames: OpenSim's ground frame has y up. Vectors (GRF, centre of pressure, free moment) and the
root translation are written in that frame: x_OpenSim = x (forward), y_OpenSim = z (up),
z_OpenSim = -y (to the right), a proper rotation of the project's z-up world. The root
translation is written as ``pelvis_tx``, ``pelvis_ty``, ``pelvis_tz`` in those axes; every
angle keeps the project's coordinate name and sign convention, in degrees.

GRF columns follow OpenSim's external-loads naming, per foot (``r_`` and ``l_`` prefixes):
``ground_force_v{x,y,z}`` (N), ``ground_force_p{x,y,z}`` (m, the centre of pressure) and
``ground_torque_{x,y,z}`` (N m, the free moment, about the vertical through the COP).
:func:`external_loads_xml` writes the ExternalLoads file that names these columns and the foot
bodies that receive them, so that OpenSim applies ``grf.mot`` in one step.
"""

from __future__ import annotations

from io import StringIO
from pathlib import Path

import numpy as np
import pandas as pd

from .. import conventions as cv
from .pose import coordinate_columns

PREFIX = {"right": "r_", "left": "l_"}


def to_opensim_axes(vectors: np.ndarray) -> np.ndarray:
    """(N, 3) in the project's world (z up) -> OpenSim ground axes (y up)."""
    return cv.world_to_opensim(vectors)


def storage_text(
    name: str, table: pd.DataFrame, *, in_degrees: bool, comments: tuple[str, ...] = ()
) -> str:
    """OpenSim Storage text of ``table`` (first column ``time``)."""
    if table.columns[0] != "time":
        raise ValueError("the first column of a Storage table must be 'time'")
    header = [
        name,
        "version=1",
        f"nRows={len(table)}",
        f"nColumns={table.shape[1]}",
        f"inDegrees={'yes' if in_degrees else 'no'}",
        *comments,
        "endheader",
    ]
    body = table.to_csv(sep="\t", index=False, float_format="%.10g", lineterminator="\n")
    return "\n".join(header) + "\n" + body


def read_storage(path: str | Path) -> tuple[dict[str, str], pd.DataFrame]:
    """Read a Storage file back: header key=value pairs (plus 'name') and the table."""
    lines = Path(path).read_text().splitlines()
    end = lines.index("endheader")
    header = {"name": lines[0]}
    for line in lines[1:end]:
        if "=" in line:
            key, value = line.split("=", 1)
            header[key.strip()] = value.strip()
    table = pd.read_csv(StringIO("\n".join(lines[end + 1 :])), sep="\t")
    return header, table


def coordinates_table(kinematics: pd.DataFrame) -> pd.DataFrame:
    """Model coordinates for OpenSim: root translation in OpenSim axes, angles in degrees."""
    out = {"time": kinematics["time_s"].to_numpy()}
    pelvis = to_opensim_axes(kinematics[[f"{c}_m" for c in cv.ROOT_TRANSLATIONS]].to_numpy())
    for k, name in enumerate(("pelvis_tx", "pelvis_ty", "pelvis_tz")):
        out[name] = pelvis[:, k]
    for col in coordinate_columns():
        if col.endswith("_rad"):
            out[col.removesuffix("_rad")] = np.rad2deg(kinematics[col].to_numpy())
    return pd.DataFrame(out)


def grf_table(grf: pd.DataFrame) -> pd.DataFrame:
    """Per-foot force, point and torque columns in OpenSim axes."""
    out = {"time": grf["time_s"].to_numpy()}
    for side in ("right", "left"):
        p = PREFIX[side]
        force = to_opensim_axes(grf[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy())
        point = to_opensim_axes(grf[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy())
        torque = np.zeros_like(force)
        torque[:, 1] = grf[f"{side}_free_moment_Nm"].to_numpy()  # about the vertical
        for k, a in enumerate("xyz"):
            out[f"{p}ground_force_v{a}"] = force[:, k]
        for k, a in enumerate("xyz"):
            out[f"{p}ground_force_p{a}"] = point[:, k]
        for k, a in enumerate("xyz"):
            out[f"{p}ground_torque_{a}"] = torque[:, k]
    return pd.DataFrame(out)


#: OpenSim foot bodies that receive each foot's load by default (the calcaneus of the gait
#: models: gait2392, Hamner 2010, Rajagopal 2015, LaiUhlrich 2022).
DEFAULT_FOOT_BODIES = {"right": "calcn_r", "left": "calcn_l"}


def external_loads_xml(
    datafile: str = "grf.mot",
    bodies: dict[str, str] | None = None,
    *,
    name: str = "external_loads",
    lowpass_cutoff_hz: float = -1.0,
) -> str:
    """Text of an OpenSim ExternalLoads file for :func:`grf_table`'s columns.

    One ExternalForce per foot, applied to ``bodies[side]`` (default
    :data:`DEFAULT_FOOT_BODIES`), with force and point expressed in ground and the identifiers
    ``r_ground_force_v``, ``r_ground_force_p``, ``r_ground_torque_`` (``l_`` for the left foot);
    ``datafile`` is written as given (the name of ``grf.mot`` beside the XML).
    ``lowpass_cutoff_hz`` is OpenSim's cutoff for the load kinematics (-1: none).
    """
    from xml.sax.saxutils import escape

    bodies = {**DEFAULT_FOOT_BODIES, **(bodies or {})}
    forces = []
    for side in ("right", "left"):
        p = PREFIX[side]
        forces.append(
            f"""\t\t\t<ExternalForce name="{side}_foot">
\t\t\t\t<applied_to_body>{escape(bodies[side])}</applied_to_body>
\t\t\t\t<force_expressed_in_body>ground</force_expressed_in_body>
\t\t\t\t<point_expressed_in_body>ground</point_expressed_in_body>
\t\t\t\t<force_identifier>{p}ground_force_v</force_identifier>
\t\t\t\t<point_identifier>{p}ground_force_p</point_identifier>
\t\t\t\t<torque_identifier>{p}ground_torque_</torque_identifier>
\t\t\t\t<data_source_name>Unassigned</data_source_name>
\t\t\t</ExternalForce>"""
        )
    body = "\n".join(forces)
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
\t<ExternalLoads name="{escape(name)}">
\t\t<objects>
{body}
\t\t</objects>
\t\t<groups />
\t\t<datafile>{escape(datafile)}</datafile>
\t\t<external_loads_model_kinematics_file />
\t\t<lowpass_cutoff_frequency_for_load_kinematics>{lowpass_cutoff_hz:g}</lowpass_cutoff_frequency_for_load_kinematics>
\t</ExternalLoads>
</OpenSimDocument>
"""


def moments_table(moments: pd.DataFrame) -> pd.DataFrame:
    """Joint moments ``{coord}_Nm`` as OpenSim's ``{coord}_moment`` columns (N m)."""
    out = {"time": moments["time_s"].to_numpy()}
    for col in moments.columns:
        if col.endswith("_Nm") and not col.startswith("residual_"):
            out[col.removesuffix("_Nm") + "_moment"] = moments[col].to_numpy()
    return pd.DataFrame(out)


def case_storage_files(
    *,
    case_id: str,
    kinematics: pd.DataFrame,
    grf: pd.DataFrame,
    moments: dict[str, pd.DataFrame],
) -> dict[str, str]:
    """File name -> text of ``coordinates.mot``, ``grf.mot`` with its ExternalLoads file
    ``grf_external_loads.xml`` (feet on :data:`DEFAULT_FOOT_BODIES`) and
    ``moments_<source>.sto`` of one case."""
    frame = (
        "frame: OpenSim ground, y up; x_OpenSim = x, y_OpenSim = z, z_OpenSim = -y of the "
        "project's z-up world"
    )
    files = {
        "coordinates.mot": storage_text(
            f"{case_id} coordinates",
            coordinates_table(kinematics),
            in_degrees=True,
            comments=(frame,),
        ),
        "grf.mot": storage_text(
            f"{case_id} ground reaction forces", grf_table(grf), in_degrees=False, comments=(frame,)
        ),
        "grf_external_loads.xml": external_loads_xml("grf.mot", name=f"{case_id}_grf"),
    }
    for source, table in moments.items():
        files[f"moments_{source}.sto"] = storage_text(
            f"{case_id} joint moments ({source})",
            moments_table(table),
            in_degrees=False,
            comments=(
                "moments of the proximal on the distal segment, N m, positive in the "
                "direction of the coordinate",
            ),
        )
    return files
