"""Consistency gates of the injured foot's initial contact (IC), given in the cases sheet,
taken from a measured force or detected, against the foot's own motion.

An IC that the foot's motion contradicts gives plausible but wrong moments: a sheet IC on a
foot in the air forces a stance on it, and the load of the whole body goes through a leg that
carries none. So before any output of the loads stage:

- the injured foot's lowest sole point at IC is within ``ic_sole_height_m`` of the ground and
  slowing (its speed over the ``IC_SPEED_WINDOW_S`` after IC below ``ic_speed_ratio_max`` times
  its speed over the same time before IC). The ground here is the ``GROUND_PERCENTILE``th
  percentile of the lowest sole point of both feet over the window, independent of the IC (the
  contact stage measures its ground from the foot after a given IC, which would put the
  ground under a foot in the air). The message gives the foot's height and the other foot's,
  and suggests the other side where that one is down;
- an IC detected (or measured) at the window's first sample is refused: the foot is already
  down when the data start, so the contact's start (and the impact) are not in the data;
- without any IC the messages of the ``initial_contact`` gate and of the simulation say what
  was searched and offer the sheet's ``ic_time_s`` and the window.

Measured on the shipped cases (rows of ``results/tables/qc.md``): heights at IC 0.00-0.07 m
(bmc_running 0.067 m, its plate's first loaded sample), speed ratios 0.16-0.83
(lab_cut_video, 50 Hz video); the left foot of ``drop_landing_lab`` at the sheet's IC, still in
the air (``tests/test_consistency_gates.py``): 0.34 m and 0.93. Each gate is also a row of
the case's QC table (``consistency_gates`` in the grf metadata).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..physics.loads import SIDES
from ..physics.sole import SOLE_POINTS
from .contact import GROUND_PERCENTILE

#: Windows before and after IC over which the lowest sole point's speeds are compared (s).
IC_SPEED_WINDOW_S = 0.05


class ContactGateError(InputError):
    """An initial contact that the injured foot's motion contradicts."""


def _row(case_id, gate, status, value, unit, message, warn_at=None, fail_at=None):
    from ..outputs.qc import gate_row

    return gate_row(
        case_id, "dynamics", gate, status, value, warn_at=warn_at, fail_at=fail_at, unit=unit,
        message=message,
    )  # fmt: skip


def raise_failed(case_id: str, rows: list[dict], source: str) -> None:
    """Raise :class:`ContactGateError` (one line: case, file, gate, message) at the first
    failed row."""
    for row in rows:
        if row["status"] == "fail":
            raise ContactGateError(
                f"case {case_id}: {source}: gate {row['gate']}: {row['message']}"
            )


def lowest_sole(sole: dict[str, dict[str, np.ndarray]], side: str) -> tuple[np.ndarray, np.ndarray]:
    """The height (N,) of the side's lowest sole point and the index (N,) of that point."""
    heights = np.stack([sole[side][p][:, 2] for p in SOLE_POINTS])
    return heights.min(axis=0), heights.argmin(axis=0)


def reference_ground_m(sole: dict[str, dict[str, np.ndarray]]) -> float:
    """The ground height independent of any IC: the ``GROUND_PERCENTILE``th percentile of
    the lowest sole point of both feet over the track (m)."""
    lowest = np.minimum(lowest_sole(sole, "left")[0], lowest_sole(sole, "right")[0])
    return float(np.percentile(lowest, GROUND_PERCENTILE))


def sole_speed_ratio(
    time_s: np.ndarray, sole: dict[str, dict[str, np.ndarray]], side: str, i: int
) -> float:
    """Mean speed of the foot's sole point lowest at sample ``i`` over the
    ``IC_SPEED_WINDOW_S`` after it over its mean speed over the same time before (NaN when
    either window is empty): below 1 the foot is slowing."""
    dt = float(np.median(np.diff(time_s)))
    n = max(1, int(round(IC_SPEED_WINDOW_S / dt)))
    k = int(lowest_sole(sole, side)[1][i])
    speed = np.linalg.norm(np.gradient(sole[side][SOLE_POINTS[k]], dt, axis=0), axis=1)
    before, after = speed[max(0, i - n) : i], speed[i : i + n]
    if not len(before) or not len(after) or before.mean() <= 0:
        return float("nan")
    return float(after.mean() / before.mean())


