"""Measured ground reaction forces: OpenSim external loads and C3D force platforms.

Every reader returns a *load table*: ``time_s`` then, per foot, ``{side}_grf_{x,y,z}_N`` (the
force of the ground on the foot, world frame), ``{side}_cop_{x,y,z}_m`` (centre of pressure),
``{side}_free_moment_Nm`` (about the world vertical) and ``{side}_contact``, the columns of
grf.parquet that :class:`aclmoments.physics.loads.FootLoads` reads, plus the totals
``grf_{x,y,z}_N``.

Wrench and centre of pressure
    A load given as a force F at a point p plus a torque T (OpenSim: ``ground_force_v``,
    ``ground_force_p``, ``ground_torque_``, all in ground) has the moment ``M0 = p x F + T``
    about the world origin. On a horizontal plane at height h it is the same as F acting at
    the centre of pressure ``c = ((h Fx - M0y) / Fz, (M0x + h Fy) / Fz, h)`` plus a free moment
    about the vertical ``Tz = M0z - (cx Fy - cy Fx)`` (:func:`centre_of_pressure`). When T is
    vertical and p lies on the plane, c = p and Tz = T_z exactly; otherwise the conversion keeps
    the wrench. Filtering and resampling act on F and M0, never on the COP (undefined without
    load); the COP is recomputed afterwards where the vertical force exceeds the contact
    threshold, and the load is zero elsewhere.

Frames
    OpenSim's ground is turned into the world by :data:`aclmoments.conventions.OPENSIM_TO_WORLD`;
    a C3D lab frame (usually z up already) by a rotation the caller gives (``lab_to_world``),
    identity by default.
"""

from __future__ import annotations

import logging
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..defaults import configured
from ..errors import InputError
from ..physics.loads import (  # noqa: F401  (the wrench and COP functions, read here and re-exported)
    SIDES,
    FootLoads,
    centre_of_pressure,
    filtered_wrenches,
    load_table,
    moment_about_origin,
    with_totals,
    wrench_loads,
)
from .opensim_io import read_storage_file

log = logging.getLogger(__name__)


class ForceDataError(InputError):
    """A force file that cannot be read or turned into foot loads; the message names it (an
    input error: one line, no traceback)."""


# --------------------------------------------------------------------------------------------
# OpenSim external loads
# --------------------------------------------------------------------------------------------


def side_of_body(body: str) -> str | None:
    """'right' for an OpenSim body named ``*_r`` (calcn_r, talus_r, toes_r), 'left' for ``*_l``."""
    if body.endswith("_r"):
        return "right"
    if body.endswith("_l"):
        return "left"
    return None


