"""The injured foot's stance under the consistent estimator: its start before a
frame-quantised IC (:func:`lead_stance`), its end where the COM turns ballistic or where the
fitted force ends it, never while the foot stays on the ground with the other foot down
(:func:`takeoff_candidates`), and the consistent total force of the stance
(:func:`consistent_total`).

See "Contact phases" and "Total force" in the docstring of :mod:`aclmoments.estimation.grf`.
"""

from __future__ import annotations

import numpy as np

from ..conventions import G_M_S2
from ..physics.loads import intervals
from ..physics.sole import lowest_sole_height
from .consistent_fit import consistent_grf, consistent_takeoff
from .contact import interval_times, refine_stance_end
from .force_sharing import support_point
from .grf_settings import GrfSettings

#: A detected contact of the injured foot that starts this long after its stance's force and
#: height end is its next step; closer, it is the same stance broken by pose noise (s).
NEXT_STEP_GAP_S = 0.05
#: The take-off search scores every this-many-th candidate end first
#: (:func:`consistent_takeoff`), then the candidates around the best of them: fewer than
#: half of the candidates are scored, and the end is the exhaustive search's where the score
#: falls smoothly toward its minimum.
TAKEOFF_COARSE = 4


def lead_stance(
    time_s: np.ndarray,
    contact: dict[str, np.ndarray],
    info: dict,
    injured_side: str,
    dt: float,
    frame_s: float,
    ic_lead_frames: float,
) -> None:
    """Start the injured foot's stance ``ic_lead_frames`` pose frames (``frame_s`` s each)
    before IC, on the samples (``dt`` s apart) of ``time_s``, but never into an earlier
    contact. Updates ``contact[injured_side]`` (N,) bool and the stance entries of ``info``
    (``stance_indices``, ``stance_lead_s``, ``contact_intervals_s``) in place.

    IC is the first pose frame with the foot down: the contact itself began after the frame
    before. The stance (and the fit's loaded interval) starts there, so the fit is free to
    place the onset of force inside that frame interval."""
    i0, i1 = info["stance_indices"]
    lead = int(round(ic_lead_frames * frame_s / dt))
    earlier = [b for a, b in intervals(contact[injured_side]) if b <= i0 - 1]
    start = max(0, i0 - lead, earlier[-1] + 1 if earlier else 0)
    contact[injured_side][start:i0] = True
    info["stance_indices"] = [int(start), int(i1)]
    info["stance_lead_s"] = float((i0 - start) * dt)
    info["contact_intervals_s"][injured_side] = interval_times(time_s, contact[injured_side])


def _fit_loads(
    time_s: np.ndarray,
    pos: np.ndarray,
    mass_kg: float,
    sole: dict[str, dict[str, np.ndarray]],
    contact: dict[str, np.ndarray],
    ground_m: float,
    settings: GrfSettings,
    raw_com: tuple[np.ndarray, np.ndarray] | None,
) -> tuple[np.ndarray, dict]:
    """The consistent total force (N, 3), N, and its diagnostics (:func:`consistent_grf`)
    for the contacts ``contact[side]`` (N,) bool as they stand: loaded where a foot is down,
    the lean prior through the support point on the ground at ``ground_m`` (m), fitted to the
    raw pose frames' COM ``raw_com`` (else the smoothed COM ``pos`` (N, 3), m)."""
    return consistent_grf(
        time_s,
        pos,
        mass_kg,
        contact["left"] | contact["right"],
        settings.consistent_knot_s,
        settings.consistent_smoothing,
        *(raw_com if raw_com is not None else (None, None)),
        support_point_m=support_point(sole, contact, pos, ground_m),
        lean_weight=settings.lean_weight,
        impact=(settings.consistent_impact_s, settings.consistent_impact_relief),
        smoothing_fallback=settings.consistent_smoothing_fallback,
    )


