"""The loads of inverse dynamics and simulation get the kinematics' bandwidth: known answers
of :func:`aclmoments.physics.loads.matched_load_table` and
:func:`aclmoments.physics.loads.load_bandwidth`."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from aclmoments.physics.loads import SIDES, FootLoads, load_bandwidth, matched_load_table

BW = 70.0 * 9.81
DT = 0.001


def load_table(fz, cop_x=0.1, free=0.0):
    """A right-foot load with vertical force ``fz`` (N,), a braking force of 0.2 fz, the COP
    fixed at (cop_x, 0.05, 0.0) and a free moment ``free``; the left foot unloaded."""
    t = np.arange(len(fz)) * DT
    out = {"time_s": t}
    for s in SIDES:
        on = fz > 0 if s == "right" else np.zeros(len(fz), bool)
        f = (
            np.stack([-0.2 * fz, np.zeros_like(fz), fz], axis=1)
            if s == "right"
            else 0 * fz[:, None] * np.ones(3)
        )
        for k, a in enumerate("xyz"):
            out[f"{s}_grf_{a}_N"] = f[:, k]
        cop = np.where(on[:, None], [cop_x, 0.05, 0.0], 0.0)
        for k, a in enumerate("xyz"):
            out[f"{s}_cop_{a}_m"] = cop[:, k]
        out[f"{s}_free_moment_Nm"] = np.where(on, free, 0.0)
        out[f"{s}_contact"] = on
    table = pd.DataFrame(out)
    for a in "xyz":
        table[f"grf_{a}_N"] = table[f"left_grf_{a}_N"] + table[f"right_grf_{a}_N"]
    return table


def half_sine(n=600, start=150, stop=400, peak=2.5 * BW):
    fz = np.zeros(n)
    k = np.arange(stop - start)
    fz[start:stop] = peak * np.sin(np.pi * k / (stop - start))
    return fz


def test_no_filter_returns_the_loads_unchanged():
    table = load_table(half_sine())
    out = matched_load_table(table, {"method": "none", "reason": "test"}, BW)
    pd.testing.assert_frame_equal(out, table)


def test_butterworth_keeps_a_steady_load_and_its_cop():
    table = load_table(np.full(800, BW), cop_x=0.12, free=3.0)
    band = {"method": "butterworth", "cutoff_hz": 6.0, "order": 2}
    out = matched_load_table(table, band, BW)
    inner = slice(200, 600)
    assert_allclose(out["right_grf_z_N"].to_numpy()[inner], BW, rtol=1e-6)
    assert_allclose(out["right_cop_x_m"].to_numpy()[inner], 0.12, atol=1e-6)
    assert_allclose(out["right_free_moment_Nm"].to_numpy()[inner], 3.0, atol=1e-4)


def test_butterworth_spreads_the_impact_and_keeps_the_impulse():
    fz = half_sine()
    table = load_table(fz)
    band = {"method": "butterworth", "cutoff_hz": 6.0, "order": 2}
    out = matched_load_table(table, band, BW)
    filtered = out["right_grf_z_N"].to_numpy()
    # Lower and wider: the load starts before IC, as the smoothed segment accelerations do.
    assert filtered.max() < fz.max()
    assert filtered[140] > 0.01 * BW
    # The impulse (and so the momentum change) is kept, to the part below the cut-off.
    assert np.trapezoid(filtered, dx=DT) == pytest.approx(np.trapezoid(fz, dx=DT), rel=0.02)
    # The wrench about the origin is kept where the load is on: the COP stays at the foot.
    on = filtered > 0.2 * BW
    assert_allclose(out["right_cop_x_m"].to_numpy()[on], 0.1, atol=1e-9)
    # Totals follow the feet.
    assert_allclose(out["grf_z_N"], out["right_grf_z_N"] + out["left_grf_z_N"])
    FootLoads.from_table(out)  # a valid load table


def test_load_bandwidth_follows_the_kinematics_smoothing():
    info = {"method": "butterworth", "butterworth_cutoff_hz": 6.0, "butterworth_order": 2}
    assert load_bandwidth(info) == {"method": "butterworth", "cutoff_hz": 6.0, "order": 2}
    wma = load_bandwidth({"method": "wma", "wma_window_s": 0.05, "wma_weights": "uniform"})
    assert wma == {"method": "wma", "window_s": 0.05, "weights": "uniform"}
    assert load_bandwidth({"method": "gcv_spline"})["method"] == "none"
    assert load_bandwidth(info, already_matched="measured")["method"] == "none"


def test_moving_average_bandwidth_filters_too():
    table = load_table(half_sine())
    out = matched_load_table(
        table, {"method": "wma", "window_s": 0.05, "weights": "triangular"}, BW
    )
    assert out["right_grf_z_N"].max() < table["right_grf_z_N"].max()
    with pytest.raises(ValueError, match="unknown load bandwidth"):
        matched_load_table(table, {"method": "median"}, BW)
