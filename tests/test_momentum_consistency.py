"""The published stages agree with Newton's second law: com.parquet holds the COM path that
grf.parquet's force drives (``load_com_*``), so that over each contact the impulse of
``F_z - M g`` equals ``M`` times the change of that path's vertical velocity; the pose's own
COM is kept beside it and its disagreement with the force reported
(``pose_difference_BW``)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from aclmoments.conventions import G_M_S2, GRAVITY_M_S2
from aclmoments.estimation.grf import (
    LOAD_COM_COLUMNS,
    load_com_path,
    load_com_table,
    momentum_consistency,
    start_state_fit,
)

MASS = 70.0
BW = MASS * G_M_S2
DT = 0.002


def test_free_fall_and_a_constant_push_are_the_parabolas_of_the_textbook():
    t = np.arange(0.0, 0.5, DT) + 3.0  # the path is relative to the first sample
    p0, v0 = np.array([0.1, -0.2, 1.0]), np.array([1.5, 0.0, 2.0])
    pos, vel, acc = load_com_path(t, np.zeros((len(t), 3)), MASS, p0, v0)
    tt = (t - t[0])[:, None]
    np.testing.assert_allclose(acc, np.broadcast_to(GRAVITY_M_S2, acc.shape), atol=1e-12)
    np.testing.assert_allclose(vel, v0 + GRAVITY_M_S2 * tt, atol=1e-12)
    np.testing.assert_allclose(pos, p0 + v0 * tt + 0.5 * GRAVITY_M_S2 * tt**2, atol=1e-12)
    # A constant force of two body weights up: the COM accelerates up at g.
    push = np.tile([0.0, 0.0, 2.0 * BW], (len(t), 1))
    pos, vel, _ = load_com_path(t, push, MASS, p0, v0)
    np.testing.assert_allclose(vel[:, 2], v0[2] + G_M_S2 * tt[:, 0], atol=1e-12)
    np.testing.assert_allclose(pos[:, 2], p0[2] + v0[2] * tt[:, 0] + 0.5 * G_M_S2 * tt[:, 0] ** 2)


def _landing_force(t: np.ndarray) -> np.ndarray:
    """A landing at 0.1 s: a 40 ms impact of 3 BW on a stance force of 1.2 BW, 0.25 s long,
    with a forward braking force."""
    s = t - 0.1
    on = (s >= 0) & (s <= 0.25)
    fz = (
        on
        * BW
        * (
            1.2 * np.sin(np.pi * np.clip(s, 0, 0.25) / 0.25)
            + 1.8 * np.exp(-(((s - 0.02) / 0.008) ** 2))
        )
    )
    fx = -0.3 * fz
    return np.column_stack([fx, np.zeros_like(fz), fz])


def test_the_start_state_nearest_a_com_track_is_the_one_that_made_it():
    t = np.arange(0.0, 0.6, DT)
    force = _landing_force(t)
    p0, v0 = np.array([0.0, 0.1, 1.1]), np.array([2.0, 0.05, -1.5])
    pos, _, _ = load_com_path(t, force, MASS, p0, v0)
    noisy = pos + np.random.default_rng(3).normal(0.0, 0.002, pos.shape)
    p_fit, v_fit = start_state_fit(t, force, MASS, noisy)
    # Two constants per axis from 300 samples of 2 mm noise: well under a millimetre and
    # 1 cm/s.
    np.testing.assert_allclose(p_fit, p0, atol=1e-3)
    np.testing.assert_allclose(v_fit, v0, atol=0.01)


def test_the_published_path_balances_the_impulse_and_the_pose_gap_is_reported():
    t = np.arange(0.0, 0.6, DT)
    force = _landing_force(t)
    p0, v0 = np.array([0.0, 0.1, 1.1]), np.array([2.0, 0.05, -1.5])
    pos, vel, _ = load_com_path(t, force, MASS, p0, v0)
    flight = force[:, 2] <= 0
    grf = pd.DataFrame({f"grf_{a}_N": force[:, k] for k, a in enumerate("xyz")})
    grf["flight"] = flight
    # A pose COM whose vertical velocity reads 0.2 m/s too slow late in the contact: its
    # momentum change falls short of the force's impulse by M 0.2 / span.
    late = np.where(t > 0.2, 0.2, 0.0)
    com = pd.DataFrame({f"com_{a}_m": pos[:, k] for k, a in enumerate("xyz")})
    com["com_z_m_s"] = vel[:, 2] - late
    table, rows = load_com_table(t, grf, MASS, com, (p0, v0))
    assert list(table.columns) == LOAD_COM_COLUMNS
    np.testing.assert_allclose(table[["load_com_x_m", "load_com_y_m", "load_com_z_m"]], pos)
    (row,) = rows
    assert abs(row["difference_BW"]) < 1e-12
    span = row["end_s"] - row["start_s"]
    assert row["pose_difference_BW"] == pytest.approx(MASS * 0.2 / span / BW, rel=1e-9)
    # The same check from the published columns alone.
    (again,) = momentum_consistency(
        t, force[:, 2], table["load_com_z_m_s"].to_numpy(), MASS, ~flight
    )
    assert abs(again["difference_BW"]) < 1e-12


def _metadata(path) -> dict:
    meta = pq.read_schema(path).metadata
    return json.loads(meta[b"aclmoments"])


@pytest.mark.workflow
def test_published_grf_and_com_agree_over_every_contact(built):
    """The issue's check, from the published files of every case of the smoke build: over
    each loaded interval of grf.parquet the impulse of F_z - M g equals M times the change of
    com.parquet's load_com_z_m_s within 0.02 BW (mean force); in fact to round-off."""
    cases = sorted(p.parent for p in (built / "results").glob("*/grf.parquet"))
    assert cases
    for case in cases:
        grf = pd.read_parquet(case / "grf.parquet")
        com = pd.read_parquet(case / "com.parquet")
        mass = _metadata(case / "grf.parquet")["body_mass_kg"]
        t = grf["time_s"].to_numpy()
        np.testing.assert_allclose(com["time_s"].to_numpy(), t)
        rows = momentum_consistency(
            t, grf["grf_z_N"].to_numpy(), com["load_com_z_m_s"].to_numpy(), mass,
            ~grf["flight"].to_numpy(bool),
        )  # fmt: skip
        assert rows, case.name
        worst = max(abs(r["difference_BW"]) for r in rows)
        assert worst < 1e-6, (case.name, rows)
        # And the path is the pose's COM within centimetres: the same motion.
        gap = np.abs(com[["load_com_z_m"]].to_numpy() - com[["com_z_m"]].to_numpy())
        assert float(np.max(gap)) < 0.1, case.name


