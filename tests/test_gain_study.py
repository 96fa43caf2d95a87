"""The gain study of the workflow's rule gain_study on a shipped case: a row per gain pair."""

from pathlib import Path

import numpy as np

from aclmoments.formats.io import read_table
from aclmoments.pipeline.case import run_case
from aclmoments.studies.gain_study import gain_study

REPO = Path(__file__).resolve().parents[1]


def test_one_row_per_case_and_gain_pair_with_the_truth_error():
    result = run_case("L1", config=REPO / "config" / "config.yaml", simulate=False)
    grf = result.stage_tables["grf"]
    tables = {
        "model": (result.body.mj, None, result.body.cmap),
        "kinematics": result.stage_tables["kinematics"].data,
        "grf": (grf.data, grf.meta),
        "truth": read_table(REPO / "data" / "raw" / "L1" / "truth.parquet")[0],
    }
    simulation = {"sweep_kp_per_s": [2000.0], "sweep_kv_Nm_s_per_rad": [1000.0, 3000.0],
                  "damping_Nm_s_per_rad": 1.0, "timestep_s": 0.001}  # fmt: skip
    study = gain_study([{"case_id": "L1", "injured_side": "right"}], [tables], simulation)
    assert study[["kp_per_s", "kv_Nm_s_per_rad"]].values.tolist() == [
        [2000.0, 1000.0],
        [2000.0, 3000.0],
    ]
    assert study["stable"].all() and (study["case_id"] == "L1").all()
    assert np.isfinite(study["truth_moment_rms_Nm"]).all()
