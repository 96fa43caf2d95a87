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
    # truth's are +8 N m everywhere. The calibrated band is +-5 N m about the estimate on
    # the knee axes (every path inside it peaks at +15 N m or more, and reaches -5 N m at
    # most: resolved) and +-30 N m on the ankle axes (straddles zero).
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
        half = 5.0 if knee else 30.0
        band[cal.calibrated_column(col, 5)] = band[col] - half
        band[cal.calibrated_column(col, 95)] = band[col] + half
        truth[col] = 8.0 * bump
    rows = {r["axis"]: r for r in ub.coverage_rows("c", band, truth, 0.1, "right", "ext")}
    for axis, r in rows.items():
        knee = axis.startswith("knee")
        assert r["peak_sign_right"] == float(knee) and r["peak_sign_resolved"] == float(knee)
    note = ub.coverage_note(list(rows.values()), 0.8)
    assert (
        "resolves the peak's sign (every path inside it peaks to the estimate's side) on 3 "
        "case-axis pairs, 3 of them" in note
    )
    assert "it does not on 3, 0 of them" in note


def _design_curves(offsets: dict, draws: int = 10, seed: int = 0) -> pd.DataFrame:
    grid = np.round(np.arange(0.0, 0.1001, 0.005), 6)
    rng = np.random.default_rng(seed)
    rows = [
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
        for design, offset in offsets.items()
        for k in range(draws)
    ]
    return pd.concat(rows, ignore_index=True)


def test_leave_one_design_out_coverage_measures_the_band_of_the_other_designs():
    curves = _design_curves({"A": 0.0, "B": 0.0, "C": 0.0, "D": 5.0})
    table = cal.leave_one_design_out_coverage(curves, (0.0, 0.1), 0.02, 0.8).set_index("design")
    # A, B and C err alike: a 5-95 % band of the others holds about 90 % of their errors
    # (the others' band includes D's offset errors, so a little more).
    assert (table.loc[["A", "B", "C"], "mean_coverage"] > 0.8).all()
    # D errs 5 % BW x h off the others: their band cannot hold its errors.
    assert table.loc["D", "mean_coverage"] < 0.2
    assert table.loc["D", "draws_at_target_fraction"] == 0.0
    assert (table["draws"] == 10).all() and (table["training_draws"] == 30).all()


def test_the_widening_a_band_needs_is_where_the_errors_reach_the_target():
    # A band -1, 0, +1 about a zero median; one curve errs by 0.5, 1.5, -2 and 3: spread by
    # 1.5 it holds two of four errors, by 2 three, by 3 all; a second curve inside the band
    # counts as much as the first whatever its length.
    lo, med, hi = np.full(4, -1.0), np.zeros(4), np.ones(4)
    errors = np.array([[0.5, 1.5, -2.0, 3.0]])
    assert cal.needed_widening(errors, lo, med, hi, 0.5) == pytest.approx(1.5)
    assert cal.needed_widening(errors, lo, med, hi, 0.75) == pytest.approx(2.0)
    assert cal.needed_widening(errors, lo, med, hi, 1.0) == pytest.approx(3.0)
    two = np.array([[0.5, 1.5, -2.0, 3.0], [0.1, np.nan, np.nan, np.nan]])
    # Mean coverage: the second curve is covered at any widening, so 0.75 needs the first
    # curve at one half: 1.5.
    assert cal.needed_widening(two, lo, med, hi, 0.75) == pytest.approx(1.5)
    # An asymmetric band spreads each side by the same factor.
    assert cal.needed_widening(np.array([[-4.0]]), np.array([-2.0]), med[:1], np.array([9.0]),
                               1.0) == pytest.approx(2.0)  # fmt: skip
    assert cal.needed_widening(np.array([[1e6]]), lo[:1], med[:1], hi[:1], 1.0) == cal.MAX_WIDENING


