"""Designs of ground-truth motions, read from ``data/groundtruth_designs.yaml``.

A design names what a biomechanist would specify for a landing or a cut: the body
(mass, height, sex, injured side, how far the truth body departs from de Leva), the timing
(flight before initial contact (IC), stance, flight after take-off), the whole-body centre of
mass (COM) velocity at IC, where the injured foot lands relative to the COM, the shape of the
ground reaction force (GRF) over the stance, the path of the centre of pressure (COP) along the
foot, the foot's pitch at contact (heel strike, forefoot landing), whether the stance ends
in a take-off or lasts to the end of the record (a stick landing), optionally a second contact
of the other foot (:class:`OtherContact`: touchdown and lift-off times, where it lands, its
share of the load), and every joint angle that is not solved for. Units: m, m/s, s, kg; angles
in degrees; profiles are numbers (constants) or ``[[time from IC (s), value], ...]`` knots
joined by quintic smooth steps (:class:`.profiles.Profile`). See the design file's header for
every field.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

from ..formats.yamlfile import read_yaml

DESIGN_FILE = Path(__file__).resolve().parents[1] / "data" / "groundtruth_designs.yaml"


@dataclass(frozen=True)
class OtherContact:
    """The other foot's contact (the second foot of double support).

    Times are from the injured foot's IC (s); ``liftoff_s`` ``None`` keeps the foot down to
    the end of the record. ``position_m``: its mid-sole point at rest relative to the injured
    foot's at rest, [anterior, toward the other foot's side] (m); ``foot_yaw_deg`` as the
    injured foot's (+ toward the left for a right-side design). The approach before
    touchdown and the swing after lift-off are made like the injured foot's (relative to the
    COM): ``foot_velocity_td_m_s`` is its velocity at touchdown, ``foot_start_offset_m`` its
    position relative to the COM at the start of the record minus that at touchdown,
    ``swing_s`` the time over which it is picked up by ``foot_lift_m``. Its load is designed
    like the injured foot's: ``vertical_grf_bw`` (profiles in body weights, time from IC,
    starting at 0 at or after touchdown and ending at 0 by lift-off, or at any value when the
    foot stays down), ``grf_ratio_x``/``grf_ratio_y``, ``cop_fraction``,
    ``cop_lateral_fraction`` and ``foot_pitch_deg`` (see :class:`Design`).
    """

    touchdown_s: float
    liftoff_s: float | None = None
    position_m: tuple[float, float] = (0.0, 0.25)
    foot_yaw_deg: float = 0.0
    foot_velocity_td_m_s: tuple[float, float, float] = (0.0, 0.0, -0.5)
    settle_s: float = 0.02
    foot_start_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.05)
    foot_swing_reversal: float = 0.0
    swing_s: float = 0.1
    foot_lift_m: float = 0.05
    vertical_grf_bw: tuple = ()
    grf_ratio_x: object = 0.0
    grf_ratio_y: object = 0.0
    cop_fraction: object = 0.5
    cop_lateral_fraction: object = 0.0
    foot_pitch_deg: object = 0.0


@dataclass(frozen=True)
class Design:
    """One ground-truth movement (see the module docstring and the design file)."""

    name: str
    description: str
    body_mass_kg: float
    height_m: float
    sex: str = "male"
    injured_side: str = "right"
    #: Truth body against de Leva (see :mod:`.body`).
    mass_mismatch_percent: float = 15.0
    length_mismatch_m: float = 0.015
    body_seed: int = 0
    #: Timing (s).
    pre_ic_s: float = 0.15
    stance_s: float = 0.3
    post_to_s: float = 0.08
    #: COM velocity at IC [x (anterior), y (left), z (up)], m/s.
    com_velocity_ic_m_s: tuple[float, float, float] = (3.0, 0.0, -0.8)
    #: The injured foot's mid-sole point at IC relative to the COM: ahead (along x),
    #: lateral (toward the injured side), and the COM's height above it, m.
    foot_ahead_m: float = 0.3
    foot_lateral_m: float = 0.15
    com_height_ic_m: float = 0.95
    #: Foot yaw (deg, about z, + toward the left) and the foot's velocity at IC, m/s; the foot
    #: is then arrested over ``settle_s`` (compliance of shoe and surface).
    foot_yaw_deg: float = 0.0
    foot_velocity_ic_m_s: tuple[float, float, float] = (0.3, 0.0, -0.8)
    settle_s: float = 0.02
    #: The foot's position relative to the COM at the start of the record minus that at IC
    #: (x anterior, y toward the injured side, z up), m.
    foot_start_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.06)
    #: The foot's horizontal velocity relative to the COM at the start, as a fraction of
    #: minus its value at IC (the swing leg reaching forward, then retracting).
    foot_swing_reversal: float = 0.5
    #: Height gained by the foot over the flight after take-off relative to its natural path, m.
    foot_lift_m: float = 0.06
    #: The injured foot's vertical GRF in body weights over the stance (profiles in time from
    #: IC); their sum is the vertical force. Every knot must lie within [0, stance_s] and the
    #: profiles must start and end at zero (or end at any value when the foot stays down to
    #: the end of the record, except the last, scaled, one).
    vertical_grf_bw: tuple = ()
    #: Vertical COM velocity at the end of the last contact (m/s; take-off, or the record's
    #: end when a foot stays down): the last vertical profile is scaled to it.
    com_vertical_velocity_to_m_s: float = 0.3
    #: Horizontal GRF as ratios of the vertical force: anterior (x) and left (y).
    grf_ratio_x: object = 0.0
    grf_ratio_y: object = 0.0
    #: Nominal COP along the foot: fraction of heel-to-toe (0 heel, 1 toe) and lateral
    #: offset as a fraction of the half breadth (+ lateral).
    cop_fraction: object = 0.5
    cop_lateral_fraction: object = 0.0
    #: Foot pitch (deg, profile of time from IC): + toes up (a heel strike, the foot rotating
    #: about the heel's edge), - heel up (a forefoot landing, rotating about the toe's edge);
    #: once the profile reaches 0 it must stay 0 (the foot flat).
    foot_pitch_deg: object = 0.0
    #: False: no take-off, the stance lasts to the end of the record (a stick landing);
    #: ``stance_s`` is then the record's time after IC and ``com_vertical_velocity_to_m_s``
    #: the vertical COM velocity at its end.
    take_off: bool = True
    #: Horizontal COM hold (stick landings): bandwidth (Hz, 0 = off) and damping ratio of a
    #: horizontal force that brings the COM to rest at ``com_hold_m`` ([anterior, toward the
    #: other foot's side] from the injured foot's mid-sole at rest, m); it takes hold over
    #: ``com_hold_engage_s`` after IC.
    com_hold_hz: float = 0.0
    com_hold_damping: float = 1.0
    com_hold_m: tuple[float, float] = (0.0, 0.0)
    com_hold_engage_s: float = 0.1
    #: The other foot's contact, or None (the other foot stays in the air).
    other_contact: OtherContact | None = None
    #: Bandwidth (Hz) and damping ratio of the COP's balance feedback on pelvis orientation.
    balance_hz: float = 2.5
    balance_damping: float = 1.0
    #: Joint-angle profiles (deg): pelvis_{rotation,tilt,list} (nominal, the balance feedback
    #: tracks them), and ``injured_<joint>_<axis>`` / ``other_<joint>_<axis>`` / midline
    #: coordinates; every coordinate not named is 0, except the six solved ones.
    profiles: Mapping[str, object] = field(default_factory=dict)
    #: Published or paper values the design aims at (for the checks of the truth).
    targets: Mapping[str, float] = field(default_factory=dict)
    source: str = ""

    @property
    def contact_end_s(self) -> float:
        """Time of the injured foot's take-off from IC (s); the record's end without one."""
        return self.stance_s

    @property
    def record_s(self) -> float:
        """Duration of the record (s)."""
        return self.pre_ic_s + self.stance_s + (self.post_to_s if self.take_off else 0.0)

    def to_dict(self) -> dict:
        out = {f.name: copy.deepcopy(getattr(self, f.name)) for f in fields(self)}
        if self.other_contact is not None:
            out["other_contact"] = asdict(self.other_contact)
        return out


def _merge(base: dict, over: Mapping) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


_VECTORS = ("com_velocity_ic_m_s", "foot_velocity_ic_m_s", "foot_start_offset_m", "com_hold_m",
            "position_m", "foot_velocity_td_m_s")  # fmt: skip


def _values(name: str, data: Mapping, cls) -> dict:
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        where = "" if cls is Design else " other_contact"
        raise ValueError(f"design {name!r}{where}: unknown fields {unknown}")
    values = dict(data)
    for key in _VECTORS:
        if key in values:
            values[key] = tuple(float(x) for x in values[key])
    if "vertical_grf_bw" in values:
        values["vertical_grf_bw"] = tuple(
            tuple(tuple(float(x) for x in knot) for knot in p) for p in values["vertical_grf_bw"]
        )
    return values


def design_from_dict(name: str, data: Mapping) -> Design:
    values = _values(name, data, Design)
    if values.get("other_contact") is not None:
        other = _values(name, values["other_contact"], OtherContact)
        if "touchdown_s" not in other:
            raise ValueError(f"design {name!r} other_contact: touchdown_s is required")
        values["other_contact"] = OtherContact(**other)
    return Design(name=name, **values)


def load_designs(path: str | Path = DESIGN_FILE) -> dict[str, Design]:
    """Every design of the file, with its ``defaults`` merged in."""
    data = read_yaml(path)
    defaults = data.get("defaults", {})
    return {
        name: design_from_dict(name, _merge(defaults, spec))
        for name, spec in data["designs"].items()
    }
