"""Plausibility gates of a case: at import (before any numeric output) and after the dynamics.

Every gate gives one row: ``case_id``, ``stage``, ``gate``, ``status`` (``pass``, ``warn``,
``fail`` or ``not available``), ``value``, ``warn_at``, ``fail_at``, ``unit`` and a ``message``
that says what was seen and what to check. The functions are pure: the workflow scripts read
the files and write the rows (``results/{case}/qc.parquet``, ``results/tables/qc.*``).

Import gates (:func:`bvh_value_gates`, :func:`import_gates`) refuse a case whose pose track
cannot be right, with an :class:`ImportGateError` naming the case, the file and the frame,
line or column: a skeleton whose standing height is far from the sheet's ``height_m`` (wrong
length unit), a frame rate of the sheet that contradicts the file's, values beyond physical
bounds, times of the sheet outside the track. Nearer misses are kept as warnings.

Physics gates (:func:`aclmoments.outputs.qc_physics.physics_gates`) read what the GRF,
inverse-dynamics and simulation stages wrote and judge the result against what physics and the
literature allow; a failed physics gate flags the case (qc table, a mark on its figures) and,
with ``qc.strict``, stops the run.

Thresholds and their sources
    - Standing height (``HEIGHT_WARN``, ``HEIGHT_FAIL``): the stature the skeleton implies
      (hip-knee-ankle length through de Leva's 1996 male proportions, 862.5 of 1741 mm)
      over the sheet's height_m. Adult leg-to-stature ratios vary by about +-5 % (2 SD), the
      truth bodies of the project by a few per cent; beyond 15 % a warning, beyond a factor
      of 1.5 a refusal (a wrong unit is at least a factor 2.54, inches against centimetres).
    - Frame rate (``RATE_TOLERANCE``): the sheet's rate and the file's Frame Time must agree
      to 1 %; they differ by a factor when one of them is wrong.
    - Physical bounds: positions within 1 km of the origin, angular velocities below
      100 rad/s (a baseball pitcher's shoulder reaches about 120 rad/s for an instant, knees
      and ankles in cutting and landing stay below 40 rad/s), point speeds below 50 m/s
      (a sprinter's foot reaches about 20 m/s), rotation channels within +-1e5 degrees.
    - Flight COM acceleration: in flight only gravity acts, so the vertical COM acceleration
      is -9.81 m/s^2; a track with the wrong time base scales it by the square of the rate
      error (60 Hz read as 120 Hz: -9.81 / 4; the sample file with its Frame Time doubled
      gives -1.46 m/s^2, the filter leaking the contact impulse into the flight, and its raw
      COM's flight parabola -2.22). The shipped cases' values are in results/tables/qc.md
      (lab quality about -8 to -13 m/s^2; video quality at 50 Hz filtered at 6 Hz, which
      spreads the contact impulse into the flight, -17 to +2).
      Warning beyond 4 m/s^2 from -g, failure beyond 7 m/s^2 (above -2.8 or below -16.8).
    - Flight force RMS: the RMS of M (a_com - g) in flight, in body weights (zero for a true
      ballistic flight; the shipped cases' values in results/tables/qc.md). Warning beyond
      1 BW, failure beyond 4 BW.
    - Peak GRF: landings and cuts reach 2 to 7 body weights (e.g. Dai et al. 2015; drop
      landings up to about 7 BW); warning beyond 7 BW, failure beyond 10 BW.
    - Root residuals: Hicks et al. (2015, J Biomech Eng 137:020905) - peak residual force
      below 5 % of the peak external force, residual moment below 1 % of COM height times
      that force. Beyond the threshold a warning, beyond 100 times it a failure. The
      foot-point COP is a guess that does not balance the moments: on the shipped cases the
      residual moment is 8 (CMU) to 51 times Hicks' threshold, hence only a warning there;
      a file in the wrong unit gives thousands of times the threshold.
    - Tracking RMS of the knee and ankle motors over contact: warning beyond 1 deg, failure
      beyond 5 deg (the paper reports tracking errors well below one degree).
    - COP bound or fallback active: fraction of the contact samples in which the
      angular-momentum COP left the support polygon or fell back to the foot point: warning
      beyond 10 %, failure beyond 50 %.
    - Friction clipping: fraction of contact samples whose tangential force was clipped to
      the friction cone: warning beyond 10 %, failure beyond 50 %.
    - Gimbal-lock proximity: frames with a middle Cardan angle within 10 degrees of 90: a
      warning for any knee, ankle or hip (angles near there are unreliable), none for others.
    - Inverse-kinematics residual (trc and keypoints cases): the RMS over the frames of the
      worst keypoint's distance from its fitted place, against ``import.keypoints``'
      ``residual_warn_mm`` (30 mm: 3-D video keypoints are typically 2-5 cm from the joint
      centres, lab markers within 1-2 cm after the fit) and ``residual_fail_mm`` (100 mm: a
      keypoint of the wrong body part, a wrong set or a wrong unit).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import pandas as pd

from ..errors import InputError
from ..formats.bvh import POSITION_CHANNELS, ROTATION_CHANNELS, BvhMotion, forward_kinematics

STATUSES = ("pass", "warn", "fail", "not available")
COLUMNS = (
    "case_id",
    "stage",
    "gate",
    "status",
    "value",
    "warn_at",
    "fail_at",
    "unit",
    "message",
)

#: A stance loaded at the record's end (vertical force above END_LOADED_BW at the last sample):
#: the force of its last samples barely moves the COM positions the fit explains, so there it
#: is the fit's extrapolation. The mean |F_z - BW| over the last END_REST_WINDOW_S beyond
#: END_REST_WARN_BW warns: the body is not at rest, or the estimate does not say so (the
#: truth of the stick landing, standing: 0.00-0.02 BW; its lab estimates 0.03-0.21, video
#: 0.25-0.66; the real running trial cut mid-stance at 0.50-0.60 s: 1.1-2.3 BW, its vertical
#: GRF RMS error 39-88 % BW against 22 % on the whole stance).
END_LOADED_BW = 0.05
END_REST_WINDOW_S = 0.05
END_REST_WARN_BW = 0.25

#: Leg (hip-knee-ankle) length over stature, de Leva (1996) male means (862.5 / 1741 mm).
LEG_PER_STATURE = (422.2 + 440.3) / 1741.0
HEIGHT_WARN = 0.15
HEIGHT_FAIL = 1.5
RATE_TOLERANCE = 0.01
MAX_POSITION_M = 1000.0
MAX_ANGULAR_VELOCITY_RAD_S = 100.0
MAX_SPEED_M_S = 50.0
MAX_ROTATION_DEG = 1.0e5
FLIGHT_ACC_WARN_M_S2 = 4.0
FLIGHT_ACC_FAIL_M_S2 = 7.0
FLIGHT_FORCE_WARN_BW = 1.0
FLIGHT_FORCE_FAIL_BW = 4.0
PEAK_GRF_WARN_BW = 7.0
PEAK_GRF_FAIL_BW = 10.0
RESIDUAL_FAIL_FACTOR = 100.0
TRACKING_WARN_DEG = 1.0
TRACKING_FAIL_DEG = 5.0
FRACTION_WARN = 0.10
FRACTION_FAIL = 0.50
GIMBAL_JOINTS = ("hip", "knee", "ankle")

#: Length units a pose file may be in (metres per unit), for the suggestion of a wrong unit.
KNOWN_UNITS = {
    "metres": 1.0,
    "centimetres": 0.01,
    "millimetres": 0.001,
    "inches": 0.0254,
    "feet": 0.3048,
    "CMU units (1/0.45 inch)": 0.0254 / 0.45,
}


class ImportGateError(InputError):
    """A pose track refused by an import gate; the message names case, file and where."""


class QcGateFailed(InputError):
    """A failed physics gate with ``qc.strict`` on."""


def gate_row(
    case_id: str,
    stage: str,
    gate: str,
    status: str,
    value: float | None = None,
    *,
    warn_at: float | None = None,
    fail_at: float | None = None,
    unit: str = "",
    message: str = "",
) -> dict:
    """One row of the QC table (``value`` and thresholds as float, NaN when missing)."""
    if status not in STATUSES:
        raise ValueError(f"unknown gate status {status!r}")

    def num(x):
        return float("nan") if x is None else float(x)

    return {
        "case_id": str(case_id),
        "stage": stage,
        "gate": gate,
        "status": status,
        "value": num(value),
        "warn_at": num(warn_at),
        "fail_at": num(fail_at),
        "unit": unit,
        "message": message,
    }


def _grade(value: float, warn_at: float, fail_at: float) -> str:
    """pass / warn / fail of a value against rising thresholds."""
    if not math.isfinite(value):
        return "fail"
    if value > fail_at:
        return "fail"
    return "warn" if value > warn_at else "pass"


def failed(rows: Iterable[dict]) -> list[dict]:
    return [r for r in rows if r["status"] == "fail"]


#: Gates whose failure explains most others (a wrong unit or rate): reported first.
FIRST_GATES = ("frame_rate", "standing_height")


def raise_on_failure(rows: list[dict], source: str) -> None:
    """Raise :class:`ImportGateError` with the message of the most telling failed row (a
    frame-rate or height gate before the bounds it explains), naming the others."""
    bad = sorted(failed(rows), key=lambda r: r["gate"] not in FIRST_GATES)
    if bad:
        first = bad[0]
        more = f" (also failed: {', '.join(r['gate'] for r in bad[1:])})" if len(bad) > 1 else ""
        raise ImportGateError(
            f"case {first['case_id']}: {source}: gate {first['gate']}: {first['message']}{more}"
        )


def rows_frame(rows: list[dict]) -> pd.DataFrame:
    """Rows as a table with the QC columns in order (also when empty)."""
    table = pd.DataFrame(list(rows), columns=list(COLUMNS))
    for col in ("value", "warn_at", "fail_at"):
        table[col] = table[col].astype(float)
    return table


# --------------------------------------------------------------------------------------------
# Import gates
# --------------------------------------------------------------------------------------------


def _frame_line(motion: BvhMotion, frame: int) -> str:
    return f"line {motion.first_frame_line + frame}, " if motion.first_frame_line else ""


def bvh_value_gates(
    case_id: str, motion: BvhMotion, metres_per_unit: float, first_frame: int = 0
) -> list[dict]:
    """Raw channel values of a BVH file against physical bounds (before the import).

    Position channels beyond 1 km (after the case's scale) and rotation channels beyond
    +-1e5 degrees fail, naming the frame, the file line and the joint's channel; so do
    speeds of joint centres and end sites beyond 50 m/s from frame ``first_frame`` on (1 when
    the case drops an artificial first frame).
    """
    rows = []
    frames = motion.frames
    for kind, allowed, limit, unit, scale in (
        ("position", POSITION_CHANNELS, MAX_POSITION_M, "m", metres_per_unit),
        ("rotation", ROTATION_CHANNELS, MAX_ROTATION_DEG, "deg", 1.0),
    ):
        cols = [
            (j.channel_start + k, j.name, ch)
            for j in motion.joints
            for k, ch in enumerate(j.channels)
            if ch in allowed
        ]
        if not cols:
            continue
        values = np.abs(frames[:, [c for c, _, _ in cols]]) * scale
        worst = float(values.max()) if values.size else 0.0
        gate = f"{kind}_channels_bound"
        if worst > limit:
            frame, k = (int(i) for i in np.argwhere(values > limit)[0])
            col, joint, ch = cols[k]
            message = (
                f"{_frame_line(motion, frame)}frame {frame}, joint {joint!r} {ch} "
                f"(value {col + 1} of the line): {frames[frame, col]:.6g} file units "
                f"= {values[frame, k]:.6g} {unit}, beyond the physical bound of {limit:g} {unit}"
            )
            rows.append(
                gate_row(
                    case_id,
                    "import",
                    gate,
                    "fail",
                    worst,
                    fail_at=limit,
                    unit=unit,
                    message=message,
                )
            )
        else:
            rows.append(
                gate_row(
                    case_id,
                    "import",
                    gate,
                    "pass",
                    worst,
                    fail_at=limit,
                    unit=unit,
                    message=f"largest |{kind}| {worst:.4g} {unit}",
                )
            )
    if failed(rows):  # speeds of values beyond the bounds say nothing more
        return rows
    with np.errstate(all="ignore"):
        pos, _ = forward_kinematics(motion)
        rows.append(_speed_gate(case_id, motion, pos * metres_per_unit, first_frame))
    return rows


def _speed_gate(case_id: str, motion: BvhMotion, pos_m: np.ndarray, first: int) -> dict:
    """Speeds of every joint centre and end site between frames (file axes, metres)."""
    if pos_m.shape[0] - first < 2:
        return gate_row(case_id, "import", "point_speed", "not available", unit="m/s")
    speed = np.full((pos_m.shape[0] - 1, pos_m.shape[1]), 0.0)
    speed[first:] = np.linalg.norm(np.diff(pos_m[first:], axis=0), axis=2) / motion.frame_time_s
    worst = float(np.nanmax(speed)) if np.isfinite(speed).any() else float("inf")
    if not worst <= MAX_SPEED_M_S:
        frame, j = (int(i) for i in np.argwhere(~(speed <= MAX_SPEED_M_S))[0])
        message = (
            f"{_frame_line(motion, frame + 1)}frame {frame + 1}: {motion.joints[j].name!r} "
            f"moves at {speed[frame, j]:.4g} m/s from the frame before (Frame Time "
            f"{motion.frame_time_s:.6g} s), beyond {MAX_SPEED_M_S:g} m/s; a jump in the data, "
            "a wrong metres_per_unit or a wrong frame rate"
        )
        return gate_row(
            case_id,
            "import",
            "point_speed",
            "fail",
            worst,
            fail_at=MAX_SPEED_M_S,
            unit="m/s",
            message=message,
        )
    return gate_row(
        case_id,
        "import",
        "point_speed",
        "pass",
        worst,
        fail_at=MAX_SPEED_M_S,
        unit="m/s",
        message="largest speed of a joint centre or end site",
    )


def standing_height_m(skeleton: dict) -> float | None:
    """Stature (m) implied by a skeleton's legs (mean thigh plus shank length), or None."""
    lengths = (skeleton or {}).get("segment_lengths_m") or {}
    legs = [
        lengths[f"{s}_thigh"] + lengths[f"{s}_shank"]
        for s in ("left", "right")
        if f"{s}_thigh" in lengths and f"{s}_shank" in lengths
    ]
    return float(np.mean(legs)) / LEG_PER_STATURE if legs else None


def likely_unit(metres_per_unit: float, ratio: float) -> str:
    """The known unit nearest to the scale that would give the sheet's height, and what to
    check: ``metres_per_unit`` when a known unit other than the case's explains the ratio,
    else the sheet's ``height_m`` (no length unit differs by less than a factor 1.2)."""
    wanted = metres_per_unit / ratio
    name, mpu = min(KNOWN_UNITS.items(), key=lambda kv: abs(math.log(kv[1] / wanted)))
    if abs(math.log(mpu / wanted)) < math.log(1.3) and abs(math.log(mpu / metres_per_unit)) > 1e-6:
        return f"the file is likely in {name} (metres_per_unit {mpu:.6g}); check metres_per_unit"
    return (
        f"no length unit explains it (metres_per_unit would have to be {wanted:.4g}); check "
        "the sheet's height_m (and body_mass_kg) for this player"
    )


def height_gate(case_id: str, skeleton: dict, height_m: float | None, metres_per_unit) -> dict:
    """Skeleton stature against the sheet's height_m (see the module notes)."""
    est = standing_height_m(skeleton)
    gate = "standing_height"
    if est is None or not height_m:
        return gate_row(
            case_id,
            "import",
            gate,
            "not available",
            unit="ratio",
            message="no skeleton in the pose file (or no height_m)",
        )
    ratio = est / float(height_m)
    dev = max(ratio, 1.0 / ratio) if ratio > 0 else float("inf")
    status = _grade(dev, 1.0 + HEIGHT_WARN, HEIGHT_FAIL)
    message = (
        f"the skeleton's legs imply a standing height of {est:.3g} m, the sheet's height_m is "
        f"{float(height_m):g} m (ratio {ratio:.3g})"
    )
    if status != "pass" and metres_per_unit:
        message += f"; {likely_unit(float(metres_per_unit), ratio)}"
    return gate_row(
        case_id,
        "import",
        gate,
        status,
        ratio,
        warn_at=1.0 + HEIGHT_WARN,
        fail_at=HEIGHT_FAIL,
        unit="ratio",
        message=message,
    )


def frame_rate_gate(case_id: str, file_frame_time_s: float | None, sheet_rate_hz) -> dict:
    """The sheet's frame_rate_hz against the file's own (BVH Frame Time, CSV time step)."""
    gate = "frame_rate"
    if not file_frame_time_s:
        return gate_row(case_id, "import", gate, "not available", unit="ratio")
    file_rate = 1.0 / float(file_frame_time_s)
    if not sheet_rate_hz:
        return gate_row(
            case_id,
            "import",
            gate,
            "pass",
            1.0,
            fail_at=1.0 + RATE_TOLERANCE,
            unit="ratio",
            message=f"the file's rate {file_rate:.6g} Hz is used",
        )
    ratio = float(sheet_rate_hz) / file_rate
    dev = max(ratio, 1.0 / ratio)
    ok = dev <= 1.0 + RATE_TOLERANCE
    message = (
        f"the sheet's frame_rate_hz {float(sheet_rate_hz):g} Hz and the file's "
        f"{file_rate:.6g} Hz (frame time {float(file_frame_time_s):.6g} s)"
    )
    if not ok:
        message += (
            " disagree; give the true rate in the sheet, or correct the file's Frame Time and "
            "leave frame_rate_hz empty"
        )
    return gate_row(
        case_id,
        "import",
        gate,
        "pass" if ok else "fail",
        ratio,
        fail_at=1.0 + RATE_TOLERANCE,
        unit="ratio",
        message=message,
    )


def track_bound_gates(case_id: str, data: pd.DataFrame, frame_time_s: float) -> list[dict]:
    """Model coordinates against physical bounds: root position and angular velocities."""
    rows = []
    pos_cols = [c for c in data.columns if c.endswith("_m") and c != "time_s"]
    pos = data[pos_cols].to_numpy(float)
    worst = float(np.max(np.abs(pos))) if pos.size else 0.0
    if not worst <= MAX_POSITION_M:
        frame, k = (int(i) for i in np.argwhere(~(np.abs(pos) <= MAX_POSITION_M))[0])
        rows.append(
            gate_row(
                case_id,
                "import",
                "position_bound",
                "fail",
                worst,
                fail_at=MAX_POSITION_M,
                unit="m",
                message=f"row {frame} (time {data['time_s'].iloc[frame]:.6g} s), column "
                f"{pos_cols[k]!r}: {pos[frame, k]:.6g} m, beyond {MAX_POSITION_M:g} m",
            )
        )
    else:
        rows.append(
            gate_row(
                case_id, "import", "position_bound", "pass", worst, fail_at=MAX_POSITION_M, unit="m"
            )
        )
    ang_cols = [c for c in data.columns if c.endswith("_rad")]
    ang = data[ang_cols].to_numpy(float)
    if len(ang) >= 2 and frame_time_s > 0:
        rate = np.abs(np.diff(ang, axis=0)) / frame_time_s
        worst = float(np.max(rate)) if np.isfinite(rate).all() else float("inf")
        if not worst <= MAX_ANGULAR_VELOCITY_RAD_S:
            frame, k = (int(i) for i in np.argwhere(~(rate <= MAX_ANGULAR_VELOCITY_RAD_S))[0])
            rows.append(
                gate_row(
                    case_id,
                    "import",
                    "angular_velocity_bound",
                    "fail",
                    worst,
                    fail_at=MAX_ANGULAR_VELOCITY_RAD_S,
                    unit="rad/s",
                    message=f"row {frame + 1} (time {data['time_s'].iloc[frame + 1]:.6g} s), "
                    f"column {ang_cols[k]!r}: {rate[frame, k]:.4g} rad/s from the row before, "
                    f"beyond {MAX_ANGULAR_VELOCITY_RAD_S:g} rad/s; "
                    + rate_hint(ang[:, k], rate[:, k]),
                )
            )
        else:
            rows.append(
                gate_row(
                    case_id,
                    "import",
                    "angular_velocity_bound",
                    "pass",
                    worst,
                    fail_at=MAX_ANGULAR_VELOCITY_RAD_S,
                    unit="rad/s",
                )
            )
    return rows


#: An angle column spanning more than this (rad, four turns) is likely in degrees.
DEGREE_SPAN_RAD = 4.0 * math.pi


def rate_hint(angle_rad: np.ndarray, rate_rad_s: np.ndarray) -> str:
    """The likely cause of an angular rate beyond the bound in one column: angles in degrees
    read as radians (the column spans more than :data:`DEGREE_SPAN_RAD`), a jump at a few
    frames, or a wrong frame rate (the bound exceeded in many frames)."""
    span = float(np.nanmax(angle_rad) - np.nanmin(angle_rad))
    if span > DEGREE_SPAN_RAD:
        return (
            f"the column spans {span:.4g} rad ({span / (2 * math.pi):.3g} turns): the angles "
            "are likely in degrees, not radians (check the file's angle unit)"
        )
    n = int(np.sum(~(rate_rad_s <= MAX_ANGULAR_VELOCITY_RAD_S)))
    if n <= 4:
        return (
            f"a jump in the data at {n} step(s) (a glitch too heavy to repair, see "
            "gates.glitch_* in config/README.md)"
        )
    return f"in {n} steps: a wrong frame rate (too high) or noise in the data"


def _sheet_time(case: dict, column: str) -> float | None:
    """A time column of the sheet's row, None where it is empty (None or NaN)."""
    value = case.get(column)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    return float(value)


def time_gates(case_id: str, time_s: np.ndarray, case: dict) -> list[dict]:
    """The sheet's ic_time_s, contact_end_s and window inside the track's time span."""
    t0, t1 = float(time_s[0]), float(time_s[-1])
    rows = []
    for column in ("ic_time_s", "contact_end_s", "window_start_s", "window_end_s"):
        value = _sheet_time(case, column)
        if value is None:
            continue
        inside = t0 <= float(value) <= t1
        message = f"column {column!r}: {float(value):g} s, the track spans {t0:g} to {t1:g} s"
        if not inside:
            message += " (in the pose file's time, frame k at k / rate)"
        rows.append(
            gate_row(
                case_id,
                "import",
                f"{column}_inside_track",
                "pass" if inside else "fail",
                float(value),
                unit="s",
                message=message,
            )
        )
    return rows + window_gates(case_id, t0, t1, case)


def window_gates(case_id: str, t0: float, t1: float, case: dict) -> list[dict]:
    """The sheet's ic_time_s and contact_end_s inside the case's window (window_start_s to
    window_end_s, each defaulting to the track's own end ``t0``/``t1``), when it has one."""
    lo, hi = case.get("window_start_s"), case.get("window_end_s")
    if lo is None and hi is None:
        return []
    lo = t0 if lo is None else float(lo)
    hi = t1 if hi is None else float(hi)
    rows = []
    for column in ("ic_time_s", "contact_end_s"):
        value = _sheet_time(case, column)
        if value is None:
            continue
        inside = lo <= float(value) <= hi
        message = f"column {column!r}: {float(value):g} s, the window spans {lo:g} to {hi:g} s"
        if not inside:
            message += (
                " (window_start_s, window_end_s): move the window to include it or correct it"
            )
        rows.append(
            gate_row(
                case_id,
                "import",
                f"{column}_inside_window",
                "pass" if inside else "fail",
                float(value),
                unit="s",
                message=message,
            )  # fmt: skip
        )
    return rows


def gimbal_gate(case_id: str, gimbal_frames: dict | None) -> dict:
    """Frames near gimbal lock of the hips, knees and ankles (warning only)."""
    if gimbal_frames is None:
        return gate_row(case_id, "import", "gimbal_lock", "not available", unit="frames")
    legs = {j: n for j, n in gimbal_frames.items() if j.split("_")[-1] in GIMBAL_JOINTS}
    total = float(sum(legs.values()))
    others = {j: n for j, n in gimbal_frames.items() if j not in legs}
    message = f"frames within 10 deg of gimbal lock: {legs or 'none'} (legs)" + (
        f", {others} (other joints, not graded)" if others else ""
    )
    return gate_row(
        case_id,
        "import",
        "gimbal_lock",
        "warn" if total else "pass",
        total,
        warn_at=0.0,
        unit="frames",
        message=message,
    )


def ik_residual_gate(case_id: str, quality: dict) -> dict | None:
    """The fit residual of a trc or keypoints case (None for other formats): the RMS over the
    frames of the worst keypoint's distance from its fitted place (mm), against the
    ``import.keypoints`` thresholds kept in the quality block."""
    rms = quality.get("ik_residual_rms_mm")
    if not rms:
        return None
    limits = quality["ik_residual_gate_mm"]
    worst = max(rms, key=rms.get)
    value = float(rms[worst])
    status = _grade(value, float(limits["warn"]), float(limits["fail"]))
    median = float(np.median(list(rms.values())))
    message = (
        f"RMS fit residual over the frames: worst keypoint {worst} {value:.3g} mm, median of "
        f"the {len(rms)} keypoints {median:.3g} mm (keypoint set {quality.get('keypoint_set')})"
    )
    if status != "pass":
        message += "; check that keypoint's column, the keypoint set or the sheet's height_m"
    return gate_row(
        case_id,
        "import",
        "ik_residual",
        status,
        value,
        warn_at=float(limits["warn"]),
        fail_at=float(limits["fail"]),
        unit="mm",
        message=message,
    )


def import_gates(case: dict, track) -> list[dict]:
    """Every import gate of an imported pose track (a :class:`aclmoments.formats.pose.PoseTrack`).

    ``case``: the case's sheet fields (case_id, height_m, frame_rate_hz, metres_per_unit and
    the times, whichever are present). Returns the rows; :func:`check_import` raises on a
    failure.
    """
    cid = case["case_id"]
    quality = track.quality or {}
    data = track.data
    file_dt = quality.get("source_frame_time_s", quality.get("frame_time_s"))
    dt = float(quality.get("frame_time_s") or np.median(np.diff(data["time_s"])))
    rows = [frame_rate_gate(cid, file_dt, case.get("frame_rate_hz"))]
    rows.append(height_gate(cid, track.skeleton, case.get("height_m"), case.get("metres_per_unit")))
    rows += track_bound_gates(cid, data, dt)
    rows += time_gates(cid, data["time_s"].to_numpy(float), case)
    rows.append(gimbal_gate(cid, quality.get("gimbal_frames")))
    residual = ik_residual_gate(cid, quality)
    if residual is not None:
        rows.append(residual)
    return rows


def check_import(case: dict, track, *, source: str, before: list[dict] = ()) -> list[dict]:
    """:func:`import_gates`, raising :class:`ImportGateError` naming ``source`` at a failed
    gate; otherwise the rows (``before``, e.g. :func:`check_bvh_values`' rows, first)."""
    rows = list(before) + import_gates(case, track)
    raise_on_failure(rows, source)
    return rows


def check_bvh_values(case: dict, motion: BvhMotion, *, source: str) -> list[dict]:
    """:func:`bvh_value_gates`, raising :class:`ImportGateError` at a channel beyond its bound
    (the rows go on to :func:`check_import` as ``before``)."""
    first = 1 if case.get("drop_first_frame") else 0
    scale = float(case.get("metres_per_unit") or 1.0)
    rows = bvh_value_gates(case["case_id"], motion, scale, first)
    # Values beyond the bounds stop the case here; a speed beyond its bound is reported after
    # the import, with the height gate that may explain it (a wrong unit).
    raise_on_failure([r for r in rows if r["gate"] != "point_speed"], source)
    return rows


def case_gates(import_rows: list[dict] | None, physics_rows: list[dict]) -> pd.DataFrame:
    """All rows of one case (import gates from pose.parquet's metadata, then physics)."""
    return rows_frame(list(import_rows or []) + list(physics_rows))


def worst_status(rows: Iterable[dict]) -> str:
    order = {"pass": 0, "not available": 0, "warn": 1, "fail": 2}
    worst = max((order[r["status"]] for r in rows), default=0)
    return ("pass", "warn", "fail")[worst]


def markdown_table(table: pd.DataFrame) -> str:
    """The QC table as Markdown: a summary line per case, then every gate."""
    lines = ["# Quality gates", ""]
    if table.empty:
        return "\n".join(lines + ["No cases.", ""])
    lines += ["| case | result | failed gates | warnings |", "|---|---|---|---|"]
    for cid, group in table.groupby("case_id", sort=False):
        rows = group.to_dict("records")
        bad = ", ".join(r["gate"] for r in rows if r["status"] == "fail") or "-"
        warn = ", ".join(r["gate"] for r in rows if r["status"] == "warn") or "-"
        lines.append(f"| {cid} | {worst_status(rows).upper()} | {bad} | {warn} |")
    lines += [
        "",
        "| case | stage | gate | status | value | warn at | fail at | unit | message |",
        "|---|---|---|---|---|---|---|---|---|",
    ]

    def fmt(x):
        return "" if not math.isfinite(x) else f"{x:.4g}"

    for r in table.to_dict("records"):
        msg = str(r["message"]).replace("|", "/")
        lines.append(
            f"| {r['case_id']} | {r['stage']} | {r['gate']} | {r['status']} | {fmt(r['value'])} "
            f"| {fmt(r['warn_at'])} | {fmt(r['fail_at'])} | {r['unit']} | {msg} |"
        )
    return "\n".join(lines) + "\n"