def test_the_transfer_widening_is_what_a_held_out_design_needed():
    # Three designs err alike: a band of two holds the third, no widening. A fourth errs by
    # 2 % BW x h more: held out, it needs the band of the three widened.
    alike = _design_curves({"A": 0.0, "B": 0.0, "C": 0.0})
    factor, per_design = cal.transfer_widening(alike, (0.0, 0.1), 0.02, 0.85)
    assert sorted(per_design) == ["A", "B", "C"]
    assert factor == pytest.approx(max(1.0, *per_design.values()))
    assert factor < 1.3
    odd = _design_curves({"A": 0.0, "B": 0.0, "C": 0.0, "D": 2.0})
    factor, per_design = cal.transfer_widening(odd, (0.0, 0.1), 0.02, 0.85)
    assert factor == per_design["D"] > 1.5
    # Widened by that factor, D's errors lie inside the band of the others at 85 %.
    table = cal.leave_one_design_out_coverage(odd, (0.0, 0.1), 0.02, 0.85, widening=factor)
    d = table.set_index("design").loc["D"]
    assert d["mean_coverage"] >= 0.85 > d["unwidened_coverage"]
    assert d["widening"] == factor
    # One design alone: nothing to transfer between.
    assert cal.transfer_widening(alike[alike["design"] == "A"], (0.0, 0.1), 0.02, 0.85) == (
        1.0,
        {},
    )


def test_the_check_chooses_the_widening_without_the_design_it_scores():
    # With "transfer", each design's band is widened by the factor chosen on the other
    # designs alone: D, unlike the three others, gets their small factor and stays uncovered
    # (a design unlike every other is not covered, and the check says so); A, B and C get
    # the factor that D needed among the others, and more coverage than unwidened.
    odd = _design_curves({"A": 0.0, "B": 0.0, "C": 0.0, "D": 2.0})
    table = cal.leave_one_design_out_coverage(
        odd, (0.0, 0.1), 0.02, 0.85, widening="transfer"
    ).set_index("design")
    for design in "ABCD":
        others = odd[odd["design"] != design]
        expected, _ = cal.transfer_widening(others, (0.0, 0.1), 0.02, 0.85)
        assert table.loc[design, "widening"] == pytest.approx(expected)
    assert table.loc["D", "widening"] < 1.3 and table.loc["D", "mean_coverage"] < 0.85
    abc = table.loc[["A", "B", "C"]]
    assert (abc["widening"] > 1.5).all()
    assert (abc["mean_coverage"] >= abc["unwidened_coverage"]).all()
    assert (abc["mean_coverage"] > 0.95).all()


def test_a_widened_band_spreads_the_percentiles_about_their_median():
    residuals = _design_curves({"A": 0.0, "B": 1.0})
    t = np.array([0.02, 0.05])
    values = np.array([5.0, -5.0])
    plain = cal.calibrated_percentiles(t, values, residuals, "knee_valgus", 100.0, (5, 50, 95))
    wide = cal.calibrated_percentiles(
        t, values, residuals, "knee_valgus", 100.0, (5, 50, 95), 0.0, 2.0
    )
    assert_allclose(wide[1], plain[1])
    assert_allclose(wide[[0, 2]] - wide[1], 2.0 * (plain[[0, 2]] - plain[1]))
    band = pd.DataFrame({"time_from_ic_s": t})
    for coord in leg_coordinates("right"):
        band[f"{coord}_ext_Nm"] = values
    settings = cal.BandCalibration(pool_s=0.0, widening="transfer", window_s=(0.0, 0.1))
    out, info = cal.add_calibrated_bands(band, residuals, "right", "ext", 100.0, (5, 95), settings)
    expected, _ = cal.transfer_widening(residuals, (0.0, 0.1), 0.0, 0.85)
    assert info["calibration_widening"] == {"knee_valgus": round(expected, 4)}
    assert info["calibration_widening_rule"] == "transfer"
    assert cal.BandCalibration.from_config(
        {"calibration_pool_s": 0.025, "calibration_widening": 1.5, "coverage_target": 0.9}
    ) == cal.BandCalibration(0.025, 1.5, (0.0, 0.15), 0.9)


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