def ic_gates(
    case_id: str,
    time_s: np.ndarray,
    sole: dict[str, dict[str, np.ndarray]],
    side: str,
    diagnostics: dict,
    gates: dict,
    *,
    window: tuple[float | None, float | None] = (None, None),
) -> list[dict]:
    """The IC gates of the module notes: rows ``ic_sole_height``, ``ic_sole_slowing`` and
    ``ic_not_at_window_start`` (``diagnostics``: the loads' ``ic_time_s``, ``ic_index``,
    ``ic_source``; ``gates``: the config's ``gates`` section; ``window``: the sheet's window).
    None without an IC (the ``initial_contact`` physics gate and the simulation report it, with
    :func:`no_ic_message`)."""
    ic, i, how = (
        diagnostics.get("ic_time_s"),
        diagnostics.get("ic_index"),
        diagnostics.get("ic_source", ""),
    )
    if ic is None or i is None:
        return []
    other = "left" if side == "right" else "right"
    ground = reference_ground_m(sole)
    height = {s: float(lowest_sole(sole, s)[0][i] - ground) for s in SIDES}
    limit = float(gates["ic_sole_height_m"])
    near = height[side] <= limit
    message = (
        f"at IC {ic:.4g} s ({how}) the {side} (injured) foot's lowest sole point is "
        f"{height[side]:.3f} m above the ground, the {other} foot's {height[other]:.3f} m"
    )
    if not near:
        message += (
            f"; beyond {limit:g} m the injured foot is in the air. Is injured_side {other}? "
            "Else correct ic_time_s (or the window) in the sheet"
            if height[other] <= limit
            else f"; beyond {limit:g} m neither foot is down: correct ic_time_s in the sheet"
        )
    rows = [_row(case_id, "ic_sole_height", "pass" if near else "fail", height[side], "m",
                 message, fail_at=limit)]  # fmt: skip
    ratio = sole_speed_ratio(time_s, sole, side, i)
    most = float(gates["ic_speed_ratio_max"])
    slowing = not ratio > most  # NaN: no window before or after (the first-sample gate)
    text = (
        f"the {side} foot's lowest sole point moves {ratio:.3g} times as fast over the "
        f"{IC_SPEED_WINDOW_S * 1e3:g} ms after IC as over the {IC_SPEED_WINDOW_S * 1e3:g} ms before"
    )
    if not slowing:
        text += f" (beyond {most:g}: it is not landing); correct ic_time_s or injured_side"
    rows.append(_row(case_id, "ic_sole_slowing", "pass" if slowing else "fail", ratio, "ratio",
                     text, fail_at=most))  # fmt: skip
    first = i == 0 and how != "cases sheet"
    where = "window's" if window != (None, None) else "track's"
    text = f"IC at sample {i} of the analysis grid ({how})"
    if first:
        text = (
            f"IC {how} at the {where} first sample ({float(time_s[0]):.4g} s): the {side} foot is "
            "already down when the data start, so its landing is not in them; start "
            "window_start_s before the landing, or give ic_time_s in the sheet"
        )
    rows.append(_row(case_id, "ic_not_at_window_start", "fail" if first else "pass", float(i),
                     "sample", text))  # fmt: skip
    return rows


def no_ic_message(
    case_id: str,
    time_s: np.ndarray,
    side: str,
    window: tuple[float | None, float | None],
    diagnostics: dict,
) -> str:
    """What was searched for an IC that was not found, and what to give."""
    given = window != (None, None)
    span = f"{float(time_s[0]):.4g} to {float(time_s[-1]):.4g} s"
    return (
        f"case {case_id}: no initial contact of the {side} (injured) foot found: no sole "
        f"point of it was both near the ground ({diagnostics.get('ground_height_source', '')}) "
        f"and slow (the grf height and speed thresholds) anywhere in the "
        f"{'window' if given else 'track'} {span}; give ic_time_s in the sheet, "
        + ("move the window (window_start_s, window_end_s)" if given else "give a window")
        + " that holds the landing, or check injured_side"
    )


