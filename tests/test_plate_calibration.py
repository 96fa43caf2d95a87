"""The calibrated bands scored on a force plate (aclmoments.studies.plate_calibration): known
answers on a synthetic estimate, error curves and plate."""

import numpy as np
import pandas as pd
import pytest

from aclmoments.studies import calibration as cal
from aclmoments.studies import plate_calibration as pc
from aclmoments.studies.comparison import leg_coordinates

SIDE = "left"
BWH = 700.0 * 1.7  # body weight x height, N m


def _tables(offset_pct_BWh: float):
    """An estimate of every knee and ankle axis (a 50 ms-wide bump) and a plate whose moments
    differ from it by ``offset_pct_BWh`` % BW x height, 1 kHz, IC and plate stance at 0.1 s."""
    t = np.arange(0.0, 0.4, 0.001)
    bump = 40.0 * np.exp(-(((t - 0.15) / 0.05) ** 2))
    cols = {f"{c}_ext_Nm": bump for c in leg_coordinates(SIDE)}
    estimate = pd.DataFrame({"time_s": t, **cols})
    plate = estimate.copy()
    for c in cols:
        plate[c] = estimate[c] - offset_pct_BWh / 100.0 * BWH
    return estimate, plate


def _residuals(spread_pct_BWh: float) -> pd.DataFrame:
    """Error curves of two designs, four draws each, constant in time: -s, -s/3, s/3, s."""
    rows = []
    for axis in (c.removeprefix(f"{SIDE}_") for c in leg_coordinates(SIDE)):
        for design in ("a", "b"):
            for k, level in enumerate((-1.0, -1 / 3, 1 / 3, 1.0)):
                for tt in np.arange(-0.1, 0.35, 0.005):
                    rows.append({"quality": "lab", "design": design, "axis": axis,
                                 "draw_id": f"{design}{k}", "time_from_ic_s": tt,
                                 "residual_pct_BWh": level * spread_pct_BWh})  # fmt: skip
    return pd.DataFrame(rows)


@pytest.mark.parametrize(("offset", "coverage"), [(0.0, 1.0), (5.0, 0.0)])
def test_the_band_holds_a_plate_within_the_errors_and_not_one_beyond_them(offset, coverage):
    # Error curves within +-2 % BW x h: a plate equal to the estimate lies inside the band at
    # every sample of 0-150 ms after its stance start, one 5 % BW x h away at none; the
    # estimate's error is the offset, its bias the same (estimate minus plate).
    estimate, plate = _tables(offset)
    rows = pc.plate_coverage_rows(
        {"case_id": "c", "injured_side": SIDE}, estimate, plate, tag="ext", ic_time_s=0.1,
        stance_start_s=0.1, bw_height_Nm=BWH, residuals=_residuals(2.0), quality="lab",
        settings=cal.BandCalibration(widening=1.0),
    )  # fmt: skip
    assert len(rows) == 6
    for row in rows:
        assert row["samples"] == 151
        assert row["coverage"] == pytest.approx(coverage)
        assert row["estimate_rms_error_pct_BWh"] == pytest.approx(offset, abs=1e-9)
        assert row["estimate_mean_bias_pct_BWh"] == pytest.approx(offset, abs=1e-9)
        assert row["band_width_pct_BWh"] == pytest.approx(2 * 0.9 * 2.0, rel=0.15)
        assert row["calibration_draws"] == 8


def test_an_estimate_off_the_plates_grid_is_refused():
    estimate, plate = _tables(0.0)
    with pytest.raises(ValueError, match="not on the same grid"):
        pc.plate_coverage_rows(
            {"case_id": "c", "injured_side": SIDE}, estimate, plate.iloc[:-1], tag="ext",
            ic_time_s=0.1, stance_start_s=0.1, bw_height_Nm=BWH, residuals=_residuals(2.0),
            quality="lab", settings=cal.BandCalibration(widening=1.0),
        )  # fmt: skip
