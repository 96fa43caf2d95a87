"""Body segment inertial parameters of the 16-segment model from de Leva (1996).

Source
    de Leva P (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters.
    J Biomech 29(9):1223-1230, Table 4. The table is stored as data in
    ``data/de_leva_1996.csv``: masses in % of body mass, the longitudinal centre of mass (COM)
    position in % of segment length measured from the endpoint de Leva lists first (his
    "origin"), and the radii of gyration about the COM in % of segment length, for the reference
    samples of young adults (male: stature 1741 mm, body mass 73.0 kg; female: 1735 mm,
    61.9 kg).

Endpoints and the model's joint centres
    Every model segment origin is its proximal joint centre (see :mod:`aclmoments.conventions`).
    de Leva's endpoints are mapped onto the model as follows (COM given relative to the segment
    origin, in the segment frame: x anterior, y left, z up in the upright rest pose):

    ============= =========== ================================ =================================
    model segment de Leva     model origin = de Leva landmark  COM in the segment frame
    ============= =========== ================================ =================================
    pelvis        LPT         mid-hip = MIDH (other end)       +z, (1 - c) L above the origin
    middle_trunk  MPT         lumbar joint = OMPH (other end)  +z, (1 - c) L
    upper_trunk   UPT         thoracic joint = XYPH (other)    +z, (1 - c) L
    head          head+neck   neck joint = CERV (other end)    +z, (1 - c) L
    thigh         thigh       hip = HJC (origin)               -z, c L below the origin
    shank         shank       knee = KJC (origin)              -z, c L
    foot          foot        ankle (neither landmark)         +x, heel at -heel_offset, COM at
                                                               c L from the heel; z = 0
    upper_arm     upper arm   shoulder = SJC (origin)          -z, c L
    forearm       forearm     elbow = EJC (origin)             -z, c L
    hand          hand        wrist = WJC (origin)             -z, c L
    ============= =========== ================================ =================================

    Here ``c`` is de Leva's COM fraction from his origin and ``L`` the segment length. For the
    head and the three trunk parts de Leva's origin is the *upper* landmark (VERT, SUPR, XYPH,
    OMPH) while the model origin is the *lower* joint, hence ``1 - c``; for the limbs his origin
    is the proximal joint centre; for the foot it is the heel (HEEL-TTIP). The endpoints used
    are: head VERT-CERV, upper trunk SUPR-XYPH, middle trunk XYPH-OMPH, lower trunk (pelvis)
    OMPH-MIDH, upper arm SJC-EJC, forearm EJC-WJC, hand WJC-MET3, thigh HJC-KJC, shank KJC-AJC
    (de Leva's joint-centre alternative to KJC-LMAL, because the model's ankle joint centre is
    the foot origin) and foot HEEL-TTIP.

Radii of gyration and axes
    de Leva's three radii are labelled sagittal, transverse and longitudinal. They are read as
    radii about the anatomical *axes* of those names: the transverse axis is the medio-lateral
    axis (y) for every segment, the longitudinal axis is the segment's long axis (z, or x for
    the foot), and the sagittal axis is the remaining one, lying in the sagittal plane
    perpendicular to the long axis (x, or z for the foot). This reading is the one consistent
    with the shapes: the trunk (wider than deep) and the hand (palm forward) have the larger
    radius in the sagittal column, the head (deeper than wide) in the transverse column. The
    mapping is kept in :data:`GYRATION_AXES`. For the thigh both radii are equal and for the
    shank they differ by 2 %, so knee and ankle moments hardly depend on this choice.

Limitations
    * The lumbar and thoracic joints are assumed at the levels of OMPH and XYPH (surface
      landmarks) and the neck joint at CERV. The upper trunk ends at SUPR, and SUPR-XYPH is
      shorter than CERV-XYPH (170.7 vs 242.1 mm male, 142.5 vs 228.0 mm female), so with
      height-proportional lengths the chain from the thoracic to the neck joint is too short;
      give measured lengths when available.
    * The hand is WJC-MET3 (wrist to the knuckle of the middle finger), not to the fingertip.
    * The foot COM is only known along the heel-toe line; it is placed at the height of the
      ankle origin (z = 0) and the heel ``heel_offset_m`` behind the ankle, by default
      :data:`HEEL_OFFSET_FRACTION` of the foot length. ``foot`` lengths are heel-to-toe-tip.
    * Inertias are principal moments about the COM along the segment axes (no products of
      inertia); they scale with the square of the length only, not with girth.
    * Mean values of young Caucasian adults; individual deviations (age, obesity, athletes) can
      be large. Female masses in Table 4 sum to 99.99 %, male ones to 100.00 %; the masses are
      always rescaled so that the 16 segments sum to the given body mass.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import lru_cache
from numbers import Real
from pathlib import Path

import numpy as np
import pandas as pd

#: CSV holding de Leva's Table 4.
TABLE_PATH = Path(__file__).resolve().parents[1] / "data" / "de_leva_1996.csv"

#: Citation of the parameter source.
CITATION = (
    "de Leva P (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters. "
    "J Biomech 29(9):1223-1230, Table 4"
)

#: Mean stature of de Leva's reference samples, mm.
DE_LEVA_STATURE_MM = {"male": 1741.0, "female": 1735.0}

#: Default distance of the heel behind the ankle joint centre, as a fraction of foot length.
HEEL_OFFSET_FRACTION = 0.2

SIDES = ("left", "right")

_AXIAL = ("pelvis", "middle_trunk", "upper_trunk", "head")
_LIMBS = ("thigh", "shank", "foot", "upper_arm", "forearm", "hand")

#: Model segments in the order of the rows of :func:`segment_parameters`.
MODEL_SEGMENTS = _AXIAL + tuple(f"{side}_{limb}" for side in SIDES for limb in _LIMBS)

_BASE_PARENT = {
    "pelvis": "world",
    "middle_trunk": "pelvis",
    "upper_trunk": "middle_trunk",
    "head": "upper_trunk",
    "thigh": "pelvis",
    "shank": "thigh",
    "foot": "shank",
    "upper_arm": "upper_trunk",
    "forearm": "upper_arm",
    "hand": "forearm",
}


def _base(segment: str) -> str:
    for side in SIDES:
        if segment.startswith(side + "_"):
            return segment[len(side) + 1 :]
    return segment


def _parent(segment: str) -> str:
    parent = _BASE_PARENT[_base(segment)]
    if parent in _BASE_PARENT and parent not in _AXIAL:
        return segment.split("_", 1)[0] + "_" + parent
    return parent


#: Parent of every model segment ("world" for the pelvis).
SEGMENT_PARENTS = {segment: _parent(segment) for segment in MODEL_SEGMENTS}

#: Per model segment (side-less name): de Leva segment with its (origin, other) landmarks, the
#: unit vector from the model origin towards the distal end in the segment frame, and where the
#: model origin sits relative to de Leva's landmarks ("origin", "other" or "ankle").
DE_LEVA_ENDPOINTS = {
    "pelvis": ("lower_trunk", "OMPH", "MIDH", (0.0, 0.0, 1.0), "other"),
    "middle_trunk": ("middle_trunk", "XYPH", "OMPH", (0.0, 0.0, 1.0), "other"),
    "upper_trunk": ("upper_trunk", "SUPR", "XYPH", (0.0, 0.0, 1.0), "other"),
    "head": ("head", "VERT", "CERV", (0.0, 0.0, 1.0), "other"),
    "thigh": ("thigh", "HJC", "KJC", (0.0, 0.0, -1.0), "origin"),
    "shank": ("shank", "KJC", "AJC", (0.0, 0.0, -1.0), "origin"),
    "foot": ("foot", "HEEL", "TTIP", (1.0, 0.0, 0.0), "ankle"),
    "upper_arm": ("upper_arm", "SJC", "EJC", (0.0, 0.0, -1.0), "origin"),
    "forearm": ("forearm", "EJC", "WJC", (0.0, 0.0, -1.0), "origin"),
    "hand": ("hand", "WJC", "MET3", (0.0, 0.0, -1.0), "origin"),
}

#: Segment-frame axis about which each of de Leva's radii of gyration applies.
GYRATION_AXES = {
    "upright": {"r_sagittal": "x", "r_transverse": "y", "r_longitudinal": "z"},
    "foot": {"r_sagittal": "z", "r_transverse": "y", "r_longitudinal": "x"},
}

LENGTH_SOURCES = ("skeleton", "height_proportion")

COLUMNS = (
    "segment",
    "parent",
    "de_leva_segment",
    "mass_kg",
    "length_m",
    "com_x_m",
    "com_y_m",
    "com_z_m",
    "ixx_kg_m2",
    "iyy_kg_m2",
    "izz_kg_m2",
    "length_source",
    "source",
)

_SEX_ALIASES = {"male": "male", "m": "male", "female": "female", "f": "female"}


@lru_cache(maxsize=1)
def _table() -> pd.DataFrame:
    return pd.read_csv(TABLE_PATH, comment="#")


@lru_cache(maxsize=2)
def _entries(sex: str) -> dict[tuple[str, str, str], dict]:
    """The rows of one sex's table keyed by (segment, origin, other landmark)."""
    table = _table()
    rows = table[table["sex"] == sex].to_dict("records")
    return {(r["de_leva_segment"], r["origin_landmark"], r["other_landmark"]): r for r in rows}


