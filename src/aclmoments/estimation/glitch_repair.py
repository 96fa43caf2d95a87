"""Repair of short glitches of light segments in an imported pose track.

A tracker or a converter sometimes throws one joint for a frame or two (a wrist turned by
170 degrees in one frame and back in the next: a real CMU file's right wrist jumps at
114 rad/s once). The angular-velocity gate (:mod:`aclmoments.outputs.qc`) refuses such a
track, although a hand cannot move the knee moment measurably. Here a glitch is repaired
where physics allows:

Glitch
    A run of at most ``glitch_max_frames`` frames of one joint (its three angles) entered
    and left by steps beyond the angular-velocity bound, after which the joint is back where
    it was: the mean rate across the run, from the frame before to the frame after, is within
    the bound.

Step
    A jump that does not come back: a run of at most ``glitch_max_frames`` consecutive frames
    entered beyond the bound, after which the joint stays where the jump left it (a converter's
    or tracker's reset of a hand). It is spread over the shortest window around it, widened a
    frame on each side at a time, whose mean rate is at most :data:`STEP_RATE_FRACTION` of
    the bound: the joint gets where the data say at a speed a joint can have.

Effect bound
    Rotating a joint by an angle ``theta`` moves each segment ``i`` of its subtree (mass
    ``m_i``, centre of mass at most ``r_i`` from the joint centre along the chain) by at most
    ``2 r_i sin(theta / 2)``, and the moment its weight exerts about any joint by at most
    ``m_i g`` times that. Over body weight times height:
    ``effect = 100 sum_i m_i 2 r_i sin(theta / 2) / (M H)`` % BW x height, ``theta`` the largest
    difference of the joint's angles from the interpolation, summed over its three angles (at
    most pi). Masses and centres of mass are de Leva's (male table, the heavier distal limbs)
    on the track's segment lengths (else on ``height_m``). Measured on the CMU sample (one frame
    at 0.5 s, in stance, the change of the injured knee and ankle moments against the clean
    file): a 170 degree wrist glitch 0.01 % BW x height (the bound 0.05), the whole arm at
    the shoulder by 60 degrees 0.25 (bound 0.8), by 170 degrees 1.1 (bound 1.7).
    A segment below a knee or an ankle (a shank or a foot, moved by a hip, knee or ankle
    glitch, or the root) enters those joints' moments through its own acceleration, which the
    bound does not cover: such glitches are never repaired.

Repair
    A glitch or step whose bound stays below ``glitch_max_effect_pct_bwh`` is replaced by the
    linear interpolation of the joint's angles between the frames before and after it, logged as a
    warning, listed in ``repaired_glitches`` of the track's quality (pose.parquet's metadata) and
    reported by the ``glitch_repair`` gate (a warning). Heavier glitches are left to the gates
    and refuse the case, the ``glitch_repair`` row saying why.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pandas as pd

from .. import conventions as cv

log = logging.getLogger(__name__)

#: The segments whose motion enters the published knee and ankle moments directly.
DIRECT_SEGMENTS = frozenset(
    child for joint, (_, child) in cv.JOINTS.items() if joint.endswith(("_knee", "_ankle"))
)


def joint_coordinates() -> dict[str, tuple[str, ...]]:
    """Joint -> its angle columns (``{coordinate}_rad``), the root's rotations as ``root``."""
    out = {"root": tuple(f"{name}_rad" for name, _ in cv.ROOT_ROTATIONS)}
    for joint, hinges in cv.JOINT_HINGES.items():
        out[joint] = tuple(f"{name}_rad" for name, _ in hinges)
    return out


def subtree(joint: str) -> tuple[str, ...]:
    """The segments a joint moves: its child segment and every segment below it (all of them
    for the root)."""
    if joint == "root":
        return cv.SEGMENTS
    top = cv.JOINTS[joint][1]
    out = []
    for seg in cv.SEGMENTS:  # topological order: parents first
        if seg == top or cv.SEGMENT_PARENT.get(seg) in out:
            out.append(seg)
    return tuple(out)


#: A step is spread over a window whose mean rate is at most this fraction of the bound.
STEP_RATE_FRACTION = 0.5


def _step_window(angles, fast, k, frame_time_s, bound_rad_s, max_frames):
    """The window (first, last) rows, inclusive, to interpolate over for the step entered at
    row ``fast[k]`` (the rows ``fast`` entered beyond the bound), and the index in ``fast``
    of its last fast row; None when the fast run is longer than ``max_frames`` or no window
    inside the track slows it enough."""
    j = k
    while j + 1 < len(fast) and fast[j + 1] == fast[j] + 1 and fast[j + 1] - fast[k] < max_frames:
        j += 1
    if j + 1 < len(fast) and fast[j + 1] == fast[j] + 1:
        return None  # a fast run longer than max_frames: motion, not a step
    lo, hi, n = int(fast[k]) - 1, int(fast[j]), len(angles)
    if lo < 0:
        return None
    limit = STEP_RATE_FRACTION * bound_rad_s
    while np.any(np.abs(angles[hi] - angles[lo]) / ((hi - lo) * frame_time_s) > limit):
        if lo == 0 and hi == n - 1:
            return None
        lo, hi = max(lo - 1, 0), min(hi + 1, n - 1)
    return (lo + 1, hi - 1), j