def in_contact_band(
    sole_points: dict[str, np.ndarray],
    ground_m: float,
    settings: GrfSettings,
    level_m: float | np.ndarray = 0.0,
) -> np.ndarray:
    """Where (N,) bool the foot's lowest sole point (``sole_points[point]`` (N, 3), m) is
    inside the contact band: less than ``height_threshold_m`` above ``ground_m``, or less
    than that above where the foot stood, ``level_m`` (m above ``ground_m``, a number or
    (N,): :func:`standing_level`).

    The ground is set once for the trial (near IC, or from the whole track); a video track's
    planted foot drifts centimetres above it over a long stance (to 9 cm in the video stick
    landings of the validation draws, with the foot at rest), which is not a lift-off."""
    height = lowest_sole_height(sole_points) - ground_m
    threshold = settings.height_threshold_m
    return (height < threshold) | (height - level_m < threshold)


def band_after_end(
    sole_points: dict[str, np.ndarray],
    ground_m: float,
    settings: GrfSettings,
    level_m: np.ndarray,
    end: int,
) -> np.ndarray:
    """The contact band (N,) bool of :func:`in_contact_band` about where the foot stood
    (``level_m`` (N,), :func:`standing_level` over ``takeoff_rise_s``) before the sample
    ``end`` (a stance's force-and-height end)."""
    return in_contact_band(
        sole_points, ground_m, settings, level_m[min(int(end), len(level_m) - 1)]
    )


def standing_level(
    sole_points: dict[str, np.ndarray], ground_m: float, window_s: float, dt_s: float
) -> np.ndarray:
    """Where the foot stood before each sample (N,), m above ``ground_m``: the median height
    of its lowest sole point (``sole_points[point]`` (N, 3), m) over the ``window_s`` before
    the sample (the first sample's height before the record), at least 0 (the ground)."""
    height = lowest_sole_height(sole_points) - ground_m
    window = max(1, int(round(window_s / dt_s)))
    padded = np.concatenate([np.full(window, height[0]), height])
    before = np.lib.stride_tricks.sliding_window_view(padded, window)[: len(height)]
    return np.maximum(np.median(before, axis=1), 0.0)


def _first_from(mask: np.ndarray, i: int) -> int:
    """The first index from ``i`` on where ``mask`` (N,) bool holds, or N."""
    hits = np.flatnonzero(mask[i:])
    return i + int(hits[0]) if hits.size else len(mask)


def force_end_disputed(
    contact: dict[str, np.ndarray], injured_side: str, info: dict, band: np.ndarray | None = None
) -> bool:
    """Whether the force rule (:func:`~aclmoments.estimation.contact.stance_end`) ended the
    injured foot's stance ``info["stance_indices"]`` and the foot is detected on the ground
    again (``contact[injured_side]`` (N,) bool) before the other foot comes down. With the
    other foot in the air the body has then either hopped on the injured foot or never left
    it, and the averaged Newton force cannot tell which: the noise of a video COM's second
    derivative pulls it under the threshold under a foot that stays planted while the track
    lifts that foot out of the speed criterion. Also where the foot never left the contact
    band (``band`` (N,) bool, :func:`in_contact_band`) between that end and its next detected
    contact, whatever the other foot's track did in between (a video track's other foot can
    touch down early, and the planted foot's slides out of the speed criterion). The fit's
    take-off search tells them apart (after a take-off the COM is ballistic)."""
    source = str(info.get("contact_end_source", ""))
    if not source.startswith("detected: the vertical force") or not info.get("stance_indices"):
        return False
    other = "left" if injured_side == "right" else "right"
    i1 = int(info["stance_indices"][1])
    other_down = _first_from(contact[other], i1)
    later = [a for a, _ in intervals(contact[injured_side]) if a > i1]
    if any(a < other_down for a in later):
        return True
    # The foot never left the contact band (``band`` (N,) bool) before it was detected down
    # again: the same stance, whatever the other foot's track did in between.
    return band is not None and bool(later) and bool(np.all(band[i1 : later[0]]))


