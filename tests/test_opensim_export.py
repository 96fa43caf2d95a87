"""OpenSim exports: the Storage header as OpenSim documents it, and the values read back."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from aclmoments import conventions as cv
from aclmoments.formats.opensim_export import case_storage_files, read_storage, to_opensim_axes
from aclmoments.formats.pose import coordinate_columns
from aclmoments.physics.loads import FootLoads


def kinematics(n=20):
    t = np.arange(n) * 0.001
    data = {"time_s": t}
    for k, col in enumerate(coordinate_columns()):
        data[col] = 0.01 * (k + 1) * np.sin(5 * t + k)
        data[f"{col}_s"] = np.zeros(n)
        data[f"{col}_s2"] = np.zeros(n)
    return pd.DataFrame(data)


def grf(n=20):
    loads = FootLoads.zero(np.arange(n) * 0.001)
    loads.force_N["right"][:] = [100.0, -50.0, 700.0]
    loads.cop_m["right"][:] = [0.3, -0.1, 0.0]
    loads.free_moment_Nm["right"][:] = 2.5
    loads.contact["right"][:] = True
    return loads.to_table()


def test_storage_files_have_openSim_headers_and_read_back(tmp_path):
    kin, g = kinematics(), grf()
    moments = pd.DataFrame(
        {
            "time_s": kin["time_s"],
            "right_knee_valgus_Nm": np.arange(20.0),
            "residual_fx_N": np.zeros(20),
        }
    )
    files = case_storage_files(
        case_id="c", kinematics=kin, grf=g, moments={"inverse_dynamics": moments}
    )
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    for name, degrees in (
        ("coordinates.mot", "yes"),
        ("grf.mot", "no"),
        ("moments_inverse_dynamics.sto", "no"),
    ):
        lines = (tmp_path / name).read_text().splitlines()
        header, table = read_storage(tmp_path / name)
        # OpenSim Storage: name line, version=1, nRows, nColumns (time included), inDegrees,
        # endheader, then the labels starting with "time".
        assert lines[1] == "version=1"
        assert header["nRows"] == str(len(table)) == "20"
        assert header["nColumns"] == str(table.shape[1])
        assert header["inDegrees"] == degrees
        assert lines[lines.index("endheader") + 1].split("\t")[0] == "time"
    _, coords = read_storage(tmp_path / "coordinates.mot")
    assert_allclose(
        coords["right_knee_flexion"], np.rad2deg(kin["right_knee_flexion_rad"]), rtol=1e-9
    )
    # Root translation in OpenSim axes: ty is the project's z (up), tz is -y.
    assert_allclose(coords["pelvis_ty"], kin["pelvis_z_m"], rtol=1e-9)
    assert_allclose(coords["pelvis_tz"], -kin["pelvis_y_m"], rtol=1e-9)
    assert len(coords.columns) == 1 + len(cv.COORDINATES)
    _, forces = read_storage(tmp_path / "grf.mot")
    assert_allclose(
        forces[["r_ground_force_vx", "r_ground_force_vy", "r_ground_force_vz"]],
        np.tile([100.0, 700.0, 50.0], (20, 1)),
    )
    assert_allclose(forces["r_ground_torque_y"], 2.5)
    assert_allclose(forces["l_ground_force_vy"], 0.0)
    _, mom = read_storage(tmp_path / "moments_inverse_dynamics.sto")
    assert list(mom.columns) == ["time", "right_knee_valgus_moment"]


def test_axes_are_a_proper_rotation():
    basis = to_opensim_axes(np.eye(3))
    assert np.linalg.det(basis) == pytest.approx(1.0)