def load_de_leva_table() -> pd.DataFrame:
    """de Leva's (1996) Table 4 as stored in ``data/de_leva_1996.csv``.

    Returns
    -------
    pandas.DataFrame
        One row per sex and segment definition, columns ``sex``, ``de_leva_segment``,
        ``origin_landmark``, ``other_landmark``, ``length_mm``, ``mass_percent``,
        ``com_percent_from_origin``, ``r_sagittal_percent``, ``r_transverse_percent``,
        ``r_longitudinal_percent`` and ``source``. A fresh copy on every call.
    """
    return _table().copy()


def _positive_scalar(value: object, name: str, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number in {unit}, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be positive and finite (in {unit}), got {value!r}")
    return value


def _normalise_sex(sex: object) -> str:
    key = sex.strip().lower() if isinstance(sex, str) else None
    if key not in _SEX_ALIASES:
        raise ValueError(f"unknown sex {sex!r}: expected 'male' or 'female'")
    return _SEX_ALIASES[key]


def _expand_per_segment(values: Mapping | None, name: str) -> dict[str, object]:
    """Map keys that are model segments or side-less limb names onto model segments; a
    side-specific key wins over the side-less one."""
    if values is None:
        return {}
    if not isinstance(values, Mapping):
        raise TypeError(f"{name} must be a mapping of segment name to value, got {values!r}")
    unknown = [key for key in values if key not in MODEL_SEGMENTS and key not in _LIMBS]
    if unknown:
        raise ValueError(
            f"unknown segment name(s) in {name}: {sorted(map(str, unknown))}; "
            f"expected one of {list(MODEL_SEGMENTS)} or a side-less limb name {list(_LIMBS)}"
        )
    expanded = {}
    for segment in MODEL_SEGMENTS:
        if segment in values:
            expanded[segment] = values[segment]
        elif _base(segment) in _LIMBS and _base(segment) in values:
            expanded[segment] = values[_base(segment)]
    return expanded


def _checked_length(segment: str, value: object) -> float:
    if value is None or (pd.api.types.is_scalar(value) and pd.isna(value)):
        raise ValueError(f"segment length of {segment!r} is missing (got {value!r})")
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"segment length of {segment!r} must be a number in m, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"segment length of {segment!r} must be positive and finite, got {value}")
    return value


def _given_lengths(
    segment_lengths_m: Mapping[str, float] | None, sources: Mapping[str, str] | None
) -> tuple[dict[str, float], dict[str, object]]:
    """The given segment lengths (m) and their ``length_source`` labels, both keyed by model
    segment (:func:`_expand_per_segment`): every length positive and finite, every label one
    of :data:`LENGTH_SOURCES` and given for a segment whose length is given."""
    given = {
        segment: _checked_length(segment, value)
        for segment, value in _expand_per_segment(segment_lengths_m, "segment_lengths_m").items()
    }
    labels = _expand_per_segment(sources, "sources")
    for segment, label in labels.items():
        if label not in LENGTH_SOURCES:
            raise ValueError(
                f"unknown length source {label!r} for {segment!r}: expected one of "
                f"{list(LENGTH_SOURCES)}"
            )
        if segment not in given:
            raise ValueError(
                f"sources gives a length source for {segment!r} but segment_lengths_m gives no "
                "length for it"
            )
    return given, labels


def _checked_heel_offset(heel_offset_m: object) -> float | None:
    """The heel's offset behind the ankle (m) as a float, finite and >= 0; None stays None
    (each foot's :data:`HEEL_OFFSET_FRACTION` of its length)."""
    if heel_offset_m is not None:
        if isinstance(heel_offset_m, bool) or not isinstance(heel_offset_m, Real):
            raise TypeError(f"heel_offset_m must be a number in m, got {heel_offset_m!r}")
        heel_offset_m = float(heel_offset_m)
        if not math.isfinite(heel_offset_m) or heel_offset_m < 0.0:
            raise ValueError(f"heel_offset_m must be finite and >= 0, got {heel_offset_m}")
    return heel_offset_m


def _segment_row(
    segment: str,
    entry: dict,
    length_m: float,
    length_source: str,
    heel_offset_m: float | None,
    sex: str,
) -> dict:
    """One segment's row before the masses are scaled: its de Leva entry ``entry`` (one row
    of the table) applied to the length ``length_m`` (m, from ``length_source``): the mass
    fraction, the COM (m, from the segment origin in the segment frame; the foot's from the
    heel, ``heel_offset_m`` behind the ankle) and the radii of gyration (m) along the segment
    axes."""
    base = _base(segment)
    name, origin, other, direction, anchor = DE_LEVA_ENDPOINTS[base]
    com_fraction = float(entry["com_percent_from_origin"]) / 100.0
    direction = np.asarray(direction)
    if anchor == "origin":
        com_m = direction * com_fraction * length_m
    elif anchor == "other":
        com_m = direction * (1.0 - com_fraction) * length_m
    else:
        heel_m = HEEL_OFFSET_FRACTION * length_m if heel_offset_m is None else heel_offset_m
        com_m = direction * (com_fraction * length_m - heel_m)
    axes = GYRATION_AXES["foot" if base == "foot" else "upright"]
    radius_m = {
        axes[key]: float(entry[f"{key}_percent"]) / 100.0 * length_m
        for key in ("r_sagittal", "r_transverse", "r_longitudinal")
    }
    return {
        "segment": segment,
        "parent": SEGMENT_PARENTS[segment],
        "de_leva_segment": name,
        "mass_fraction": float(entry["mass_percent"]) / 100.0,
        "length_m": length_m,
        "com_x_m": float(com_m[0]) + 0.0,  # + 0.0 turns -0.0 into 0.0
        "com_y_m": float(com_m[1]) + 0.0,
        "com_z_m": float(com_m[2]) + 0.0,
        "radius_x_m": radius_m["x"],
        "radius_y_m": radius_m["y"],
        "radius_z_m": radius_m["z"],
        "length_source": length_source,
        "source": f"{CITATION} ({sex}, {origin}-{other})",
    }


def segment_parameters(
    mass_kg: float,
    height_m: float,
    sex: str,
    segment_lengths_m: Mapping[str, float] | None = None,
    sources: Mapping[str, str] | None = None,
    *,
    heel_offset_m: float | None = None,
) -> pd.DataFrame:
    """Mass, length, centre of mass and inertia of the 16 model segments.

    Parameters
    ----------
    mass_kg : float
        Body mass, kg (> 0).
    height_m : float
        Stature, m (> 0). Used for every segment length not given in ``segment_lengths_m``:
        ``length = height_m * length_mm / stature_mm`` with de Leva's mean segment length and
        mean stature (1741 mm male, 1735 mm female).
    sex : {'male', 'female'}
        Selects the male or female table (case-insensitive; 'm' and 'f' are accepted).
    segment_lengths_m : mapping, optional
        Measured lengths, m, e.g. from the tracked skeleton, keyed by model segment
        (``'left_thigh'``) or, for both sides at once, by limb (``'thigh'``; a side-specific key
        wins). Lengths are between the endpoints listed in the module docstring: pelvis
        mid-hip to lumbar joint, middle trunk lumbar to thoracic joint, upper trunk thoracic to
        neck joint, head neck joint to vertex, foot heel to toe tip. Values must be positive
        and finite; None or NaN is rejected as a missing length.
    sources : mapping, optional
        ``length_source`` label of given lengths, keyed like ``segment_lengths_m``, each
        'skeleton' or 'height_proportion'. Given lengths default to 'skeleton'; lengths computed
        here from ``height_m`` are always 'height_proportion'.
    heel_offset_m : float, optional
        Distance of the heel behind the ankle joint centre along the foot's x axis, m (>= 0).
        Default :data:`HEEL_OFFSET_FRACTION` times each foot's length.

    Returns
    -------
    pandas.DataFrame
        One row per model segment in the order of :data:`MODEL_SEGMENTS`, columns
        :data:`COLUMNS`: ``segment``, ``parent``, ``de_leva_segment``, ``mass_kg``,
        ``length_m``, ``com_x_m``, ``com_y_m``, ``com_z_m`` (COM relative to the segment origin,
        segment frame), ``ixx_kg_m2``, ``iyy_kg_m2``, ``izz_kg_m2`` (principal moments about the
        COM along the segment axes, ``m (r L)**2`` with the radii mapped as in
        :data:`GYRATION_AXES`), ``length_source`` and ``source`` (citation with the de Leva
        endpoints used). Segment masses are de Leva's percentages of ``mass_kg`` rescaled so
        that the 16 masses sum to ``mass_kg`` (the female percentages sum to 99.99).

    Raises
    ------
    ValueError
        For a non-positive or non-finite mass or height, an unknown sex, an unknown segment
        name, a missing, non-positive or non-finite segment length, an unknown length source
        or a negative heel offset.
    TypeError
        For a non-numeric mass, height, length or heel offset, or ``segment_lengths_m`` or
        ``sources`` that is not a mapping.
    """
    mass_kg = _positive_scalar(mass_kg, "mass_kg", "kg")
    height_m = _positive_scalar(height_m, "height_m", "m")
    sex = _normalise_sex(sex)
    given, labels = _given_lengths(segment_lengths_m, sources)
    heel_offset_m = _checked_heel_offset(heel_offset_m)

    entries = _entries(sex)
    stature_mm = DE_LEVA_STATURE_MM[sex]

    rows = []
    for segment in MODEL_SEGMENTS:
        base = _base(segment)
        name, origin, other, _, _ = DE_LEVA_ENDPOINTS[base]
        entry = entries[(name, origin, other)]
        if segment in given:
            length_m = given[segment]
            length_source = labels.get(segment, "skeleton")
        else:
            length_m = height_m * float(entry["length_mm"]) / stature_mm
            length_source = "height_proportion"
        rows.append(_segment_row(segment, entry, length_m, length_source, heel_offset_m, sex))

    fractions = np.array([r["mass_fraction"] for r in rows])
    masses = mass_kg * fractions / fractions.sum()
    for row, mass in zip(rows, masses, strict=True):
        row["mass_kg"] = float(mass)
        for axis in "xyz":
            row[f"i{axis}{axis}_kg_m2"] = float(mass * row[f"radius_{axis}_m"] ** 2)
    return pd.DataFrame([{c: r[c] for c in COLUMNS} for r in rows], columns=list(COLUMNS))
