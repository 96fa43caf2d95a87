"""Contact phases of the feet from their sole points, and the injured foot's stance.

See "Contact phases" in the docstring of :mod:`aclmoments.estimation.grf`: per foot, contact where
a sole
point is both near the ground and slow (:func:`detect_contact`, cleaned by
:func:`clean_mask`); for the injured foot one stance from IC to a given end or to where force
or height end it (:func:`contact_phases`, :func:`stance_end`, :func:`refine_stance_end`).
"""

from __future__ import annotations

import numpy as np

from ..physics.loads import SIDES, intervals
from ..physics.sole import SOLE_POINTS
from .grf_settings import GrfSettings

#: Ground height when not configured: this percentile of the lowest sole point of both feet
#: over the trial (robust to the few samples that filter edges or noise push lower).
GROUND_PERCENTILE = 5.0
#: With a given IC the ground height is the injured foot's over this long after IC (s).
GROUND_STANCE_S = 0.1


def interval_times(time_s: np.ndarray, mask: np.ndarray) -> list[list[float]]:
    """The runs of ``mask`` (N,) bool as [first, last] sample times (s) of ``time_s``."""
    return [[float(time_s[a]), float(time_s[b - 1])] for a, b in intervals(mask)]


def clean_mask(mask: np.ndarray, dt_s: float, min_on_s: float, min_off_s: float) -> np.ndarray:
    """Fill gaps shorter than ``min_off_s``, then drop runs shorter than ``min_on_s``."""
    out = np.asarray(mask, bool).copy()
    for start, stop in intervals(~out):
        if start > 0 and stop < len(out) and (stop - start) * dt_s < min_off_s:
            out[start:stop] = True
    for start, stop in intervals(out):
        if (stop - start) * dt_s < min_on_s:
            out[start:stop] = False
    return out


def detect_contact(
    heights_m: np.ndarray,
    speeds_m_s: np.ndarray,
    ground_m: float,
    dt_s: float,
    settings: GrfSettings,
) -> np.ndarray:
    """Contact of one foot: some sole point is both near the ground and slow.

    ``heights_m`` and ``speeds_m_s`` (P, N): height and speed of each of the P sole points.
    """
    near = (np.asarray(heights_m) - ground_m) < settings.height_threshold_m
    slow = np.asarray(speeds_m_s) < settings.speed_threshold_m_s
    return clean_mask(np.any(near & slow, axis=0), dt_s, settings.min_contact_s, settings.min_gap_s)