def read_external_loads_xml(path: str | Path) -> dict:
    """The ExternalLoads file: its data file and, per ExternalForce, the body and identifiers."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ForceDataError(f"{path}: cannot read the ExternalLoads XML ({exc})") from exc
    loads = root if root.tag == "ExternalLoads" else root.find(".//ExternalLoads")
    if loads is None:
        raise ForceDataError(f"{path}: no <ExternalLoads> element")

    def text(node, tag, default=""):
        child = node.find(tag)
        return (child.text or "").strip() if child is not None and child.text else default

    forces = []
    for ef in loads.iter("ExternalForce"):
        forces.append(
            {
                "name": ef.get("name", ""),
                "applied_to_body": text(ef, "applied_to_body"),
                "force_expressed_in_body": text(ef, "force_expressed_in_body", "ground"),
                "point_expressed_in_body": text(ef, "point_expressed_in_body", "ground"),
                "force_identifier": text(ef, "force_identifier"),
                "point_identifier": text(ef, "point_identifier"),
                "torque_identifier": text(ef, "torque_identifier"),
                "data_source_name": text(ef, "data_source_name"),
            }
        )
    if not forces:
        raise ForceDataError(f"{path}: the ExternalLoads element lists no ExternalForce")
    return {"datafile": text(loads, "datafile"), "forces": forces}


def _columns(table: pd.DataFrame, identifier: str, what: str, source: str) -> np.ndarray:
    names = [f"{identifier}{a}" for a in "xyz"]
    missing = [n for n in names if n not in table]
    if missing:
        hint = " or leave it empty for a load without torque" if what == "torque" else ""
        raise ForceDataError(
            f"{source}: the {what} columns {missing} (the ExternalLoads file's "
            f"{what}_identifier {identifier!r}) are not in the data file; name its columns in "
            f"{what}_identifier{hint}"
        )
    return table[names].to_numpy(float)


def read_external_loads(
    xml_path: str | Path,
    data_path: str | Path | None = None,
    *,
    body_sides: dict[str, str] | None = None,
    threshold_N: float | None = None,
) -> tuple[pd.DataFrame, dict]:
    """Foot loads from an OpenSim ExternalLoads ``.xml`` and its ``.mot`` (world frame, z up).

    ``data_path`` replaces the XML's ``datafile`` (which often holds a path on another
    machine; by default the file of that name beside the XML is used). Each ExternalForce goes
    to the foot of its ``applied_to_body`` (``*_r`` right, ``*_l`` left, or ``body_sides``);
    forces on the same foot add up. Force and point must be expressed in ground.
    """
    if threshold_N is None:
        threshold_N = configured("grf", "contact_threshold_N")
    xml_path = Path(xml_path)
    spec = read_external_loads_xml(xml_path)
    if data_path is None:
        name = Path(spec["datafile"].replace("\\", "/")).name
        if not name:
            raise ForceDataError(f"{xml_path}: no <datafile>; give the data file")
        data_path = xml_path.with_name(name)
    data_path = Path(data_path)
    try:
        _, table = read_storage_file(data_path)
    except ValueError as exc:
        raise ForceDataError(str(exc)) from exc
    if "time" not in table:
        raise ForceDataError(f"{data_path}: no 'time' column")
    c = cv.OPENSIM_TO_WORLD
    n = len(table)
    force = {s: np.zeros((n, 3)) for s in SIDES}
    moment = {s: np.zeros((n, 3)) for s in SIDES}
    heights = {s: [] for s in SIDES}
    assigned = {}
    for ef in spec["forces"]:
        body = ef["applied_to_body"]
        side = (body_sides or {}).get(body) or side_of_body(body)
        if side not in SIDES:
            raise ForceDataError(
                f"{xml_path}: ExternalForce {ef['name']!r}: applied_to_body {body!r} is not a "
                "left or right foot body of an OpenSim model (a body name ending in _r or _l, "
                "e.g. calcn_r, calcn_l); correct applied_to_body in the ExternalLoads file"
            )
        for key in ("force_expressed_in_body", "point_expressed_in_body"):
            if ef[key] != "ground":
                raise ForceDataError(
                    f"{xml_path}: ExternalForce {ef['name']!r} has {key} = {ef[key]!r}; only "
                    "loads expressed in ground are read"
                )
        f = _columns(table, ef["force_identifier"], "force", str(data_path)) @ c.T
        p = _columns(table, ef["point_identifier"], "point", str(data_path)) @ c.T
        t = (
            _columns(table, ef["torque_identifier"], "torque", str(data_path)) @ c.T
            if ef["torque_identifier"]
            else np.zeros_like(f)
        )
        force[side] += f
        moment[side] += moment_about_origin(f, p, t)
        on = f[:, 2] > threshold_N
        if on.any():
            heights[side].append(float(np.median(p[on, 2])))
        assigned[ef["name"]] = {"body": body, "side": side}
    height = {s: (float(np.mean(heights[s])) if heights[s] else 0.0) for s in SIDES}
    loads = load_table(table["time"].to_numpy(float), force, moment, height, threshold_N)
    info = {
        "source": "opensim_external_loads",
        "xml_file": str(xml_path),
        "data_file": str(data_path),
        "sample_rate_hz": float(1.0 / np.median(np.diff(loads["time_s"]))),
        "forces": assigned,
        "ground_height_m": height,
        "frame": "world (z up) = OPENSIM_TO_WORLD @ OpenSim ground",
        "contact_threshold_N": threshold_N,
    }
    return loads, info


# --------------------------------------------------------------------------------------------
# C3D force platforms
# --------------------------------------------------------------------------------------------

_UNIT_TO_M = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
_MOMENT_TO_NM = {"Nmm": 1e-3, "N.mm": 1e-3, "Nm": 1.0, "N.m": 1.0}


def read_c3d_platforms(path: str | Path, lab_to_world: np.ndarray | None = None) -> dict:
    """Each platform's reaction force (N), COP (m) and free moment (N m, about the vertical)
    in the world frame, at the analog rate, through ezc3d.

    ezc3d returns the wrench the platform measures (in the lab frame); the force of the
    ground on the foot must point up, so a platform whose vertical force is mostly negative
    has its force and free moment negated (recorded as ``sign``).
    """
    import ezc3d

    path = Path(path)
    try:
        c3d = ezc3d.c3d(str(path), extract_forceplat_data=True)
    except Exception as exc:  # ezc3d raises RuntimeError and others
        raise ForceDataError(f"{path}: ezc3d cannot read the file ({exc})") from exc
    rot = np.eye(3) if lab_to_world is None else np.asarray(lab_to_world, float)
    rate = float(c3d["header"]["analogs"]["frame_rate"])
    first = int(c3d["header"]["points"]["first_frame"])
    point_rate = float(c3d["header"]["points"]["frame_rate"])
    plates = []
    for k, pf in enumerate(c3d["data"]["platform"]):
        to_m = _UNIT_TO_M.get(str(pf["unit_position"]).strip(), None)
        to_nm = _MOMENT_TO_NM.get(str(pf["unit_moment"]).strip().replace(" ", ""), None)
        if to_m is None or to_nm is None:
            raise ForceDataError(
                f"{path}: platform {k + 1} has units {pf['unit_position']!r} and "
                f"{pf['unit_moment']!r}; expected mm, cm or m and N mm or N m"
            )
        force = pf["force"].T @ rot.T
        cop = (pf["center_of_pressure"].T * to_m) @ rot.T
        free = (pf["Tz"].T * to_nm) @ rot.T
        sign = 1.0 if np.sum(force[:, 2]) >= 0 else -1.0
        corners = (pf["corners"].T * to_m) @ rot.T
        plates.append(
            {
                "index": k + 1,
                "force_N": sign * force,
                "cop_m": cop,
                "free_moment_Nm": sign * free[:, 2],
                "surface_height_m": float(np.mean(corners[:, 2])),
                "corners_m": corners,
                "sign": sign,
            }
        )
    if not plates:
        raise ForceDataError(f"{path}: no force platforms")
    n = plates[0]["force_N"].shape[0]
    time = first / point_rate + np.arange(n) / rate  # the file's first frame at its own time
    return {"time_s": time, "rate_hz": rate, "plates": plates, "source": str(path)}


def assign_plates(
    platforms: dict,
    foot_of_plate: dict[int, str] | None = None,
    foot_points: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    threshold_N: float | None = None,
) -> dict[int, str]:
    """The foot on each loaded platform: as given (``{plate: side}``, plates numbered from 1),
    else the foot whose point (``foot_points[side] = (time_s, (N, 3) world)``, e.g. the ankle
    or heel) lies nearest the platform's COP, horizontally, over the loaded samples."""
    if threshold_N is None:
        threshold_N = configured("grf", "contact_threshold_N")
    out = {}
    for plate in platforms["plates"]:
        k = plate["index"]
        loaded = plate["force_N"][:, 2] > threshold_N
        if not loaded.any():
            continue
        if foot_of_plate and k in foot_of_plate:
            out[k] = foot_of_plate[k]
            continue
        if not foot_points:
            raise ForceDataError(
                f"{platforms['source']}: platform {k} is loaded; say which foot is on it "
                "(foot_of_plate) or give the feet's positions"
            )
        t = platforms["time_s"][loaded]
        cop = plate["cop_m"][loaded, :2]
        distance = {}
        for side, (ts, xyz) in foot_points.items():
            pos = np.stack([np.interp(t, ts, xyz[:, i]) for i in range(2)], axis=1)
            distance[side] = float(np.mean(np.linalg.norm(pos - cop, axis=1)))
        out[k] = min(distance, key=distance.get)
        log.info(
            "%s: platform %d assigned to the %s foot (mean distance %s)",
            platforms["source"],
            k,
            out[k],
            {s: round(d, 3) for s, d in distance.items()},
        )
    return out


