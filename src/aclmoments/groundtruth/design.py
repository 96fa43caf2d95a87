"""Designs of ground-truth motions, read from ``data/groundtruth_designs.yaml``.

A design names what a biomechanist would specify for a single-support movement: the body
(mass, height, sex, injured side, how far the truth body departs from de Leva), the timing
(flight before initial contact (IC), stance, flight after take-off), the whole-body centre of
mass (COM) velocity at IC, where the injured foot lands relative to the COM, the shape of the
ground reaction force (GRF) over the stance, the path of the centre of pressure (COP) along the
foot, and every joint angle that is not solved for. Units: m, m/s, s, kg; angles in degrees;
profiles are numbers (constants) or ``[[time from IC (s), value], ...]`` knots joined by quintic
smooth steps (:class:`.profiles.Profile`). See the design file's header for every field.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path

from ..formats.yamlfile import read_yaml

DESIGN_FILE = Path(__file__).resolve().parents[1] / "data" / "groundtruth_designs.yaml"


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
    #: Vertical GRF in body weights over the stance (profiles in time from IC); their sum is
    #: the vertical force. Every knot must lie within [0, stance_s] and the profiles must start
    #: and end at zero.
    vertical_grf_bw: tuple = ()
    #: Vertical COM velocity at take-off (m/s): the last vertical profile is scaled to it.
    com_vertical_velocity_to_m_s: float = 0.3
    #: Horizontal GRF as ratios of the vertical force: anterior (x) and left (y).
    grf_ratio_x: object = 0.0
    grf_ratio_y: object = 0.0
    #: Nominal COP along the foot: fraction of heel-to-toe (0 heel, 1 toe) and lateral
    #: offset as a fraction of the half breadth (+ lateral).
    cop_fraction: object = 0.5
    cop_lateral_fraction: object = 0.0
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

    def to_dict(self) -> dict:
        return {f.name: copy.deepcopy(getattr(self, f.name)) for f in fields(self)}


def _merge(base: dict, over: Mapping) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def design_from_dict(name: str, data: Mapping) -> Design:
    known = {f.name for f in fields(Design)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValueError(f"design {name!r}: unknown fields {unknown}")
    values = dict(data)
    for key in ("com_velocity_ic_m_s", "foot_velocity_ic_m_s", "foot_start_offset_m"):
        if key in values:
            values[key] = tuple(float(x) for x in values[key])
    if "vertical_grf_bw" in values:
        values["vertical_grf_bw"] = tuple(
            tuple(tuple(float(x) for x in knot) for knot in p) for p in values["vertical_grf_bw"]
        )
    return Design(name=name, **values)


def load_designs(path: str | Path = DESIGN_FILE) -> dict[str, Design]:
    """Every design of the file, with its ``defaults`` merged in."""
    data = read_yaml(path)
    defaults = data.get("defaults", {})
    return {
        name: design_from_dict(name, _merge(defaults, spec))
        for name, spec in data["designs"].items()
    }