def find_glitches(
    angles: np.ndarray,
    frame_time_s: float,
    bound_rad_s: float,
    max_frames: int,
    steps: bool = False,
):
    """Glitches in one joint's angles ``angles`` (N, 3), rad: a list of (first, last) rows
    (inclusive), and whether every step beyond the bound belongs to one of them. With
    ``steps``, a jump that does not come back is a glitch too, its rows the window of
    :func:`_step_window` (the rows to interpolate over)."""
    step = np.abs(np.diff(angles, axis=0)) / frame_time_s
    fast = np.flatnonzero(np.any(~(step <= bound_rad_s), axis=1)) + 1  # rows entered fast
    glitches, k = [], 0
    while k < len(fast):
        start = int(fast[k])
        found = None
        for j in range(k + 1, len(fast)):
            end = int(fast[j])  # the row where the track returns
            if end - start > max_frames:
                break
            mean = np.abs(angles[end] - angles[start - 1]) / ((end - start + 1) * frame_time_s)
            if start >= 1 and end < len(angles) and np.all(mean <= bound_rad_s):
                found = j
                break
        if found is None:
            window = _step_window(angles, fast, k, frame_time_s, bound_rad_s, max_frames)
            if not steps or window is None:
                return glitches, False
            (first, last), j = window
            if glitches and first <= glitches[-1][1] + 1:
                return glitches, False  # the window would overlap the previous glitch
            glitches.append((first, last))
            k = j + 1
            while k < len(fast) and fast[k] <= last + 1:  # the window's own fast rows
                k += 1
            continue
        glitches.append((start, int(fast[found]) - 1))
        k = found + 1
    return glitches, True


def segment_reach(height_m: float, skeleton: dict) -> dict[str, tuple[float, float]]:
    """Segment -> (mass fraction of the body, distance bound from its parent joint's centre
    to its centre of mass along the chain, m)."""
    from ..physics.anthropometry import segment_parameters

    lengths = {
        k: v for k, v in ((skeleton or {}).get("segment_lengths_m") or {}).items()
        if isinstance(v, int | float) and math.isfinite(v) and v > 0
    }  # fmt: skip
    try:
        table = segment_parameters(1.0, height_m, "male", lengths or None)
    except (TypeError, ValueError):
        table = segment_parameters(1.0, height_m, "male")
    rows = table.set_index("segment")
    com = np.linalg.norm(rows[["com_x_m", "com_y_m", "com_z_m"]].to_numpy(float), axis=1)
    return {
        seg: (float(rows.loc[seg, "mass_kg"]), float(com[k]), float(rows.loc[seg, "length_m"]))
        for k, seg in enumerate(rows.index)
    }


def effect_bound_pct_bwh(joint: str, theta_rad: float, height_m: float, reach: dict) -> float:
    """The effect bound of the module notes (% BW x height) of a glitch of ``joint`` by
    ``theta_rad``."""
    segments = subtree(joint)
    chord = 2.0 * math.sin(min(math.pi, theta_rad) / 2.0)
    total = 0.0
    for seg in segments:
        # Along the chain from the joint: the lengths of the segments above seg in the
        # subtree, then seg's own centre of mass.
        path, parent = reach[seg][1], cv.SEGMENT_PARENT.get(seg)
        while parent in segments:
            path += reach[parent][2]
            parent = cv.SEGMENT_PARENT.get(parent)
        total += reach[seg][0] * path * chord
    return 100.0 * total / height_m


