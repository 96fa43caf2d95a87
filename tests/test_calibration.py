"""Known answers of the calibrated bands: a draw equal to its truth has zero error curves, a
constant offset a constant one; the calibrated percentiles are those of the estimate plus
the scaled curves; a truth case's own design is left out."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from aclmoments.studies import calibration as cal
from aclmoments.studies.comparison import leg_coordinates


def _moments(t, side="right", offset=0.0):
    data = {"time_s": t}
    for k, coord in enumerate(leg_coordinates(side)):
        data[f"{coord}_ext_pct_BWh"] = np.sin(10 * t + k) + offset
    return pd.DataFrame(data)


def test_a_draw_equal_to_its_truth_has_zero_error_and_an_offset_a_constant_one():
    t = np.arange(0.0, 0.5, 0.001)
    truth = _moments(t)
    same = cal.residual_curves(truth, truth, 0.1, "right", "ext", (-0.05, 0.3))
    assert_allclose(same["residual_pct_BWh"], 0.0, atol=1e-12)
    assert set(same["axis"]) == {c.removeprefix("right_") for c in leg_coordinates("right")}
    assert same["time_from_ic_s"].min() == pytest.approx(-0.05)
    assert same["time_from_ic_s"].max() == pytest.approx(0.3)
    shifted = cal.residual_curves(_moments(t, offset=1.5), truth, 0.1, "right", "ext", (0, 0.3))
    assert_allclose(shifted["residual_pct_BWh"], 1.5, atol=1e-12)


def test_calibrated_percentiles_bracket_the_truth_not_the_estimate():
    grid = np.round(np.arange(0.0, 0.1001, 0.005), 6)
    rows = []
    for k, level in enumerate((1.0, 2.0, 3.0)):  # the estimator read 1-3 % BW x h too high
        rows.append(
            pd.DataFrame(
                {
                    "draw_id": f"d{k}",
                    "axis": "knee_valgus",
                    "time_from_ic_s": grid,
                    "residual_pct_BWh": level,
                }  # fmt: skip
            )
        )
    residuals = pd.concat(rows, ignore_index=True)
    t = np.array([-0.02, 0.0, 0.05, 0.1, 0.2])
    values = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
    pct = cal.calibrated_percentiles(t, values, residuals, "knee_valgus", 1000.0, (5, 50, 95))
    # 1 % of 1000 N m is 10 N m: the truth is the estimate minus 10, 20 or 30 N m.
    assert_allclose(pct[1, 1:4], values[1:4] - 20.0)
    assert_allclose(pct[0, 1:4], values[1:4] - 29.0)  # numpy's linear 5th percentile of 3
    assert_allclose(pct[2, 1:4], values[1:4] - 11.0)
    assert np.isnan(pct[:, [0, 4]]).all()  # outside the span: unknown, never extrapolated
    assert cal.calibrated_percentiles(t, values, residuals, "ankle_inversion", 1.0, (5,)) is None


def test_pooled_percentiles_take_in_the_errors_of_neighbouring_times():
    # One draw errs by +1 % BW x h before 50 ms after IC and by +3 % from then on; a second
    # draw the other way round: a step 10 ms earlier or later than the first's.
    grid = np.round(np.arange(0.0, 0.1001, 0.005), 6)
    curves = {"a": np.where(grid < 0.05, 1.0, 3.0), "b": np.where(grid < 0.04, 3.0, 1.0)}
    residuals = pd.concat(
        [
            pd.DataFrame(
                {"draw_id": k, "axis": "knee_valgus", "time_from_ic_s": grid, "residual_pct_BWh": v}
            )
            for k, v in curves.items()
        ],
        ignore_index=True,
    )
    t = np.array([0.0, 0.045, 0.1])
    values = np.zeros(3)
    instant = cal.calibrated_percentiles(t, values, residuals, "knee_valgus", 100.0, (0, 100))
    pooled = cal.calibrated_percentiles(t, values, residuals, "knee_valgus", 100.0, (0, 100), 0.01)
    # At 45 ms both draws err by +1 (a before its step, b after its own): no spread.
    assert_allclose(instant[:, 1], [-1.0, -1.0])
    # Within 10 ms of 45 ms the draws also err by +3: the band spans both errors.
    assert_allclose(pooled[:, 1], [-3.0, -1.0])
    # Far from the steps pooling changes nothing; the same values as at a single instant.
    assert_allclose(pooled[:, [0, 2]], instant[:, [0, 2]])
    assert_allclose(instant[:, 0], [-3.0, -1.0])


def test_leave_one_design_out():
    residuals = pd.DataFrame(
        {"design": ["L1", "L2", "L2", "L3"], "quality": ["video", "video", "lab", "video"]}
    )
    sub = cal.calibration_subset(residuals, "video", "L2")
    assert list(sub["design"]) == ["L1", "L3"]
    assert len(cal.calibration_subset(residuals, "video", None)) == 3


def test_calibrated_columns_reach_the_coverage_table():
    from aclmoments.studies import uncertainty as unc
    from aclmoments.studies import uncertainty_bands as ub

    t = np.arange(-0.05, 0.3001, 0.001)
    band = pd.DataFrame({"time_s": t + 0.1, "time_from_ic_s": t})
    truth = pd.DataFrame({"time_s": t + 0.1})
    for coord in leg_coordinates("right"):
        col = f"{coord}_ext_Nm"
        band[col] = 0.0
        for p in unc.PERCENTILES:  # a Monte-Carlo band that misses the truth at 5 N m
            band[unc.percentile_column(col, p)] = 0.0
        band[cal.calibrated_column(col, 5)] = -10.0
        band[cal.calibrated_column(col, 95)] = 10.0
        truth[col] = 5.0
    rows = ub.coverage_rows("c", band, truth, 0.1, "right", "ext")
    assert all(r["coverage"] == 0.0 for r in rows)
    assert all(r["calibrated_coverage"] == 1.0 for r in rows)
    assert all(r["calibrated_band_width_Nm"] == pytest.approx(20.0) for r in rows)
    note = ub.coverage_note(rows, 0.8)
    assert "Calibrated bands" in note and "6 of 6" in note


def test_the_coverage_table_tells_peak_signs_the_calibrated_band_resolves():
    # The estimate's peaks are +20 N m (knee axes) and -20 N m (ankle axes) at 50 ms; the
    # truth's are +8 N m everywhere. The calibrated band is +-10 N m about the estimate on
    # the knee axes (resolved) and +-30 N m on the ankle axes (straddles zero).
    from aclmoments.studies import uncertainty as unc
    from aclmoments.studies import uncertainty_bands as ub

    t = np.round(np.arange(-0.05, 0.3001, 0.001), 6)
    bump = np.exp(-(((t - 0.05) / 0.02) ** 2))
    band = pd.DataFrame({"time_s": t + 0.1, "time_from_ic_s": t})
    truth = pd.DataFrame({"time_s": t + 0.1})
    for coord in leg_coordinates("right"):
        col = f"{coord}_ext_Nm"
        knee = "knee" in coord
        band[col] = (20.0 if knee else -20.0) * bump
        for p in unc.PERCENTILES:
            band[unc.percentile_column(col, p)] = band[col]
        half = 10.0 if knee else 30.0
        band[cal.calibrated_column(col, 5)] = band[col] - half
        band[cal.calibrated_column(col, 95)] = band[col] + half
        truth[col] = 8.0 * bump
    rows = {r["axis"]: r for r in ub.coverage_rows("c", band, truth, 0.1, "right", "ext")}
    for axis, r in rows.items():
        knee = axis.startswith("knee")
        assert r["peak_sign_right"] == float(knee) and r["peak_sign_resolved"] == float(knee)
    note = ub.coverage_note(list(rows.values()), 0.8)
    assert "keeps to one side of zero on 3 case-axis pairs, 3 of them" in note
    assert "straddles zero on 3, 0 of them" in note


def test_leave_one_design_out_coverage_measures_the_band_of_the_other_designs():
    grid = np.round(np.arange(0.0, 0.1001, 0.005), 6)
    rng = np.random.default_rng(0)
    rows = []
    for design, offset in (("A", 0.0), ("B", 0.0), ("C", 0.0), ("D", 5.0)):
        for k in range(10):
            rows.append(
                pd.DataFrame(
                    {
                        "quality": "video",
                        "axis": "knee_valgus",
                        "design": design,
                        "draw_id": f"{design}{k}",
                        "time_from_ic_s": grid,
                        "residual_pct_BWh": offset + rng.normal(0.0, 1.0, grid.size),
                    }
                )
            )
    table = cal.leave_one_design_out_coverage(
        pd.concat(rows, ignore_index=True), (0.0, 0.1), 0.02, 0.8
    ).set_index("design")
    # A, B and C err alike: a 5-95 % band of the others holds about 90 % of their errors
    # (the others' band includes D's offset errors, so a little more).
    assert (table.loc[["A", "B", "C"], "mean_coverage"] > 0.8).all()
    # D errs 5 % BW x h off the others: their band cannot hold its errors.
    assert table.loc["D", "mean_coverage"] < 0.2
    assert table.loc["D", "draws_at_target_fraction"] == 0.0
    assert (table["draws"] == 10).all() and (table["training_draws"] == 30).all()


def test_error_curves_of_the_validation_draws_from_their_moments_and_truth():
    """A draw whose moments are its truth's plus 1 % BW x h errs by 1 everywhere; the two
    draws sharing the truth publish it once."""
    from pathlib import Path

    from aclmoments.formats import io
    from aclmoments.studies.accuracy import published_truth

    truth, _ = io.read_table(Path(__file__).resolve().parents[1] / "data/raw/L1/truth.parquet")
    conventions = {"moment_convention": "external", "moment_frame": "jcs"}
    published = published_truth(truth, "right", conventions, 91.0, 1.85)
    moments = published.copy()
    for col in [c for c in moments if c.endswith("_pct_BWh")]:
        moments[col] += 1.0
    draws = [
        {"case_id": f"d{k}", "design": "L1", "quality": "video", "draw": k,
         "injured_side": "right", "body_mass_kg": 91.0, "height_m": 1.85, "ic_time_s": 0.12}
        for k in range(2)
    ]  # fmt: skip
    table = cal.estimator_residuals(
        draws, [moments, moments], [truth, truth], conventions, (-0.05, 0.1)
    )
    assert sorted(table["draw_id"].unique()) == ["d0", "d1"]
    assert set(table["axis"]) == {c.removeprefix("right_") for c in leg_coordinates("right")}
    np.testing.assert_allclose(table["residual_pct_BWh"], 1.0, atol=1e-9)
    md = cal.residuals_markdown(table, cal.residuals_caption(conventions))
    assert md.startswith("Error curves of the estimator") and "knee_valgus" in md


def test_calibration_check_names_the_triples_below_the_target():
    grid = np.round(np.arange(0.0, 0.1001, 0.005), 6)
    rng = np.random.default_rng(0)
    residuals = pd.concat(
        [
            pd.DataFrame({"quality": "video", "axis": "knee_valgus", "design": design,
                          "draw_id": f"{design}{k}", "time_from_ic_s": grid,
                          "residual_pct_BWh": offset + rng.normal(0.0, 1.0, grid.size)})
            for design, offset in (("A", 0.0), ("B", 0.0), ("C", 0.0), ("D", 5.0))
            for k in range(10)
        ],
        ignore_index=True,
    )  # fmt: skip
    table, caption, md = cal.calibration_check(residuals, "errors.parquet", (0.0, 0.1), 0.02, 0.8)
    assert len(table) == 4 and "validation draw of errors.parquet" in caption
    assert "**3 of 4**" in md and "- video knee_valgus, D:" in md
    assert md.startswith(caption)