def takeoff_candidates(
    sole_points: dict[str, np.ndarray],
    other_contact: np.ndarray,
    ground_m: float,
    dt_s: float,
    settings: GrfSettings,
    own_contact: np.ndarray | None = None,
    *,
    level_m: np.ndarray | None = None,
    clearance_m: float | None = None,
) -> np.ndarray:
    """Where (N,) bool the injured foot's stance may end. A take-off lifts the foot: where
    the foot is detected down again later (``own_contact`` (N,) bool), it must leave the
    contact band after the candidate before that, the band taken about where the foot stood
    over the ``takeoff_rise_s`` before the candidate (:func:`in_contact_band`,
    :func:`standing_level`; its lowest sole point from ``sole_points[point]`` (N, 3)). A
    track whose foot dips out of the contact detection and back while it stays at the height
    it stood at has not taken off, however well a short ballistic stretch fits a video COM's
    noise. (Without a later contact the record may end before the foot clears the band after
    a take-off: no such condition.) Where the other foot (``other_contact``
    (N,) bool) comes down within ``takeoff_rise_s`` after the candidate, the foot must leave
    the band within that time: a foot that stays on the ground stays in stance, whatever the
    other foot does; with both feet down the COM path cannot tell which foot carries the
    load, so a stance is never handed over at the other foot's touchdown. ``level_m`` (N,)
    and ``clearance_m``: the :func:`standing_level` over ``takeoff_rise_s`` and the
    :func:`lift_clearance` of ``own_contact`` where the caller has them already."""
    height = lowest_sole_height(sole_points) - ground_m
    n = len(height)
    level = (
        standing_level(sole_points, ground_m, settings.takeoff_rise_s, dt_s)
        if level_m is None
        else level_m
    )
    # Out of the band about the candidate's level: above threshold + level (level >= 0).
    lift = settings.height_threshold_m + level
    rise = max(1, int(round(settings.takeoff_rise_s / dt_s)))
    idx = np.arange(n)
    ahead = np.minimum(idx + rise + 1, n)
    count = np.concatenate([[0], np.cumsum(np.asarray(other_contact, bool))])
    other_lands = count[ahead] - count[idx] > 0
    padded = np.concatenate([height, np.full(rise, -np.inf)])
    peak_soon = np.lib.stride_tricks.sliding_window_view(padded[1:], rise).max(axis=1)
    starts = np.zeros(n, bool)
    if own_contact is not None:
        starts[[a for a, _ in intervals(np.asarray(own_contact, bool)) if a > 0]] = True
    # A later contact: the foot must have risen above where it stood before it, by more than
    # its track's scatter while down (to the record's end the track may end before the foot
    # clears anything after a take-off).
    later = np.cumsum(starts[::-1])[::-1] - starts > 0
    clear = level + (lift_clearance(height, own_contact) if clearance_m is None else clearance_m)
    lifts_first = ~later | (peak_before_next_start(height, starts) >= clear)
    return lifts_first & (~other_lands | (peak_soon >= lift))


#: A foot has lifted off where it rises this many robust SDs of its height while detected
#: down above where it stood ...
LIFT_NOISE_SDS = 3.0
#: ... and at least this much (m): a lab track's scatter is a millimetre or two.
MIN_LIFT_M = 0.01


def lift_clearance(height_m: np.ndarray, contact: np.ndarray | None) -> float:
    """How far (m) a foot must rise above where it stood to have left the ground: LIFT_NOISE_SDS
    robust SDs (1.4826 x the median absolute deviation) of its sole height ``height_m`` (N,)
    over its detected contact ``contact`` (N,) bool, at least MIN_LIFT_M (that scatter is
    1-2 mm at lab quality, about 1 cm for a video track's planted foot in the validation
    draws)."""
    if contact is None or not np.any(contact):
        return MIN_LIFT_M
    down = np.asarray(height_m, float)[np.asarray(contact, bool)]
    spread = 1.4826 * float(np.median(np.abs(down - np.median(down))))
    return max(MIN_LIFT_M, LIFT_NOISE_SDS * spread)