def contact_phases(
    time_s: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    injured_side: str,
    settings: GrfSettings,
    ic_time_s: float | None = None,
    contact_end_s: float | None = None,
    newton_fz_N: np.ndarray | None = None,
    body_weight_N: float | None = None,
) -> tuple[dict[str, np.ndarray], dict]:
    """Contact masks of both feet and what decided them.

    ``sole[side][point]`` (N, 3): world positions of the sole points over time. With
    ``newton_fz_N`` (the vertical Newton force ``M (a_G - g)_z``, N) and ``body_weight_N`` the
    injured foot's stance is one interval: from IC (given, else the start of its first detected
    contact) to the given end, else to :func:`stance_end` (force or height, with hysteresis).
    """
    dt = float(np.median(np.diff(time_s)))
    heights = {s: np.stack([sole[s][p][:, 2] for p in SOLE_POINTS]) for s in SIDES}
    speeds = {
        s: np.stack(
            [np.linalg.norm(np.gradient(sole[s][p], dt, axis=0), axis=1) for p in SOLE_POINTS]
        )
        for s in SIDES
    }
    lowest = np.min(np.concatenate([heights[s] for s in SIDES]), axis=0)
    if settings.ground_height_m is not None:
        ground, ground_source = float(settings.ground_height_m), "config"
    elif ic_time_s is not None:
        # The floor is where the injured foot stands: the median of its lowest sole point
        # over the first GROUND_STANCE_S after the given IC (robust to the filter's edges
        # and to a foot that pose error puts below the floor elsewhere).
        first = (time_s >= ic_time_s - 1e-9) & (time_s <= ic_time_s + GROUND_STANCE_S)
        ground = float(np.median(np.min(heights[injured_side][:, first], axis=0)))
        ground_source = (
            f"median of the injured foot's lowest sole point over {GROUND_STANCE_S:g} s after IC"
        )
    else:
        ground = float(np.percentile(lowest, GROUND_PERCENTILE))
        ground_source = f"{GROUND_PERCENTILE:g}th percentile of the lowest sole point"
    contact = {s: detect_contact(heights[s], speeds[s], ground, dt, settings) for s in SIDES}
    info = {"ground_height_m": ground, "ground_height_source": ground_source}
    if newton_fz_N is not None and body_weight_N is not None:
        runs = intervals(contact[injured_side])
        if ic_time_s is not None:
            i0 = int(np.searchsorted(time_s, ic_time_s - 1e-9))
        elif runs:
            i0 = runs[0][0]
        else:
            i0 = None
        if i0 is not None:
            lowest_inj = np.min(heights[injured_side], axis=0)
            if contact_end_s is not None:
                i1, end_source = int(np.searchsorted(time_s, contact_end_s + 1e-9)), "cases sheet"
            else:
                i1, end_source = stance_end(
                    i0,
                    np.asarray(newton_fz_N, float),
                    lowest_inj - ground,
                    dt,
                    body_weight_N,
                    settings,
                )
            mask = contact[injured_side].copy()
            mask[:] = False
            # Detected contacts of the injured foot before IC and after the stance stay
            # (earlier and later steps).
            gap = max(1, int(round(settings.min_gap_s / dt)))
            for a, b in intervals(contact[injured_side]):
                if b <= i0 - gap or a >= i1 + gap:
                    mask[a:b] = True
            mask[i0:i1] = True
            contact[injured_side] = mask
            info["stance_indices"] = [int(i0), int(i1)]
            info["contact_end_source"] = end_source
            info["stance_rule"] = (
                f"one interval from IC; ends where the Newton vertical force stays below "
                f"{settings.stance_end_force_bw:g} BW for {settings.min_gap_s:g} s or the "
                f"lowest sole point rises {settings.stance_rise_m:g} m above the ground"
            )
        if ic_time_s is not None:
            info["ic_source"] = "cases sheet"
    elif ic_time_s is not None:
        near = clean_mask(
            np.any(heights[injured_side] - ground < settings.height_threshold_m, axis=0),
            dt,
            settings.min_contact_s,
            settings.min_gap_s,
        )
        contact[injured_side], end_source = _contact_from_ic(
            time_s, contact[injured_side], ic_time_s, contact_end_s, dt, near
        )
        info["ic_source"] = "cases sheet"
        info["contact_end_source"] = end_source
    runs = intervals(contact[injured_side])
    if ic_time_s is None:
        info["ic_source"] = "detected" if runs else "none: the injured foot never touches"
    info["ic_time_s"] = (
        float(ic_time_s) if ic_time_s is not None else float(time_s[runs[0][0]]) if runs else None
    )
    info["ic_index"] = (
        int(np.searchsorted(time_s, info["ic_time_s"] - 1e-9))
        if info["ic_time_s"] is not None
        else None
    )
    info["contact_intervals_s"] = {s: interval_times(time_s, contact[s]) for s in SIDES}
    return contact, info


