"""Config and cases-sheet validation: every bad input stops with a message naming where."""

import shutil
from pathlib import Path

import pytest
import yaml

from aclmoments.workflow_config import ConfigError, load_cases, validate_config

REPO = Path(__file__).resolve().parents[1]
SCHEMAS = REPO / "workflow" / "schemas"
SAMPLE = REPO / "data" / "raw" / "cmu_127_13" / "cmu_127_13_run_sidestep_left.bvh"

HEADER = [
    "case_id",
    "pose_file",
    "format",
    "skeleton_preset",
    "metres_per_unit",
    "up_axis",
    "frame_rate_hz",
    "drop_first_frame",
    "body_mass_kg",
    "height_m",
    "sex",
    "injured_side",
    "ic_time_s",
    "window_start_s",
    "window_end_s",
    "source",
]
GOOD = {
    "case_id": "c1",
    "pose_file": "pose.bvh",
    "format": "bvh",
    "skeleton_preset": "cmu",
    "metres_per_unit": "0.0564444",
    "up_axis": "+y",
    "frame_rate_hz": "",
    "drop_first_frame": "true",
    "body_mass_kg": "70",
    "height_m": "1.75",
    "sex": "male",
    "injured_side": "right",
    "ic_time_s": "",
    "window_start_s": "",
    "window_end_s": "",
    "source": "test",
}


def write_sheet(tmp_path, rows, header=HEADER):
    shutil.copy(SAMPLE, tmp_path / "pose.bvh")
    lines = ["\t".join(header)] + ["\t".join(str(r.get(h, "")) for h in header) for r in rows]
    path = tmp_path / "cases.tsv"
    path.write_text("\n".join(lines) + "\n")
    return path


def load(tmp_path, rows, header=HEADER):
    sheet = write_sheet(tmp_path, rows, header)
    return load_cases(sheet, SCHEMAS / "cases.schema.yaml", base_dir=tmp_path)


def test_good_sheet_loads_with_defaults(tmp_path):
    cases = load(tmp_path, [GOOD, {**GOOD, "case_id": "c2", "up_axis": ""}])
    assert list(cases.index) == ["c1", "c2"]
    assert cases.loc["c1", "drop_first_frame"] is True or cases.loc["c1", "drop_first_frame"]
    assert cases.loc["c2", "up_axis"] == "+y"  # schema default
    assert cases.loc["c1", "body_mass_kg"] == 70.0


@pytest.mark.parametrize(
    "change, column, words",
    [
        ({"body_mass_kg": "-5"}, "body_mass_kg", ">= 20"),
        ({"body_mass_kg": "700"}, "body_mass_kg", "<= 250"),
        ({"body_mass_kg": "heavy"}, "body_mass_kg", "not a number"),
        ({"height_m": "17.5"}, "height_m", "<= 2.5"),
        ({"height_m": "0"}, "height_m", ">= 1.0"),
        ({"injured_side": "both"}, "injured_side", "one of left, right"),
        ({"sex": "x"}, "sex", "one of male, female"),
        ({"format": "c3d"}, "format", "one of bvh, csv"),
        (
            {"skeleton_preset": "vicon"},
            "skeleton_preset",
            "allowed: auto, aclmoments, cmu, cmu_hipknee, mixamo, poser",
        ),
        ({"pose_file": "missing.bvh"}, "pose_file", "no such file"),
        ({"pose_file": "."}, "pose_file", "no such file"),
        ({"case_id": "bad id!"}, "case_id", "matching"),
        ({"up_axis": "up"}, "up_axis", "one of"),
        ({"drop_first_frame": "maybe"}, "drop_first_frame", "not a boolean"),
        ({"sex": ""}, "sex", "required"),
        ({"window_start_s": "1.0", "window_end_s": "0.5"}, "window_start_s", "before the end"),
    ],
)
def test_bad_case_names_case_and_column(tmp_path, change, column, words):
    row = {**GOOD, **change}
    with pytest.raises(ConfigError) as err:
        load(tmp_path, [row])
    message = str(err.value)
    assert f"case {row['case_id']!r}" in message or "<row at line" in message
    assert column in message
    assert words in message


