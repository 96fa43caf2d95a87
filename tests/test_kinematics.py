"""Kinematics stage: contract columns, analysis grid, derivatives of known motions."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from settings_presets import smoothing

from aclmoments.estimation.kinematics import compute_kinematics, kinematics_columns
from aclmoments.formats.pose import coordinate_columns


def synthetic_pose(rate_hz=120.0, duration_s=2.0, f_hz=1.5):
    t = np.arange(int(duration_s * rate_hz) + 1) / rate_hz
    data = {"time_s": t}
    for k, col in enumerate(coordinate_columns()):
        data[col] = 0.1 * (k + 1) * np.sin(2 * np.pi * f_hz * t + 0.1 * k)
    data["pelvis_x_m"] = 3.3 * t  # running at 3.3 m/s
    return pd.DataFrame(data), f_hz


@pytest.mark.parametrize(
    "method, rate_hz, duration_s",
    [
        pytest.param("butterworth", 120.0, 2.0, id="butterworth"),
        pytest.param("none", 120.0, 2.0, id="none"),
        # The GCV search fits each of the 51 columns several times: a short, sparse track
        # (31 samples, 20 per period) keeps it to seconds.
        pytest.param("gcv_spline", 30.0, 1.0, id="gcv_spline"),
    ],
)
def test_columns_grid_and_known_derivatives(method, rate_hz, duration_s):
    pose, f = synthetic_pose(rate_hz=rate_hz, duration_s=duration_s)
    kin, info = compute_kinematics(
        pose,
        analysis_rate_hz=1000.0,
        settings=smoothing(method=method, butterworth_cutoff_hz=12.0),
    )
    assert list(kin.columns) == kinematics_columns()
    assert not kin.isna().any().any()
    assert_allclose(np.diff(kin["time_s"]), 1e-3, atol=1e-12)
    inner = (kin["time_s"] > 0.2) & (kin["time_s"] < duration_s - 0.2)
    t = kin["time_s"][inner].to_numpy()
    w = 2 * np.pi * f
    k = 10  # an arbitrary coordinate
    col = coordinate_columns()[k]
    amp, phase = 0.1 * (k + 1), 0.1 * k
    # Away from the edges: the 12 Hz zero-lag filter passes 1.5 Hz within 0.1 % in amplitude;
    # the spline derivatives of smooth data are accurate to < 1 % (2 % for acceleration).
    assert_allclose(kin[col][inner], amp * np.sin(w * t + phase), atol=2e-3 * amp)
    assert_allclose(kin[f"{col}_s"][inner], amp * w * np.cos(w * t + phase), atol=1e-2 * amp * w)
    assert_allclose(
        kin[f"{col}_s2"][inner], -amp * w**2 * np.sin(w * t + phase), atol=2e-2 * amp * w**2
    )
    assert_allclose(kin["pelvis_x_m_s"][inner], 3.3, atol=1e-3)
    assert info["n_samples"] == len(kin)


def test_window_crops_after_smoothing():
    pose, _ = synthetic_pose()
    full, _ = compute_kinematics(pose, analysis_rate_hz=500.0, settings=smoothing())
    part, _ = compute_kinematics(
        pose, analysis_rate_hz=500.0, settings=smoothing(), window_s=(0.5, 1.0)
    )
    assert part["time_s"].iloc[0] == pytest.approx(0.5)
    assert part["time_s"].iloc[-1] == pytest.approx(1.0)
    # Smoothing the whole track first: the cropped values equal the full run's.
    merged = full.merge(part, on="time_s", suffixes=("", "_part"))
    assert len(merged) == len(part)
    assert_allclose(
        merged["left_knee_flexion_rad"], merged["left_knee_flexion_rad_part"], atol=1e-12
    )
    with pytest.raises(ValueError, match="outside the pose track"):
        compute_kinematics(pose, analysis_rate_hz=500.0, settings=smoothing(), window_s=(0.5, 9.0))


def test_winter_cutoff_is_chosen_and_recorded():
    pose, _ = synthetic_pose()
    rng = np.random.default_rng(1)
    cols = coordinate_columns()
    pose[cols] += rng.normal(0, 0.005, size=(len(pose), len(cols)))
    _, info = compute_kinematics(
        pose, analysis_rate_hz=500.0, settings=smoothing(cutoff_selection="winter")
    )
    assert 1.0 <= info["butterworth_cutoff_hz"] <= 20.0
    assert info["winter_signals"] == len(cols)


@pytest.mark.parametrize("method", ["butterworth", "wma"])
def test_batched_kinematics_of_several_tracks_is_the_stage_per_track(method):
    """batch_kinematics (the draws' form of the stage) gives every track what
    compute_kinematics gives it alone, with the track's own cutoff, over a window."""
    from dataclasses import replace

    from aclmoments.estimation.kinematics import batch_kinematics

    pose, _ = synthetic_pose(duration_s=1.0)
    columns = coordinate_columns()
    x = pose[columns].to_numpy()
    rng = np.random.default_rng(4)
    tracks = [x, x + 0.01 * rng.standard_normal(x.shape)]
    factors = [1.0, 0.8] if method == "butterworth" else [1.0, 1.0]
    settings = smoothing(method=method, butterworth_cutoff_hz=12.0)
    window = (0.2, 0.8)
    batch = batch_kinematics(pose, tracks, factors, analysis_rate_hz=500.0, settings=settings,
                             window_s=window)  # fmt: skip
    for (t, q, v, a, info), track, factor in zip(batch, tracks, factors, strict=True):
        alone = pose.copy()
        alone[columns] = track
        own = replace(settings, butterworth_cutoff_hz=12.0 * factor)
        kin, _ = compute_kinematics(alone, analysis_rate_hz=500.0, settings=own, window_s=window)
        assert_allclose(t, kin["time_s"], rtol=0, atol=1e-12)
        for values, suffix in ((q, ""), (v, "_s"), (a, "_s2")):
            expected = kin[[f"{c}{suffix}" for c in columns]].to_numpy()
            scale = np.abs(expected).max()
            assert_allclose(values, expected, rtol=0, atol=1e-10 * scale)
        if method == "butterworth":
            assert info["butterworth_cutoff_hz"] == pytest.approx(12.0 * factor)
