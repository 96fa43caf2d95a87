"""The real running trial end to end through the library: OpenSim import, kinematics, the
16-segment model, the Newton's-law GRF, and inverse dynamics with the measured and the
estimated load, scored against the force plate and OpenSim's inverse dynamics.

The bounds are the accuracy of the current method with margin: a regression that makes the
import, the frames or the inverse dynamics worse fails here.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from settings_presets import plain_grf, smoothing

from aclmoments import conventions as cv
from aclmoments.estimation.grf import compute_grf
from aclmoments.estimation.kinematics import compute_kinematics
from aclmoments.estimation.measured import grf_vs_measured_row, measured_grf_table, measured_stance
from aclmoments.formats.forceplate import prepare_measured_loads, read_external_loads
from aclmoments.formats.opensim_io import import_opensim, read_storage_file
from aclmoments.physics import bodymodel, engines
from aclmoments.physics import inverse_dynamics as idyn
from aclmoments.physics.com import com_kinematics, state_arrays
from aclmoments.physics.loads import FootLoads
from aclmoments.physics.sole import SOLE_POINTS

REPO = Path(__file__).resolve().parents[1]
BMC = REPO / "data/raw/bmc_running"
HEIGHT_M = 1.70  # not published; the scores in % BW x height scale with it
CUTOFF_HZ = 10.0


@pytest.fixture(scope="module")
def trial(tmp_path_factory):
    track = import_opensim(BMC / "Rajagopal2015_scaled.osim", BMC / "ik_output_run.mot")
    mass = track.quality["model_mass_kg"]
    settings = smoothing(butterworth_cutoff_hz=CUTOFF_HZ)
    kin, _ = compute_kinematics(track.data, analysis_rate_hz=1000.0, settings=settings)
    geometry = bodymodel.geometry_from_skeleton(track.skeleton, HEIGHT_M)
    table = bodymodel.anthropometry_table(mass, HEIGHT_M, "male", geometry)
    path = tmp_path_factory.mktemp("bmc") / "model.xml"
    path.write_text(bodymodel.build_mjcf(table, geometry, model_name="bmc", timestep_s=0.001))
    mj, pm, cmap = engines.load_model(path)
    body_joint = engines.pinocchio_body_joints(mj, pm)
    t = kin["time_s"].to_numpy()
    q, v, a = state_arrays(kin)
    com = com_kinematics(pm, cmap, body_joint, t, q, v, a)
    names = tuple(f"{s}_{p}" for s in cv.SIDES for p in SOLE_POINTS)
    sites, _ = engines.site_and_body_trajectories(mj, cmap, q, sites=names, bodies=())
    sole = {s: {p: sites[f"{s}_{p}"] for p in SOLE_POINTS} for s in cv.SIDES}
    raw, _ = read_external_loads(BMC / "grf_setup.xml")
    measured = prepare_measured_loads(raw, t, cutoff_hz=CUTOFF_HZ)
    ic, _ = measured_stance(measured, "right")
    estimated, info = compute_grf(t, com, sole, mass, "right", plain_grf(), ic_time_s=ic)
    measured_grf, measured_info = measured_grf_table(
        estimated, info, measured, mass_kg=mass, injured_side="right"
    )

    def moments(loads):
        tau = idyn.pinocchio_inverse_dynamics(
            pm, cmap, body_joint, q, v, a, FootLoads.from_table(loads)
        )
        return pd.DataFrame(
            {"time_s": t, **{f"{c}_Nm": tau[:, k] for k, c in enumerate(cv.COORDINATES)}}
        )

    _, reference = read_storage_file(BMC / "inverse_dynamics.sto")
    row = grf_vs_measured_row(
        "bmc_running",
        estimated,
        measured,
        moments(estimated),
        moments(measured_grf),
        body_mass_kg=mass,
        height_m=HEIGHT_M,
        side="right",
        reference=reference,
        correspondence=track.quality["opensim_coordinates"],
    )
    return {
        "row": row,
        "measured_grf": measured_grf,
        "info": measured_info,
        "mass": mass,
        "figure_inputs": (estimated, measured, moments(estimated), moments(measured_grf)),
        "reference": reference,
        "correspondence": track.quality["opensim_coordinates"],
    }


def test_measured_load_moments_agree_with_opensim_inverse_dynamics(trial):
    row = trial["row"]
    # Different body models (de Leva's 16 segments against Rajagopal's bodies), filters
    # (10 Hz here, 6 Hz in OpenSim) and knee axes: about 9 N m RMS over the stance.
    assert row["opensim_id_knee_flexion_rms_Nm"] < 15.0
    assert row["opensim_id_ankle_dorsiflexion_rms_Nm"] < 15.0
    assert row["opensim_id_knee_flexion_rms_percent_bw_height"] < 1.3


def test_newtons_law_estimate_is_scored_against_the_plate(trial):
    row = trial["row"]
    assert row["stance_start_s"] == pytest.approx(0.046, abs=0.01)
    assert row["stance_end_s"] == pytest.approx(0.30, abs=0.01)
    assert row["peak_vertical_measured_N"] == pytest.approx(1729.0, abs=15.0)  # 10 Hz filtered
    assert abs(row["peak_vertical_error_percent"]) < 25.0
    assert row["vertical_rms_error_percent_bw"] < 25.0
    assert row["cop_rms_error_mm"] < 120.0
    for key in ("knee_flexion", "knee_valgus", "ankle_dorsiflexion"):
        assert np.isfinite(row[f"{key}_rms_percent_bw_height"])


def test_measured_grf_table_has_the_estimates_columns_and_the_measured_ic(trial):
    table, info = trial["measured_grf"], trial["info"]
    assert info["grf_source"] == "measured" and info["ic_source"] == "measured force"
    assert info["ic_time_s"] == pytest.approx(0.046, abs=0.01)
    bw = trial["mass"] * 9.81
    assert table["grf_vertical_BW"].max() == pytest.approx(1729.0 / bw, abs=0.03)
    assert not table["double_support"].any()
    # The right foot lands again at about 0.74 s, beside the plates.
    late = info["unmeasured_contact_intervals_s"][-1]
    assert late[0] == pytest.approx(0.74, abs=0.03) and table["unmeasured_contact"].any()


def test_figure_of_estimated_against_measured(trial, tmp_path):
    from aclmoments.formats.io import save_figure
    from aclmoments.outputs.figures import plot_grf_vs_measured

    fig = plot_grf_vs_measured(
        *trial["figure_inputs"],
        case_id="bmc_running",
        side="right",
        body_mass_kg=trial["mass"],
        height_m=HEIGHT_M,
        reference=trial["reference"],
        correspondence=trial["correspondence"],
    )
    labels = [line.get_label() for line in fig.axes[3].get_lines()]
    assert "OpenSim ID" in labels and "measured load" in labels
    save_figure(fig, tmp_path / "grf_vs_measured.png")
    assert (tmp_path / "grf_vs_measured.png").stat().st_size > 10_000