def read_c3d_force_plates(
    path: str | Path,
    *,
    foot_of_plate: dict[int, str] | None = None,
    foot_points: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    lab_to_world: np.ndarray | None = None,
    threshold_N: float | None = None,
) -> tuple[pd.DataFrame, dict]:
    """Foot loads from the force platforms of a C3D file (see :func:`read_c3d_platforms` and
    :func:`assign_plates`); platforms under the same foot add up."""
    if threshold_N is None:
        threshold_N = configured("grf", "contact_threshold_N")
    platforms = read_c3d_platforms(path, lab_to_world)
    feet = assign_plates(platforms, foot_of_plate, foot_points, threshold_N)
    n = len(platforms["time_s"])
    force = {s: np.zeros((n, 3)) for s in SIDES}
    moment = {s: np.zeros((n, 3)) for s in SIDES}
    heights = {s: [] for s in SIDES}
    for plate in platforms["plates"]:
        side = feet.get(plate["index"])
        if side is None:
            continue
        f = plate["force_N"]
        torque = np.zeros_like(f)
        torque[:, 2] = plate["free_moment_Nm"]
        on = f[:, 2] > threshold_N
        cop = np.where(on[:, None], plate["cop_m"], 0.0)
        force[side] += np.where(on[:, None], f, 0.0)
        moment[side] += np.where(on[:, None], moment_about_origin(f, cop, torque), 0.0)
        heights[side].append(plate["surface_height_m"])
    height = {s: (float(np.mean(heights[s])) if heights[s] else 0.0) for s in SIDES}
    loads = load_table(platforms["time_s"], force, moment, height, threshold_N)
    info = {
        "source": "c3d",
        "file": str(path),
        "sample_rate_hz": platforms["rate_hz"],
        "plates": {
            int(p["index"]): {"side": feet.get(p["index"]), "sign": p["sign"]}
            for p in platforms["plates"]
        },
        "ground_height_m": height,
        "frame": "world = lab_to_world @ C3D lab frame",
        "contact_threshold_N": threshold_N,
    }
    return loads, info


