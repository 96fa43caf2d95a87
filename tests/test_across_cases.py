"""The tables across cases (rules tables, input_quality, grf_vs_measured) from the chain of
shipped cases in memory (run_case), as their workflow scripts call them."""

from pathlib import Path

import numpy as np
import pytest

from aclmoments.estimation.measured import grf_vs_measured_rows
from aclmoments.formats.io import read_meta, read_table
from aclmoments.formats.opensim_io import read_storage_file
from aclmoments.outputs import tables
from aclmoments.pipeline.case import run_case
from aclmoments.studies.accuracy import input_quality

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "config" / "config.yaml"
L1_TRUTH = REPO / "data" / "raw" / "L1" / "truth.parquet"


@pytest.fixture(scope="module")
def l1():
    result = run_case("L1", config=CONFIG)
    fields = dict(result.params["dynamics"]["case"])
    fields.update(paper_reference="L1", truth_file=str(L1_TRUTH))
    return result, fields


def test_the_tables_of_a_case(l1):
    result, fields = l1
    st = result.stage_tables
    per_case = {
        "quality": st["pose"].meta["quality"],
        "kinematics": st["kinematics"].data,
        "grf": (st["grf"].data, st["grf"].meta),
        "newton_euler": st["newton_euler"].meta,
        "anthropometry": st["anthropometry"].meta,
        "simulation": st["simulation"].meta,
        "sim_vs_id": st["sim_vs_id"].data,
        "truth": read_meta(L1_TRUTH)["summary"],
    }
    rows = tables.case_tables([fields], [per_case], ic_peak_window_s=0.02)
    assert list(rows) == list(tables.CASE_TABLES)
    for name, table in rows.items():
        assert table and all(r["case_id"] == "L1" for r in table), name
    (summary,) = rows["kinematics_summary"]
    assert np.isfinite(summary["max_vertical_grf_N"]) and "truth_max_vertical_grf_N" in summary
    assert len(rows["inertia_comparison"]) == 16
    assert len(rows["sim_vs_id"]) == len(st["sim_vs_id"].data)


def test_input_quality_against_the_truth(l1):
    result, fields = l1
    sim = result.stage_tables["simulation"]
    truth, _ = read_table(L1_TRUTH)
    rows, curves, style = input_quality([fields], [(sim.data, sim.meta)], truth)
    assert list(curves) == ["truth", "L1"]
    assert style == {"side": "right", "suffix": "_ext_Nm", "convention": "external",
                     "frame": "jcs"}  # fmt: skip
    assert len(rows) == 6 and all(r["case_id"] == "L1" for r in rows)
    assert "right_knee_valgus_ext_Nm" in curves["truth"][1]


def test_grf_vs_measured_of_the_measured_case():
    result = run_case("bmc_running", config=CONFIG, simulate=False)
    st = result.stage_tables
    case = {"case_id": "bmc_running", "injured_side": "left", "body_mass_kg": None,
            "height_m": 1.70, "reference_moments_file": "inverse_dynamics.sto"}  # fmt: skip
    reference = read_storage_file(REPO / "data" / "raw" / "bmc_running" / "inverse_dynamics.sto")
    per_case = {
        "quality": st["pose"].meta["quality"],
        **{k: st[k].data for k in ("grf", "grf_estimated", "newton_euler",
                                   "newton_euler_estimated")},
        "reference": reference[1],
    }  # fmt: skip
    (row,) = grf_vs_measured_rows([case], [per_case])
    assert row["case_id"] == "bmc_running"
    assert row["stance_start_s"] < row["stance_end_s"]
    assert any(k.startswith("opensim_id_") for k in row)
