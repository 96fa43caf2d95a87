"""Tests of the de Leva (1996) segment inertial parameters."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from aclmoments.physics import anthropometry as anth
from aclmoments.physics.anthropometry import segment_parameters

MALE = (73.0, 1.741, "male")
FEMALE = (61.9, 1.735, "female")
LIMBS = ("thigh", "shank", "foot", "upper_arm", "forearm", "hand")


def _row(frame: pd.DataFrame, segment: str) -> pd.Series:
    return frame.set_index("segment").loc[segment]


# --------------------------------------------------------------------------------------------
# The stored table
# --------------------------------------------------------------------------------------------


def test_table_has_unique_definitions_and_positive_values():
    table = anth.load_de_leva_table()
    keys = ["sex", "de_leva_segment", "origin_landmark", "other_landmark"]
    assert not table.duplicated(keys).any()
    assert set(table["sex"]) == {"male", "female"}
    numeric = [
        "length_mm",
        "mass_percent",
        "com_percent_from_origin",
        "r_sagittal_percent",
        "r_transverse_percent",
        "r_longitudinal_percent",
    ]
    assert (table[numeric] > 0).all().all()
    assert (table["com_percent_from_origin"] < 100).all()
    assert table["source"].str.contains("de Leva 1996").all()


@pytest.mark.parametrize(("sex", "total_percent"), [("male", 100.00), ("female", 99.99)])
def test_table_masses_of_the_16_segment_split(sex, total_percent):
    table = anth.load_de_leva_table().set_index(
        ["sex", "de_leva_segment", "origin_landmark", "other_landmark"]
    )
    total = 0.0
    for base, (name, origin, other, _, _) in anth.DE_LEVA_ENDPOINTS.items():
        factor = 2 if base in LIMBS else 1
        total += factor * table.loc[(sex, name, origin, other), "mass_percent"]
    assert total == pytest.approx(total_percent, abs=1e-9)


def test_table_male_spot_values():
    table = anth.load_de_leva_table().set_index(["sex", "origin_landmark", "other_landmark"])
    thigh = table.loc[("male", "HJC", "KJC")]
    assert thigh["mass_percent"] == 14.16
    assert thigh["com_percent_from_origin"] == 40.95
    assert thigh["r_sagittal_percent"] == 32.9
    assert thigh["length_mm"] == 422.2
    head = table.loc[("male", "VERT", "CERV")]
    assert (head["mass_percent"], head["com_percent_from_origin"]) == (6.94, 50.02)
    lower_trunk = table.loc[("male", "OMPH", "MIDH")]
    assert (lower_trunk["mass_percent"], lower_trunk["com_percent_from_origin"]) == (11.17, 61.15)


def test_table_does_not_leak_mutations():
    table = anth.load_de_leva_table()
    table.loc[:, "mass_percent"] = 0.0
    assert (anth.load_de_leva_table()["mass_percent"] > 0).all()


# --------------------------------------------------------------------------------------------
# Structure
# --------------------------------------------------------------------------------------------


def test_rows_columns_order_and_parents():
    frame = segment_parameters(*MALE)
    assert list(frame.columns) == list(anth.COLUMNS)
    expected_order = ["pelvis", "middle_trunk", "upper_trunk", "head"] + [
        f"{side}_{limb}" for side in ("left", "right") for limb in LIMBS
    ]
    assert list(frame["segment"]) == expected_order
    parents = dict(zip(frame["segment"], frame["parent"], strict=True))
    assert parents["pelvis"] == "world"
    assert parents["middle_trunk"] == "pelvis"
    assert parents["upper_trunk"] == "middle_trunk"
    assert parents["head"] == "upper_trunk"
    for side in ("left", "right"):
        assert parents[f"{side}_thigh"] == "pelvis"
        assert parents[f"{side}_shank"] == f"{side}_thigh"
        assert parents[f"{side}_foot"] == f"{side}_shank"
        assert parents[f"{side}_upper_arm"] == "upper_trunk"
        assert parents[f"{side}_forearm"] == f"{side}_upper_arm"
        assert parents[f"{side}_hand"] == f"{side}_forearm"
    assert not frame.drop(columns=["segment", "parent"]).isna().any().any()
    assert frame["source"].str.contains("de Leva").all()


def test_segments_and_parents_agree_with_conventions():
    conventions = pytest.importorskip("aclmoments.conventions")
    parent_map = getattr(conventions, "SEGMENT_PARENT", None)
    if parent_map is None:
        pytest.skip("aclmoments.conventions defines no SEGMENT_PARENT")
    assert dict(anth.SEGMENT_PARENTS) == dict(parent_map)


def test_de_leva_segment_names():
    frame = segment_parameters(*MALE)
    names = dict(zip(frame["segment"], frame["de_leva_segment"], strict=True))
    assert names["pelvis"] == "lower_trunk"
    assert names["middle_trunk"] == "middle_trunk"
    assert names["upper_trunk"] == "upper_trunk"
    assert names["head"] == "head"
    assert names["right_shank"] == "shank"
    assert "OMPH-MIDH" in _row(frame, "pelvis")["source"]
    assert "VERT-CERV" in _row(frame, "head")["source"]


# --------------------------------------------------------------------------------------------
# Masses
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("subject", [MALE, FEMALE, (95.5, 1.62, "female"), (48.0, 1.9, "male")])
def test_masses_sum_to_body_mass(subject):
    frame = segment_parameters(*subject)
    assert frame["mass_kg"].sum() == pytest.approx(subject[0], rel=1e-12)
    np.testing.assert_allclose(frame["mass_kg"].sum(), subject[0], rtol=1e-12)
    assert (frame["mass_kg"] > 0).all()


def test_female_masses_are_renormalised_from_99_99_percent():
    mass_kg = 61.9
    frame = segment_parameters(mass_kg, 1.735, "female")
    thigh = _row(frame, "left_thigh")["mass_kg"]
    assert thigh == pytest.approx(mass_kg * 14.78 / 99.99, rel=1e-12)


def test_male_spot_values():
    mass_kg = 80.0
    frame = segment_parameters(mass_kg, 1.80, "male")
    for side in ("left", "right"):
        thigh = _row(frame, f"{side}_thigh")
        length = thigh["length_m"]
        assert thigh["mass_kg"] / mass_kg == pytest.approx(0.1416, rel=1e-12)
        assert thigh["com_z_m"] == pytest.approx(-0.4095 * length, rel=1e-12)
        assert (thigh["com_x_m"], thigh["com_y_m"]) == (0.0, 0.0)
        for axis in ("ixx_kg_m2", "iyy_kg_m2"):
            radius = math.sqrt(thigh[axis] / thigh["mass_kg"])
            assert radius / length == pytest.approx(0.329, rel=1e-12)
        radius_long = math.sqrt(thigh["izz_kg_m2"] / thigh["mass_kg"])
        assert radius_long / length == pytest.approx(0.149, rel=1e-12)
    assert _row(frame, "head")["mass_kg"] / mass_kg == pytest.approx(0.0694, rel=1e-12)
    assert _row(frame, "pelvis")["mass_kg"] / mass_kg == pytest.approx(0.1117, rel=1e-12)


# --------------------------------------------------------------------------------------------
# Centres of mass
# --------------------------------------------------------------------------------------------


def test_com_of_head_and_trunk_parts_measured_from_the_upper_landmark():
    frame = segment_parameters(*MALE)
    expected = {"pelvis": 61.15, "middle_trunk": 45.02, "upper_trunk": 29.99, "head": 50.02}
    for segment, percent_from_top in expected.items():
        row = _row(frame, segment)
        assert row["com_z_m"] == pytest.approx((1 - percent_from_top / 100) * row["length_m"])
        assert row["com_z_m"] > 0


def test_limb_coms_lie_below_the_proximal_joint():
    frame = segment_parameters(*FEMALE)
    expected = {"thigh": 36.12, "shank": 43.52, "upper_arm": 57.54, "forearm": 45.59}
    expected["hand"] = 74.74
    for limb, percent in expected.items():
        row = _row(frame, f"left_{limb}")
        assert row["com_z_m"] == pytest.approx(-percent / 100 * row["length_m"])


@pytest.mark.parametrize("subject", [MALE, FEMALE])
def test_stacked_trunk_parts_reproduce_de_leva_whole_trunk_com(subject):
    """UPT + MPT + LPT stacked from the hips up: their joint COM must sit where de Leva's
    SUPR-MIDH trunk puts it (a wrong COM direction would move it by several percent)."""
    mass_kg, height_m, sex = subject
    frame = segment_parameters(mass_kg, height_m, sex)
    parts = [_row(frame, s) for s in ("pelvis", "middle_trunk", "upper_trunk")]
    base_z, weighted, total_mass, trunk_length = 0.0, 0.0, 0.0, 0.0
    for part in parts:
        weighted += part["mass_kg"] * (base_z + part["com_z_m"])
        total_mass += part["mass_kg"]
        base_z += part["length_m"]
        trunk_length += part["length_m"]
    com_from_suprasternale = (trunk_length - weighted / total_mass) / trunk_length
    table = anth.load_de_leva_table().set_index(["sex", "origin_landmark", "other_landmark"])
    trunk = table.loc[(sex, "SUPR", "MIDH")]
    stature_mm = anth.DE_LEVA_STATURE_MM[sex]
    assert trunk_length == pytest.approx(height_m * trunk["length_mm"] / stature_mm, rel=1e-12)
    assert com_from_suprasternale == pytest.approx(trunk["com_percent_from_origin"] / 100, abs=0.01)


def test_foot_com_from_heel_with_default_heel_offset():
    frame = segment_parameters(*MALE)
    foot = _row(frame, "right_foot")
    length = foot["length_m"]
    heel_x = -anth.HEEL_OFFSET_FRACTION * length
    assert foot["com_x_m"] == pytest.approx(heel_x + 0.4415 * length, rel=1e-12)
    assert (foot["com_y_m"], foot["com_z_m"]) == (0.0, 0.0)


def test_foot_com_with_given_heel_offset():
    frame = segment_parameters(*FEMALE, segment_lengths_m={"foot": 0.24}, heel_offset_m=0.05)
    for side in ("left", "right"):
        foot = _row(frame, f"{side}_foot")
        assert foot["com_x_m"] == pytest.approx(-0.05 + 0.4014 * 0.24, rel=1e-12)


def test_foot_longitudinal_radius_is_about_x():
    frame = segment_parameters(*MALE)
    foot = _row(frame, "left_foot")
    length, mass = foot["length_m"], foot["mass_kg"]
    assert foot["ixx_kg_m2"] == pytest.approx(mass * (0.124 * length) ** 2, rel=1e-12)
    assert foot["ixx_kg_m2"] < min(foot["iyy_kg_m2"], foot["izz_kg_m2"])


# --------------------------------------------------------------------------------------------
# Inertias
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("subject", "lengths"),
    [
        (MALE, None),
        (FEMALE, None),
        (MALE, {"thigh": 0.45, "left_shank": 0.40, "head": 0.21, "pelvis": 0.12}),
    ],
)
def test_inertias_positive_and_satisfy_the_triangle_inequality(subject, lengths):
    frame = segment_parameters(*subject, segment_lengths_m=lengths)
    inertia = frame[["ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2"]].to_numpy()
    assert (inertia > 0).all()
    ixx, iyy, izz = inertia.T
    assert (ixx + iyy >= izz).all()
    assert (iyy + izz >= ixx).all()
    assert (izz + ixx >= iyy).all()


def test_sagittal_transverse_axis_mapping():
    frame = segment_parameters(*MALE)
    trunk = _row(frame, "upper_trunk")
    length, mass = trunk["length_m"], trunk["mass_kg"]
    axes = anth.GYRATION_AXES["upright"]
    column = {axis: f"i{axis}{axis}_kg_m2" for axis in "xyz"}
    assert trunk[column[axes["r_sagittal"]]] == pytest.approx(mass * (0.716 * length) ** 2)
    assert trunk[column[axes["r_transverse"]]] == pytest.approx(mass * (0.454 * length) ** 2)
    assert trunk[column[axes["r_longitudinal"]]] == pytest.approx(mass * (0.659 * length) ** 2)
    assert axes["r_longitudinal"] == "z"
    assert anth.GYRATION_AXES["foot"]["r_longitudinal"] == "x"


# --------------------------------------------------------------------------------------------
# Lengths
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("sex", ["male", "female"])
def test_lengths_from_height_scale_linearly(sex):
    short = segment_parameters(70.0, 1.50, sex)
    tall = segment_parameters(70.0, 2.00, sex)
    np.testing.assert_allclose(tall["length_m"] / short["length_m"], 2.00 / 1.50, rtol=1e-12)
    np.testing.assert_allclose(
        tall["izz_kg_m2"] / short["izz_kg_m2"], (2.00 / 1.50) ** 2, rtol=1e-12
    )
    np.testing.assert_allclose(tall["mass_kg"], short["mass_kg"], rtol=1e-12)
    assert (short["length_source"] == "height_proportion").all()


def test_lengths_from_height_use_de_leva_mean_proportions():
    male = segment_parameters(73.0, 1.741, "male")
    assert _row(male, "left_thigh")["length_m"] == pytest.approx(0.4222, rel=1e-12)
    assert _row(male, "pelvis")["length_m"] == pytest.approx(0.1457, rel=1e-12)
    assert _row(male, "head")["length_m"] == pytest.approx(0.2429, rel=1e-12)
    female = segment_parameters(61.9, 1.735, "female")
    assert _row(female, "right_thigh")["length_m"] == pytest.approx(0.3685, rel=1e-12)
    assert _row(female, "upper_trunk")["length_m"] == pytest.approx(0.1425, rel=1e-12)


def test_given_lengths_override_height_proportions():
    lengths = {"left_thigh": 0.5, "shank": 0.41, "right_shank": 0.42, "pelvis": 0.13}
    base = segment_parameters(*MALE)
    frame = segment_parameters(*MALE, segment_lengths_m=lengths)
    expected = {"left_thigh": 0.5, "left_shank": 0.41, "right_shank": 0.42, "pelvis": 0.13}
    for segment, length in expected.items():
        row = _row(frame, segment)
        assert row["length_m"] == length
        assert row["length_source"] == "skeleton"
    untouched = [s for s in anth.MODEL_SEGMENTS if s not in expected]
    a = frame.set_index("segment").loc[untouched]
    b = base.set_index("segment").loc[untouched]
    pd.testing.assert_frame_equal(a, b)
    thigh = _row(frame, "left_thigh")
    assert thigh["com_z_m"] == pytest.approx(-0.4095 * 0.5)
    assert thigh["iyy_kg_m2"] == pytest.approx(thigh["mass_kg"] * (0.329 * 0.5) ** 2)
    np.testing.assert_allclose(frame["mass_kg"], base["mass_kg"], rtol=1e-12)


def test_sources_label_given_lengths():
    frame = segment_parameters(
        *MALE,
        segment_lengths_m={"thigh": 0.44, "head": 0.25},
        sources={"thigh": "height_proportion", "head": "skeleton"},
    )
    assert _row(frame, "left_thigh")["length_source"] == "height_proportion"
    assert _row(frame, "right_thigh")["length_source"] == "height_proportion"
    assert _row(frame, "head")["length_source"] == "skeleton"
    assert _row(frame, "pelvis")["length_source"] == "height_proportion"


def test_sex_is_case_insensitive():
    pd.testing.assert_frame_equal(
        segment_parameters(70, 1.7, " Female"), segment_parameters(70, 1.7, "female")
    )
    pd.testing.assert_frame_equal(
        segment_parameters(70, 1.7, "M"), segment_parameters(70, 1.7, "male")
    )


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("mass_kg", [0.0, -70.0, float("nan"), float("inf")])
def test_bad_mass_raises(mass_kg):
    with pytest.raises(ValueError, match="mass_kg"):
        segment_parameters(mass_kg, 1.75, "male")


@pytest.mark.parametrize("height_m", [0.0, -1.75, float("nan")])
def test_bad_height_raises(height_m):
    with pytest.raises(ValueError, match="height_m"):
        segment_parameters(70.0, height_m, "male")


@pytest.mark.parametrize("sex", ["", "unknown", "males", None, 1])
def test_unknown_sex_raises(sex):
    with pytest.raises(ValueError, match="unknown sex"):
        segment_parameters(70.0, 1.75, sex)


@pytest.mark.parametrize(
    ("lengths", "message"),
    [
        ({"left_thigh": 0.0}, "'left_thigh' must be positive"),
        ({"thigh": -0.4}, "'left_thigh' must be positive"),
        ({"head": float("inf")}, "'head' must be positive and finite"),
        ({"right_shank": None}, "'right_shank' is missing"),
        ({"pelvis": float("nan")}, "'pelvis' is missing"),
        ({"knee": 0.4}, "unknown segment name.*knee"),
        ({"left_tibia": 0.4}, "unknown segment name.*left_tibia"),
    ],
)
def test_bad_segment_lengths_raise(lengths, message):
    with pytest.raises(ValueError, match=message):
        segment_parameters(70.0, 1.75, "male", segment_lengths_m=lengths)


def test_bad_sources_raise():
    with pytest.raises(ValueError, match="unknown length source 'tape'"):
        segment_parameters(70.0, 1.75, "male", {"thigh": 0.4}, {"thigh": "tape"})
    with pytest.raises(ValueError, match="no length for it"):
        segment_parameters(70.0, 1.75, "male", {"thigh": 0.4}, {"head": "skeleton"})


def test_negative_heel_offset_raises():
    with pytest.raises(ValueError, match="heel_offset_m"):
        segment_parameters(70.0, 1.75, "male", heel_offset_m=-0.01)


@pytest.mark.parametrize(
    "call",
    [
        lambda: segment_parameters("70", 1.75, "male"),
        lambda: segment_parameters(70.0, True, "male"),
        lambda: segment_parameters(70.0, 1.75, "male", segment_lengths_m=[0.4]),
        lambda: segment_parameters(70.0, 1.75, "male", segment_lengths_m={"thigh": "0.4"}),
    ],
)
def test_wrong_types_raise_type_error(call):
    with pytest.raises(TypeError):
        call()