def test_the_splits_cop_prior_places_each_foots_cop_where_the_momentum_does_not_decide():
    """Two level feet under a centred COM, no angular-momentum rows (a noisy pose): without a
    COP prior each foot's COP is its sole points' centroid; with the prior (the heel-to-toe
    progression, here a point 4 cm behind the centroid, SD 5 mm) each COP comes within a
    few millimetres of it, inside the sole, with the vertical force still shared half and
    half and the total carried."""
    from test_grf_priors import _feet

    from aclmoments.estimation.contact_points import split_over_sole_points

    n = 2
    sole = _feet(n, (0.0, 0.12), (0.0, -0.12))
    total = np.tile([0.0, 0.0, BW], (n, 1))
    com = np.tile([0.06, 0.0, 1.0], (n, 1))
    contact = {s: np.ones(n, bool) for s in ("left", "right")}
    floor = {s: np.zeros(n) for s in ("left", "right")}
    args = (total, None, com, sole, contact, floor, BW, 1.0, 0.01, None)
    centroid = {s: np.mean([sole[s][p][0] for p in sole[s]], axis=0) for s in sole}  # (3,)
    plain = split_over_sole_points(*args)
    prior = {s: np.tile(centroid[s] - [0.04, 0.0, 0.0], (n, 1)) for s in sole}
    placed = split_over_sole_points(*args, cop_prior_m=prior, cop_prior_sd_m=0.005)
    for s in ("left", "right"):
        np.testing.assert_allclose(
            plain["cop"][s][:, :2], np.tile(centroid[s][:2], (n, 1)), atol=2e-3
        )
        np.testing.assert_allclose(placed["cop"][s][:, :2], prior[s][:, :2], atol=5e-3)
        np.testing.assert_allclose(placed["force"][s][:, 2], 0.5 * BW, rtol=1e-2)
    np.testing.assert_allclose(placed["residual_force_N"], 0.0, atol=0.1)