# --------------------------------------------------------------------------------------------
# Filtering and resampling onto the analysis grid
# --------------------------------------------------------------------------------------------


def prepare_measured_loads(
    table: pd.DataFrame,
    time_s: np.ndarray,
    *,
    cutoff_hz: float | None,
    order: int = 2,
    threshold_N: float | None = None,
) -> pd.DataFrame:
    """Measured loads low-passed and resampled onto ``time_s`` (the analysis grid).

    Each foot's force and moment about the origin are filtered with the project's zero-lag
    Butterworth filter (:func:`aclmoments.estimation.smoothing.butterworth_zero_lag`, -3 dB at
    ``cutoff_hz``; None: no filtering; by default the caller passes the kinematics' cutoff, so
    forces and kinematics share their bandwidth, Kristianslund et al. 2012), interpolated
    linearly onto ``time_s`` (zero outside the measured span), and turned back into COP and
    free moment with the contact threshold.
    """
    if threshold_N is None:
        threshold_N = configured("grf", "contact_threshold_N")
    from ..estimation.smoothing import butterworth_zero_lag

    src_t = table["time_s"].to_numpy(float)
    rate = 1.0 / float(np.median(np.diff(src_t)))
    new_t = np.asarray(time_s, float)

    def filt(sig):
        if cutoff_hz:
            sig = np.stack(
                [butterworth_zero_lag(sig[:, i], rate, cutoff_hz, order) for i in range(6)], axis=1
            )
        return np.stack(
            [np.interp(new_t, src_t, sig[:, i], left=0.0, right=0.0) for i in range(6)], axis=1
        )

    out_f, out_m, height = filtered_wrenches(table, filt)
    return load_table(new_t, out_f, out_m, height, threshold_N)