def repair_glitches(
    case_id: str,
    data: pd.DataFrame,
    frame_time_s: float,
    height_m: float | None,
    skeleton: dict,
    settings: dict,
    bound_rad_s: float,
) -> tuple[pd.DataFrame, list[dict], list[dict]]:
    """The track ``data`` with its repairable glitches interpolated; the repairs (joint,
    rows, times, angle, effect bound) and the glitches left (with why)."""
    max_frames = int(settings["glitch_max_frames"])
    limit = float(settings["glitch_max_effect_pct_bwh"])
    repaired, left = [], []
    if max_frames < 1 or not height_m:
        return data, repaired, left
    out = data.copy()
    reach = None
    time_s = data["time_s"].to_numpy(float)
    for joint, columns in joint_coordinates().items():
        if not set(columns) <= set(data.columns):
            continue
        q = data[list(columns)].to_numpy(float)
        glitches, complete = find_glitches(q, frame_time_s, bound_rad_s, max_frames, steps=True)
        if not glitches or not complete:
            continue
        reach = reach or segment_reach(float(height_m), skeleton)
        for first, last in glitches:
            rows = np.arange(first, last + 1)
            lo, hi = first - 1, last + 1
            w = (time_s[rows] - time_s[lo]) / (time_s[hi] - time_s[lo])
            interp = q[lo] + w[:, None] * (q[hi] - q[lo])
            theta = float(np.max(np.sum(np.abs(q[rows] - interp), axis=1)))
            effect = effect_bound_pct_bwh(joint, theta, float(height_m), reach)
            direct = sorted(DIRECT_SEGMENTS & set(subtree(joint)))
            # A step leaves the joint elsewhere: its ends differ by more than one frame's
            # motion at the bound.
            moved = np.max(np.abs(q[hi] - q[lo])) > bound_rad_s * frame_time_s
            entry = {
                "joint": joint,
                "kind": "step" if moved else "glitch",
                "rows": [int(first), int(last)],
                "time_s": [float(time_s[first]), float(time_s[last])],
                "angle_rad": theta,
                "effect_bound_pct_bwh": effect,
            }
            if direct or effect > limit:
                entry["why"] = (
                    f"it moves the {', '.join(direct)}, whose motion enters the knee and ankle "
                    "moments directly" if direct else
                    f"its effect bound {effect:.3g} % BW x height exceeds {limit:g}"
                )  # fmt: skip
                left.append(entry)
                continue
            q[rows] = interp
            repaired.append(entry)
            log.warning(
                "case %s: %s of %s at rows %d-%d (%.4g-%.4g s, %.3g rad) interpolated: "
                "effect bound %.3g %% BW x height", case_id, entry["kind"], joint, first, last,
                time_s[first], time_s[last], theta, effect,
            )  # fmt: skip
        out[list(columns)] = q
    return out, repaired, left


def glitch_gate(case_id: str, repaired: list[dict], left: list[dict], limit: float) -> dict:
    """The ``glitch_repair`` row: a warning listing the repairs, a failure naming a glitch
    left (the angular-velocity gate refuses the track then), else a pass."""
    from ..outputs.qc import gate_row

    def describe(e):
        kind = "a step of " if e.get("kind") == "step" else ""
        return (
            f"{kind}{e['joint']} at rows {e['rows'][0]}-{e['rows'][1]} ({e['time_s'][0]:.4g} s, "
            f"{e['angle_rad']:.3g} rad, effect bound {e['effect_bound_pct_bwh']:.3g} % BW x height)"
        )

    if left:
        e = left[0]
        return gate_row(
            case_id, "import", "glitch_repair", "fail", e["effect_bound_pct_bwh"],
            fail_at=limit, unit="% BW x height",
            message=f"a glitch of {describe(e)} is not repaired: {e['why']}",
        )  # fmt: skip
    if repaired:
        return gate_row(
            case_id, "import", "glitch_repair", "warn",
            max(e["effect_bound_pct_bwh"] for e in repaired), warn_at=0.0, fail_at=limit,
            unit="% BW x height",
            message="interpolated: " + "; ".join(describe(e) for e in repaired),
        )  # fmt: skip
    return gate_row(case_id, "import", "glitch_repair", "pass", 0.0, fail_at=limit,
                    unit="% BW x height", message="no glitch")  # fmt: skip


def bvh_speed_gate(case: dict, motion, quality: dict, repaired: list[dict]) -> dict:
    """The ``point_speed`` gate of a BVH file (:func:`aclmoments.outputs.qc.bvh_value_gates`)
    with the points below each repaired joint (the BVH joint the preset maps it to, and every
    joint and end site under it) interpolated over the glitch's frames, as the repair moved
    them."""
    from ..formats.bvh import forward_kinematics
    from ..outputs.qc import _speed_gate

    first = 1 if case.get("drop_first_frame") else 0
    scale = float(case.get("metres_per_unit") or 1.0)
    with np.errstate(all="ignore"):
        pos, _ = forward_kinematics(motion)
    pos = pos * scale
    names = quality.get("bvh_names") or {}
    for entry in repaired:
        name = names.get(entry["joint"])
        if name is None or name not in motion.joint_names:
            continue
        top = motion.index(name)
        below = [j for j in range(len(motion.joints)) if _under(motion, j, top)]
        lo, hi = entry["rows"][0] + first - 1, entry["rows"][1] + first + 1
        w = (np.arange(lo + 1, hi) - lo) / (hi - lo)
        pos[lo + 1 : hi, below] = pos[lo, below] + w[:, None, None] * (
            pos[hi, below] - pos[lo, below]
        )
    return _speed_gate(case["case_id"], motion, pos, first)


def _under(motion, j: int, top: int) -> bool:
    """Whether joint ``j`` of the hierarchy lies strictly below joint ``top``."""
    parent = motion.joints[j].parent
    while parent >= 0:
        if parent == top:
            return True
        parent = motion.joints[parent].parent
    return False
