"""Known answers of the accuracy metrics against a truth (aclmoments.studies.validation)."""

import numpy as np
import pandas as pd
import pytest

from aclmoments.studies.validation import (
    grf_metrics,
    moment_metrics,
    summarise_draws,
    summary_markdown,
)

MASS = 70.0
BW = MASS * 9.81


def table(start_s, end_s, peak_bw=2.0, cop_x=0.1):
    t = np.arange(0.0, 0.5, 0.001)
    on = (t >= start_s - 1e-9) & (t <= end_s + 1e-9)
    fz = np.where(on, peak_bw * BW * np.sin(np.pi * (t - start_s) / (end_s - start_s)), 0.0)
    return pd.DataFrame(
        {
            "time_s": t,
            "right_contact": on,
            "right_grf_z_N": fz,
            "right_cop_x_m": np.where(on, cop_x, np.nan),
            "right_cop_y_m": np.where(on, 0.0, np.nan),
        }
    )


def test_a_perfect_estimate_scores_zero():
    truth = table(0.1, 0.35)
    m = grf_metrics(truth, truth, "right", MASS)
    assert m["stance_start_error_ms"] == pytest.approx(0.0, abs=1e-9)
    assert m["stance_end_error_ms"] == pytest.approx(0.0, abs=1e-9)
    assert m["peak_vertical_grf_error_percent"] == pytest.approx(0.0, abs=1e-9)
    assert m["vertical_grf_rms_error_BW"] == pytest.approx(0.0, abs=1e-12)
    assert m["cop_rms_error_mm"] == pytest.approx(0.0, abs=1e-9)


def test_stance_timing_peak_and_cop_errors_have_their_signs():
    truth = table(0.1, 0.35)
    late = table(0.11, 0.38, peak_bw=2.2, cop_x=0.12)
    m = grf_metrics(late.fillna(0.0), truth, "right", MASS)
    assert m["stance_start_error_ms"] == pytest.approx(10.0, abs=1e-6)
    assert m["stance_end_error_ms"] == pytest.approx(30.0, abs=1e-6)
    # 10 ms late is within the 20 ms tolerance, 30 ms is not.
    assert (m["stance_start_within_20ms"], m["stance_end_within_20ms"]) == (1.0, 0.0)
    assert m["peak_vertical_grf_error_percent"] == pytest.approx(10.0, rel=1e-3)
    assert m["cop_rms_error_mm"] == pytest.approx(20.0, abs=1e-6)


def test_the_knee_abduction_error_is_told_against_the_truths_own_size_and_sign():
    # A truth moment of 30 N m amplitude over 0-150 ms after IC (0.1 s): an estimate 1.5 times
    # it has an RMS error of half the truth's own RMS and the peak's sign right; one of the
    # opposite sign, twice it and the wrong sign; one at zero, exactly its RMS.
    truth = table(0.1, 0.35)
    t = truth["time_s"].to_numpy()
    axes = ("knee_flexion", "knee_valgus", "knee_int_rotation", "ankle_dorsiflexion",
            "ankle_inversion", "ankle_int_rotation")  # fmt: skip
    shape = 30.0 * np.sin(2 * np.pi * (t - 0.1) / 0.6) + 5.0
    for axis in axes:
        truth[f"right_{axis}_Nm"] = shape

    def scored(factor):
        est = truth.copy()
        for axis in axes:
            est[f"right_{axis}_Nm"] = factor * shape
        return moment_metrics(est, truth, "right", MASS, 1.8, None)

    own = scored(1.0)["knee_valgus_truth_rms_Nm"]
    window = (t - 0.1 >= 0.0) & (t - 0.1 <= 0.15)
    assert own == pytest.approx(np.sqrt(np.mean(shape[window] ** 2)), rel=1e-9)
    m = scored(1.5)
    assert m["knee_valgus_rms_error_to_truth_rms"] == pytest.approx(0.5, rel=1e-9)
    assert m["knee_valgus_peak_sign_right"] == 1.0
    m = scored(-1.0)
    assert m["knee_valgus_rms_error_to_truth_rms"] == pytest.approx(2.0, rel=1e-9)
    assert m["knee_valgus_peak_sign_right"] == 0.0
    assert scored(0.0)["knee_valgus_rms_error_to_truth_rms"] == pytest.approx(1.0, rel=1e-9)
    assert m["knee_valgus_truth_rms_pct_BW_h"] == pytest.approx(
        100.0 * own / (MASS * 9.81 * 1.8), rel=1e-3
    )


def test_no_estimated_contact_gives_no_stance_timing():
    truth = table(0.1, 0.35)
    none = truth.copy()
    none["right_contact"] = False
    none["right_grf_z_N"] = 0.0
    m = grf_metrics(none.fillna(0.0), truth, "right", MASS)
    assert np.isnan(m["stance_start_error_ms"]) and np.isnan(m["stance_end_error_ms"])
    # A stance the estimate misses counts as outside the tolerance, not as a missing draw.
    assert (m["stance_start_within_20ms"], m["stance_end_within_20ms"]) == (0.0, 0.0)


def test_the_summary_shows_the_fraction_of_draws_within_the_stance_tolerance():
    draws = pd.DataFrame(
        {
            "design": ["L1"] * 4,
            "quality": ["video"] * 4,
            "source": ["id"] * 4,
            "draw": [0, 1, 2, 3],
            "stance_end_error_ms": [5.0, -15.0, 30.0, -60.0],
            "stance_end_within_20ms": [1.0, 1.0, 0.0, 0.0],
        }
    )
    summary = summarise_draws(draws, keys=("design", "quality", "source"))
    text = summary_markdown(summary, metrics=("stance_end_error_ms", "stance_end_within_20ms"))
    assert text.splitlines()[-1].endswith("| 50 % |")