def raw_peaks(
    table: pd.DataFrame, start_s: float, end_s: float, threshold_N: float
) -> dict[str, dict]:
    """Each foot's vertical force as measured (the plate's own rate, unfiltered) within
    ``start_s`` to ``end_s``: its peak (N) and the peak's time (s), the first sample above
    ``threshold_N`` (the measured stance start, s) and the plate's rate (Hz); None values
    where the foot is never loaded in that span. The impact transient of a landing (10-20 ms)
    lives here; the bandwidth-matched force that the moments use no longer shows it."""
    t = table["time_s"].to_numpy(float)
    inside = (t >= start_s - 1e-9) & (t <= end_s + 1e-9)
    rate = 1.0 / float(np.median(np.diff(t))) if len(t) > 1 else float("nan")
    out = {}
    for side in SIDES:
        fz = table[f"{side}_grf_z_N"].to_numpy(float)
        loaded = inside & (fz > threshold_N)
        if not loaded.any():
            out[side] = {"peak_vertical_N": None, "peak_time_s": None, "stance_start_s": None,
                         "rate_hz": rate}  # fmt: skip
            continue
        k = int(np.flatnonzero(inside)[np.argmax(fz[inside])])
        out[side] = {
            "peak_vertical_N": float(fz[k]),
            "peak_time_s": float(t[k]),
            "stance_start_s": float(t[np.flatnonzero(loaded)[0]]),
            "rate_hz": rate,
        }
    return out


