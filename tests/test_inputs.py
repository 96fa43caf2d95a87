"""A case's inputs read from its cases-sheet columns."""

from pathlib import Path

import numpy as np
import pytest

from aclmoments.defaults import schema_defaults
from aclmoments.formats.forceplate import ForceDataError
from aclmoments.formats.inputs import parse_plate_feet, read_case_force, read_case_pose

FOLD_WARN_M = schema_defaults()["import"]["fold_warn_m"]
THRESHOLD_N = schema_defaults()["grf"]["contact_threshold_N"]

REPO = Path(__file__).resolve().parents[1]

BMC_CASE = {
    "case_id": "bmc_running",
    "pose_file": "data/raw/bmc_running/ik_output_run.mot",
    "format": "opensim",
    "model_file": "data/raw/bmc_running/Rajagopal2015_scaled.osim",
    "height_m": 1.70,
    "body_mass_kg": float("nan"),
    "force_file": "data/raw/bmc_running/grf_run.mot",
    "external_loads_file": "data/raw/bmc_running/grf_setup.xml",
}


def test_opensim_case_and_its_measured_force():
    track = read_case_pose(BMC_CASE, base_dir=REPO, fold_warn_m=FOLD_WARN_M)
    assert track.quality["format"] == "opensim" and len(track.data) == 122
    loads, info = read_case_force(BMC_CASE, base_dir=REPO, threshold_N=THRESHOLD_N)
    assert info["forces"]["right"]["body"] == "calcn_r"
    assert loads["right_grf_z_N"].max() == pytest.approx(1751.2, abs=0.1)
    assert (
        read_case_force(
            {**BMC_CASE, "force_file": float("nan")}, base_dir=REPO, threshold_N=THRESHOLD_N
        )
        is None
    )
    with pytest.raises(ForceDataError, match="external_loads_file"):
        read_case_force(
            {**BMC_CASE, "external_loads_file": ""}, base_dir=REPO, threshold_N=THRESHOLD_N
        )


def test_bvh_case_with_the_automatic_preset():
    case = {
        "case_id": "cmu_127_13",
        "pose_file": "data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh",
        "format": "bvh",
        "skeleton_preset": "auto",
        "metres_per_unit": 0.0564444444,
        "up_axis": "+y",
        "frame_rate_hz": 120.0,
        "drop_first_frame": True,
    }
    track = read_case_pose(case, base_dir=REPO, fold_warn_m=FOLD_WARN_M)
    assert track.quality["preset"] == "cmu"
    assert track.quality["preset_choice"]["method"] == "auto"
    assert np.isclose(track.data["time_s"].iloc[0], 1 / 120)


def test_plate_feet():
    assert parse_plate_feet("1:right,2:left") == {1: "right", 2: "left"}
    assert parse_plate_feet("") is None