#: Body mass for height (kg/m^2) beyond which the sheet's player is questioned: below 16
#: (the WHO's severe thinness) or above 40 (obese class III; heavy athletes stay below about
#: 35) a warning, below 12 or above 60 a failure (no adult athlete; a wrong mass or height).
BODY_MASS_INDEX_WARN = (16.0, 40.0)
BODY_MASS_INDEX_FAIL = (12.0, 60.0)


def body_gate(case_id: str, mass_kg: float, height_m: float | None) -> dict:
    """``body_mass_for_height``: the sheet's body mass over its height squared (kg/m^2)."""
    if not height_m:
        return _row(case_id, "body_mass_for_height", "not available", None, "kg/m^2", "no height_m")
    bmi = float(mass_kg) / float(height_m) ** 2
    lo, hi = BODY_MASS_INDEX_FAIL
    wlo, whi = BODY_MASS_INDEX_WARN
    status = "fail" if not lo <= bmi <= hi else "warn" if not wlo <= bmi <= whi else "pass"
    message = (
        f"body mass {float(mass_kg):.4g} kg for height_m {float(height_m):.4g} m: "
        f"{bmi:.3g} kg/m^2 (athletes {wlo:g}-{whi:g})"
    )
    if status != "pass":
        message += (
            "; no player has this build: check body_mass_kg and height_m in the sheet (a wrong "
            "unit, or another player's values)"
        )
    return _row(case_id, "body_mass_for_height", status, bmi, "kg/m^2", message, fail_at=hi)


#: The flight parabola leaves out this long at either end of each flight (s).
FLIGHT_MARGIN_S = 0.03
#: ... and needs at least this many pose frames in a flight.
FLIGHT_MIN_FRAMES = 5


def flight_parabola(raw_com: tuple | None, grf) -> float | None:
    """The vertical COM acceleration (m/s^2) of one parabola per flight fitted to the COM of
    the raw pose frames (``raw_com``: time (K,), COM (K, 3)) over the flights of ``grf``
    (``flight`` flags on its ``time_s``), ``FLIGHT_MARGIN_S`` in from their ends, with the
    curvature shared: -g for the right time base, -g / f^2 for one off by a factor f. Unlike
    the mean of the filtered acceleration it does not see the contact's impulse leak into the
    flight. None without a flight of ``FLIGHT_MIN_FRAMES`` frames."""
    if raw_com is None or "flight" not in grf:
        return None
    from ..physics.loads import intervals

    t_raw, com = np.asarray(raw_com[0], float), np.asarray(raw_com[1], float)
    t = grf["time_s"].to_numpy(float)
    # The least-squares fit of the shared curvature with a line per flight, by projecting the
    # lines out of each flight (Frisch-Waugh-Lovell): the same answer at a cost linear in the
    # trial, without a design matrix of a column pair per flight.
    num = den = 0.0
    found = False
    for a, b in intervals(grf["flight"].to_numpy(bool)):
        lo, hi = t[a] + FLIGHT_MARGIN_S, t[b - 1] - FLIGHT_MARGIN_S
        inside = (t_raw >= lo) & (t_raw <= hi)
        if inside.sum() < FLIGHT_MIN_FRAMES:
            continue
        found = True
        tk = t_raw[inside] - t_raw[inside].mean()
        q, z = 0.5 * tk**2, com[inside, 2]
        tt = float(tk @ tk)
        q = q - q.mean() - (tk * (tk @ q) / tt if tt > 0 else 0.0)
        z = z - z.mean() - (tk * (tk @ z) / tt if tt > 0 else 0.0)
        num += float(q @ z)
        den += float(q @ q)
    if not found:
        return None
    return num / den if den > 0 else 0.0
