"""Model pictures: MuJoCo offscreen where available, stick figures otherwise, never a crash."""

import numpy as np
import pytest

from aclmoments.formats.pose import coordinate_columns
from aclmoments.outputs import render
from aclmoments.physics import engines
from aclmoments.physics.bodymodel import anthropometry_table, build_mjcf, geometry_from_height
from aclmoments.physics.loads import FootLoads


@pytest.fixture()
def case(tmp_path):
    geometry = geometry_from_height(1.75, "male")
    table = anthropometry_table(70.0, 1.75, "male", geometry)
    path = tmp_path / "model.xml"
    path.write_text(build_mjcf(table, geometry, model_name="t"))
    n = 200
    t = np.arange(n) * 0.001
    kin = {"time_s": t}
    for col in coordinate_columns():
        kin[col] = np.zeros(n)
        kin[f"{col}_s"] = np.zeros(n)
        kin[f"{col}_s2"] = np.zeros(n)
    kin["pelvis_z_m"] = np.full(n, 0.95)
    loads = FootLoads.zero(t)
    loads.contact["right"][50:150] = True
    loads.force_N["right"][50:150] = [0.0, 0.0, 700.0]
    grf = loads.to_table()
    grf["grf_vertical_N"] = grf["right_grf_z_N"]
    import pandas as pd

    mj, _, cmap = engines.load_model(path)
    return mj, cmap, pd.DataFrame(kin), grf, {"ic_time_s": 0.05, "ground_height_m": 0.0}


def test_fallback_to_stick_figures_when_rendering_fails(case, monkeypatch, caplog):
    def broken(*args, **kwargs):
        raise RuntimeError("no OpenGL here")

    monkeypatch.setattr(render, "render_frames", broken)
    fig, how = render.model_frames_figure(*case, case_id="t", injured_side="right")
    assert how == "matplotlib"
    assert len(fig.axes) == 3
    assert "rendering unavailable" in caplog.text


def test_instants_are_ic_peak_and_ic_plus_100_ms(case):
    _, _, _, grf, _ = case
    times, labels = render.instants_at_ic_peak_and_after(grf, "right", 0.05)
    assert times[0] == pytest.approx(0.05) and times[2] == pytest.approx(0.15)
    assert 0.05 <= times[1] <= 0.149
    assert labels[1] == "peak vertical GRF"


def test_side_view_looks_at_the_injured_side():
    # Facing +x, the right side is -y: the camera looks along +y (MuJoCo azimuth 90).
    assert render.side_view_azimuth_deg(np.array([1.0, 0.0, 0.0]), "right") == pytest.approx(90)
    assert render.side_view_azimuth_deg(np.array([1.0, 0.0, 0.0]), "left") == pytest.approx(-90)