# --------------------------------------------------------------------------------------------
# Scores: estimated against measured
# --------------------------------------------------------------------------------------------


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def score_grf(
    estimated: pd.DataFrame,
    measured: pd.DataFrame,
    *,
    body_mass_kg: float,
    side: str,
    min_cop_force_bw: float = 0.1,
) -> dict:
    """Estimated GRF of one foot against the measured one, on the same ``time_s``.

    Over the measured stance of the foot (its ``contact``): peak vertical force error (% of
    the measured peak), RMS errors of the vertical force and of the horizontal force vector
    (% body weight), and the COP error (mm: RMS and mean horizontal distance, over the
    samples where both say contact and the measured vertical force exceeds
    ``min_cop_force_bw`` body weights).
    """
    if not np.allclose(estimated["time_s"], measured["time_s"], rtol=0, atol=1e-9):
        raise ValueError("estimated and measured loads must share time_s")
    bw = body_mass_kg * cv.G_M_S2
    stance = measured[f"{side}_contact"].to_numpy(bool)
    fe = estimated[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy(float)
    fm = measured[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy(float)
    peak_m = float(fm[stance, 2].max()) if stance.any() else float("nan")
    peak_e = float(fe[stance, 2].max()) if stance.any() else float("nan")
    both = stance & estimated[f"{side}_contact"].to_numpy(bool) & (fm[:, 2] > min_cop_force_bw * bw)
    ce = estimated[[f"{side}_cop_{a}_m" for a in "xy"]].to_numpy(float)
    cm = measured[[f"{side}_cop_{a}_m" for a in "xy"]].to_numpy(float)
    cop_d = np.linalg.norm(ce - cm, axis=1)[both]
    t = measured["time_s"].to_numpy(float)
    return {
        "side": side,
        "stance_start_s": float(t[stance][0]) if stance.any() else float("nan"),
        "stance_end_s": float(t[stance][-1]) if stance.any() else float("nan"),
        "peak_vertical_measured_N": peak_m,
        "peak_vertical_estimated_N": peak_e,
        "peak_vertical_error_percent": 100.0 * (peak_e - peak_m) / peak_m,
        "vertical_rms_error_percent_bw": 100.0 * _rms(fe[stance, 2] - fm[stance, 2]) / bw,
        "horizontal_rms_error_percent_bw": 100.0
        * _rms(np.linalg.norm(fe[stance, :2] - fm[stance, :2], axis=1))
        / bw,
        "cop_rms_error_mm": 1000.0 * _rms(cop_d),
        "cop_mean_error_mm": 1000.0 * float(np.mean(cop_d)) if len(cop_d) else float("nan"),
        "cop_samples": int(both.sum()),
    }


KNEE_ANKLE_AXES = (
    ("knee", ("flexion", "valgus", "int_rotation")),
    ("ankle", ("dorsiflexion", "inversion", "int_rotation")),
)


def score_moments(
    estimated_load: pd.DataFrame,
    measured_load: pd.DataFrame,
    *,
    body_mass_kg: float,
    height_m: float,
    side: str,
    mask: np.ndarray | None = None,
) -> dict:
    """RMS difference (% BW x height, and N m) of the knee and ankle moments computed with the
    estimated load against those computed with the measured load (``{coord}_Nm`` columns, same
    ``time_s``), over ``mask`` (e.g. the measured stance; all samples when None)."""
    if not np.allclose(estimated_load["time_s"], measured_load["time_s"], rtol=0, atol=1e-9):
        raise ValueError("the two moment tables must share time_s")
    keep = np.ones(len(measured_load), bool) if mask is None else np.asarray(mask, bool)
    scale = body_mass_kg * cv.G_M_S2 * height_m / 100.0
    out = {"side": side}
    for joint, axes in KNEE_ANKLE_AXES:
        for axis in axes:
            col = f"{side}_{joint}_{axis}_Nm"
            diff = (estimated_load[col] - measured_load[col]).to_numpy(float)[keep]
            out[f"{joint}_{axis}_rms_Nm"] = _rms(diff)
            out[f"{joint}_{axis}_rms_percent_bw_height"] = _rms(diff) / scale
    return out


def compare_reference_moments(
    moments: pd.DataFrame,
    reference: pd.DataFrame,
    correspondence: dict,
    *,
    body_mass_kg: float,
    height_m: float,
    mask_time_s: tuple[float, float] | None = None,
) -> dict:
    """This project's internal hinge moments against an OpenSim inverse-dynamics result.

    ``reference``: the .sto table (``time`` and ``{coordinate}_moment``), interpolated onto
    ``moments['time_s']`` inside its time span. ``correspondence``: project coordinate ->
    ``{"coordinate": OpenSim name, "sign": +-1}`` (the import's
    ``quality['opensim_coordinates']``). Returns per coordinate the RMS difference (N m and
    % BW x height) and the peak magnitudes, over ``mask_time_s`` when given.
    """
    t = moments["time_s"].to_numpy(float)
    rt = reference["time"].to_numpy(float)
    keep = (t >= rt[0]) & (t <= rt[-1])
    if mask_time_s is not None:
        keep &= (t >= mask_time_s[0]) & (t <= mask_time_s[1])
    scale = body_mass_kg * cv.G_M_S2 * height_m / 100.0
    out = {}
    for coord, spec in correspondence.items():
        name = f"{spec['coordinate']}_moment"
        col = f"{coord}_Nm"
        if name not in reference or col not in moments:
            continue
        ref = spec["sign"] * np.interp(t[keep], rt, reference[name].to_numpy(float))
        ours = moments[col].to_numpy(float)[keep]
        out[coord] = {
            "opensim_coordinate": spec["coordinate"],
            "rms_difference_Nm": _rms(ours - ref),
            "rms_difference_percent_bw_height": _rms(ours - ref) / scale,
            "peak_abs_project_Nm": float(np.max(np.abs(ours))) if len(ours) else float("nan"),
            "peak_abs_opensim_Nm": float(np.max(np.abs(ref))) if len(ref) else float("nan"),
            "samples": int(keep.sum()),
        }
    return out