def test_duplicate_case_id(tmp_path):
    with pytest.raises(ConfigError, match="case 'c1', column 'case_id': duplicate"):
        load(tmp_path, [GOOD, GOOD])


def test_unknown_column(tmp_path):
    with pytest.raises(ConfigError, match=r"unknown columns \['body_mas_kg'\]"):
        load(tmp_path, [GOOD], header=[*HEADER, "body_mas_kg"])


def test_empty_sheet(tmp_path):
    with pytest.raises(ConfigError, match="no rows"):
        load(tmp_path, [])


def default_config():
    with open(REPO / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)


def test_shipped_config_validates_and_defaults_fill():
    config = validate_config(default_config(), SCHEMAS / "config.schema.yaml")
    assert config["kinematics"]["smoothing"]["butterworth"]["order"] == 2
    minimal = validate_config({}, SCHEMAS / "config.schema.yaml")
    assert minimal["kinematics"]["analysis_rate_hz"] == 1000
    assert minimal["kinematics"]["smoothing"]["method"] == "butterworth"
    assert minimal["import"]["fold_warn_m"] == 0.02


@pytest.mark.parametrize(
    "path, value, words",
    [
        (("kinematics", "smoothing", "method"), "kalman", "one of butterworth"),
        (("kinematics", "analysis_rate_hz"), -1, "> 0"),
        (("kinematics", "smotthing"), {}, "'smotthing' was unexpected"),
        (("kinematics", "smoothing", "butterworth", "order"), 2.5, "integer"),
    ],
)
def test_bad_config_is_refused(path, value, words):
    config = default_config()
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(ConfigError) as err:
        validate_config(config, SCHEMAS / "config.schema.yaml")
    assert words in str(err.value)


def test_auto_preset_is_accepted(tmp_path):
    cases = load(tmp_path, [{**GOOD, "skeleton_preset": "auto"}, {**GOOD, "case_id": "c2"}])
    assert cases.loc["c1", "skeleton_preset"] == "auto"


OPENSIM_HEADER = [*HEADER, "model_file", "force_file", "external_loads_file"]
OPENSIM = {
    **GOOD,
    "format": "opensim",
    "skeleton_preset": "",
    "body_mass_kg": "",
    "model_file": "model.osim",
}


def test_opensim_case_with_its_files_loads(tmp_path):
    for name in ("model.osim", "grf.mot", "grf.xml"):
        (tmp_path / name).write_text("x")
    row = {**OPENSIM, "force_file": "grf.mot", "external_loads_file": "grf.xml"}
    cases = load(tmp_path, [row], header=OPENSIM_HEADER)
    assert cases.loc["c1", "model_file"] == "model.osim"
    assert cases.loc["c1", "body_mass_kg"] != cases.loc["c1", "body_mass_kg"]  # empty: NaN


@pytest.mark.parametrize(
    "change, column",
    [
        ({}, "model_file"),
        ({"model_file": "here.osim", "force_file": "grf.mot"}, "force_file"),
        ({"model_file": "here.osim", "external_loads_file": "grf.xml"}, "external_loads_file"),
    ],
)
def test_missing_input_file_names_case_column_and_file(tmp_path, change, column):
    (tmp_path / "here.osim").write_text("x")
    row = {**OPENSIM, **change}
    with pytest.raises(ConfigError) as err:
        load(tmp_path, [row], header=OPENSIM_HEADER)
    message = str(err.value)
    assert f"case 'c1', column {column!r}: no such file" in message
    assert str(tmp_path / row[column]) in message


def test_missing_reference_moments_file_is_refused(tmp_path):
    row = {**GOOD, "reference_moments_file": "id.sto"}
    with pytest.raises(ConfigError, match="column 'reference_moments_file': no such file"):
        load(tmp_path, [row], header=[*HEADER, "reference_moments_file"])


def test_opensim_case_needs_a_model_file_column(tmp_path):
    row = {k: v for k, v in OPENSIM.items() if k != "model_file"}
    with pytest.raises(ConfigError, match="model_file"):
        load(tmp_path, [row])