def peak_before_next_start(height_m: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """For each sample ``i`` (N,), the largest ``height_m`` (N,) over the samples after it and
    before the first sample after it where ``starts`` (N,) bool holds (or the record's end);
    -inf where there are none."""
    n = len(height_m)
    out = np.full(n, -np.inf)
    # Segments [a, b) between starts: sample i of a segment looks at (i, b).
    bounds = [0, *np.flatnonzero(starts).tolist(), n]
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        if b - a > 1:
            out[a : b - 1] = np.maximum.accumulate(height_m[a + 1 : b][::-1])[::-1]
    return out


def _search_takeoff(
    time_s: np.ndarray,
    pos: np.ndarray,
    mass_kg: float,
    contact: dict[str, np.ndarray],
    info: dict,
    injured_side: str,
    settings: GrfSettings,
    raw_com: tuple[np.ndarray, np.ndarray] | None,
    dt: float,
    sole: dict[str, dict[str, np.ndarray]],
    level_m: np.ndarray,
) -> None:
    """End the injured foot's stance where the laws of motion put it: the COM (``pos``
    (N, 3), m; fitted on ``raw_com`` where given) is ballistic after take-off
    (:func:`consistent_takeoff`); the force and height rule only bounds the search from
    below, and while the other foot is down only a candidate after which the injured foot
    leaves the ground may end it (:func:`takeoff_candidates`; ``sole`` its sole points,
    ``level_m`` (N,) where the injured foot stood: :func:`standing_level`).
    Updates ``contact[injured_side]`` (N,) bool and the stance entries of ``info``
    (``stance_indices``, ``contact_end_source``, ``stance_rule``, the take-off diagnostics,
    ``contact_intervals_s``) in place."""
    i0, i1 = info["stance_indices"]
    other = "left" if injured_side == "right" else "right"
    first = i0 + max(1, int(round(settings.min_contact_s / dt)))
    n = len(time_s)
    gap = int(round(NEXT_STEP_GAP_S / dt))
    band = band_after_end(sole[injured_side], info["ground_height_m"], settings, level_m, i1)
    end = min(i1, n)
    # The search ends where the injured foot's next step begins: a detected contact that
    # starts more than NEXT_STEP_GAP_S after the force-and-height end, after the foot has
    # left the contact band and after the other foot has touched down since that end.
    # Earlier, a later contact of the injured foot is either a hop on it or the same stance
    # broken by pose noise (a video track's planted foot drifts by centimetres): the fit
    # tells them apart, scoring each candidate end with those contacts loaded, and they stay
    # contacts where the chosen end falls before them.
    bound = max(end + gap, _first_from(~band, end), _first_from(contact[other], end))
    runs = [(a, b) for a, b in intervals(contact[injured_side]) if a >= i1]
    later = [a for a, _ in runs if a > bound]
    last = later[0] if later else n
    between = np.zeros(n, bool)
    for a, b in runs:
        if a < last:
            between[a:b] = True
    # How far the foot must rise to have taken off where it is detected down again later.
    height = lowest_sole_height(sole[injured_side]) - info["ground_height_m"]
    clearance = lift_clearance(height, contact[injured_side])
    allowed = takeoff_candidates(
        sole[injured_side],
        contact[other],
        info["ground_height_m"],
        dt,
        settings,
        contact[injured_side],
        level_m=level_m,
        clearance_m=clearance,
    )
    i_end, takeoff = consistent_takeoff(
        time_s,
        pos,
        mass_kg,
        contact[other] | between,
        i0,
        first,
        last,
        settings.consistent_knot_s,
        *(raw_com if raw_com is not None else (None, None)),
        smoothing=settings.consistent_smoothing,
        impact=(settings.consistent_impact_s, settings.consistent_impact_relief),
        coarse=TAKEOFF_COARSE,
        allowed=allowed,
    )
    contact[injured_side][i0:last] = between[i0:last]
    contact[injured_side][i0:i_end] = True
    info["stance_indices"] = [int(i0), int(i_end)]
    info["contact_end_source"] = (
        "detected: the take-off that best explains the COM path (generalised "
        "cross-validation of the consistent fit over candidate ends)"
        if i_end < len(time_s)
        else "end of the trial (the consistent fit finds no take-off)"
    )
    info["stance_rule"] = (
        "one interval from IC; ends at the take-off after which the COM path is "
        "ballistic (consistent fit)"
        + ("" if settings.takeoff == "fit" else ", where force and height did not end it")
    )
    info.update(takeoff)
    info["takeoff_lift_clearance_m"] = clearance
    info["contact_intervals_s"][injured_side] = interval_times(time_s, contact[injured_side])


def consistent_total(
    time_s: np.ndarray,
    pos: np.ndarray,
    mass_kg: float,
    sole: dict[str, dict[str, np.ndarray]],
    contact: dict[str, np.ndarray],
    info: dict,
    injured_side: str,
    settings: GrfSettings,
    contact_end_s: float | None,
    raw_com: tuple[np.ndarray, np.ndarray] | None,
    dt: float,
) -> np.ndarray:
    """The total force (N, 3), N, of ``estimator: consistent`` (:func:`_fit_loads`), with the
    injured foot's stance end searched on the fit (``takeoff: fit``, or a stance that force
    and height leave open to the end of the record: :func:`_search_takeoff`) or refined on the
    fitted force (``takeoff: force``). Updates ``contact`` and ``info`` (the stance and the
    fit's diagnostics) in place."""
    # With takeoff "force", a stance that the force and height rule runs to the end of
    # the record (the filtered force is biased toward body weight at the record's end,
    # so the rule cannot see a take-off in a short tail) ends where the fit does.
    stance = info.get("stance_indices")
    open_end = bool(stance) and stance[1] >= len(time_s)
    ground_m = info["ground_height_m"]
    ruled = contact_end_s is None and bool(info.get("stance_rule"))
    # Where the injured foot stood: the dispute's band and the search's candidates (once).
    level = (
        standing_level(sole[injured_side], ground_m, settings.takeoff_rise_s, dt)
        if ruled and stance
        else None
    )
    searched = ruled and (
        settings.takeoff == "fit"
        or open_end
        or (
            level is not None
            and force_end_disputed(
                contact,
                injured_side,
                info,
                band_after_end(sole[injured_side], ground_m, settings, level, stance[1]),
            )
        )
    )
    if searched:
        _search_takeoff(
            time_s, pos, mass_kg, contact, info, injured_side, settings, raw_com, dt, sole,
            level,
        )  # fmt: skip
    total, fit = _fit_loads(time_s, pos, mass_kg, sole, contact, ground_m, settings, raw_com)
    refine = contact_end_s is None and info.get("stance_rule") and not searched
    if refine and settings.takeoff == "force":
        # The stance end found on the averaged Newton force, refined on the fitted force:
        # with the COM ballistic after it, the fit's own vertical force shows take-off.
        i0, i1 = info["stance_indices"]
        stance = np.zeros(len(time_s), bool)
        stance[i0:i1] = True
        bw = mass_kg * G_M_S2
        i_end = refine_stance_end(stance, total[:, 2], settings.stance_end_force_bw * bw)
        if i_end is not None:
            contact[injured_side][i_end:i1] = False
            info["stance_indices"] = [int(i0), int(i_end)]
            info["contact_end_source"] += "; refined on the consistent fit's force"
            info["contact_intervals_s"][injured_side] = interval_times(
                time_s, contact[injured_side]
            )
            total, fit = _fit_loads(
                time_s, pos, mass_kg, sole, contact, ground_m, settings, raw_com
            )
    info.update(fit)
    return total