def stance_end(
    i0: int,
    newton_fz_N: np.ndarray,
    lowest_above_ground_m: np.ndarray,
    dt_s: float,
    body_weight_N: float,
    settings: GrfSettings,
) -> tuple[int, str]:
    """End (exclusive index) of a stance that starts at ``i0``, and what ended it.

    Hysteresis: the stance started on the foot's position (or a given IC) and ends only on
    force or height: the first sample, at least ``min_contact_s`` after IC, from which the
    vertical Newton force, averaged over a centred window of ``stance_force_window_s``, stays
    below ``stance_end_force_bw`` body weights for ``min_gap_s``, or at which the lowest sole
    point is ``stance_rise_m`` above the ground. Sole speed plays no part (video noise makes
    soles "move"); the average keeps the noise of a differentiated video COM from ending it.
    """
    n = len(newton_fz_N)
    first = min(n, i0 + max(1, int(round(settings.min_contact_s / dt_s))))
    hold = max(1, int(round(settings.min_gap_s / dt_s)))
    width = max(1, int(round(settings.stance_force_window_s / dt_s)) | 1)
    fz = np.asarray(newton_fz_N, float)
    padded = np.pad(fz, width // 2, mode="edge")
    mean = np.convolve(padded, np.ones(width) / width, mode="valid")
    low = mean < settings.stance_end_force_bw * body_weight_N
    risen = np.asarray(lowest_above_ground_m) > settings.stance_rise_m
    # run length of `low` from each sample on
    run = np.zeros(n + 1, int)
    for i in range(n - 1, -1, -1):
        run[i] = run[i + 1] + 1 if low[i] else 0
    for i in range(first, n):
        if risen[i]:
            return i, "detected: the foot rises"
        if run[i] >= min(hold, n - i):
            return i, "detected: the vertical force falls below the threshold"
    return n, "end of the trial"


def refine_stance_end(
    stance: np.ndarray, fitted_fz_N: np.ndarray, threshold_N: float
) -> int | None:
    """Index where the (last) stance interval of ``stance`` ends by the fitted vertical force:
    the first sample after the force's peak in that interval from which it stays below
    ``threshold_N`` to the interval's end; None if it never does (or the interval is the
    trial's end with force still on)."""
    runs = intervals(stance)
    if not runs:
        return None
    a, b = runs[-1]
    fz = np.asarray(fitted_fz_N)[a:b]
    k = int(np.argmax(fz))
    above = np.flatnonzero(fz[k:] >= threshold_N)
    end = a + k + (int(above[-1]) + 1 if above.size else 0)
    return end if end < b else None


def _contact_from_ic(
    time_s: np.ndarray,
    detected: np.ndarray,
    ic_time_s: float,
    contact_end_s: float | None,
    dt: float,
    near: np.ndarray | None = None,
) -> tuple[np.ndarray, str]:
    """The injured foot's contact with a given IC: from IC to the given end, or to the end of
    the detected contact that overlaps the first 100 ms after IC; where noisy kinematics make
    the sole too fast for the speed criterion, to the end of the first run of ``near`` (a sole
    point near the ground, height alone) that overlaps that window. Detected contact just
    before IC that runs into it is replaced by the given IC. Returns the mask and how the end
    was found."""
    i0 = int(np.searchsorted(time_s, ic_time_s - 1e-9))
    source = "cases sheet"
    if contact_end_s is not None:
        i1 = int(np.searchsorted(time_s, contact_end_s + 1e-9))
    else:
        window = int(np.searchsorted(time_s, ic_time_s + 0.1))
        runs = [(a, b) for a, b in intervals(detected) if b > i0 and a < window]
        source = "detected"
        if not runs and near is not None:
            runs = [(a, b) for a, b in intervals(near) if b > i0 and a < window]
            source = "detected from sole height alone (the sole is never slow)"
        if not runs:
            raise ValueError(
                f"initial contact is given at {ic_time_s} s but no foot contact is detected in "
                "the 100 ms after it; give contact_end_s in the cases sheet or check the "
                "contact thresholds"
            )
        i1 = runs[0][1]
    out = detected.copy()
    for a, b in intervals(detected):
        if a < i0 <= b:  # a detected run leading into IC
            out[a:i0] = False
        if a < i1 < b and b > i0:  # a detected run going on past the given end
            out[i1:b] = False
    out[i0:i1] = True
    return out, source
