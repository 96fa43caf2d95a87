"""Keypoint files made from a truth: what a 3-D pose estimator would give for the truth motion.

The keypoints of a set (:mod:`aclmoments.formats.keypoints`) are placed on the truth body's
segments by the set's definitions on the truth's own geometry (truth.parquet's metadata) and
moved by forward kinematics of the truth model (``truth_model.xml``, MuJoCo), sampled at
``k / rate_hz``. Video-like error is optional: per keypoint and axis a first-order Gauss-Markov
drift (``drift_m``, correlation time ``drift_time_s``; errors of learned pose estimators persist
over frames) plus white frame noise (``frame_noise_m``), seeded.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..formats.keypoints import KeypointError, KeypointSet


def truth_keypoint_positions(
    truth_dir: str | Path, kset: KeypointSet, rate_hz: float
) -> tuple[np.ndarray, np.ndarray]:
    """Exact keypoint positions (F, K, 3), m, world frame, of the truth in ``truth_dir``
    (truth.parquet, truth_model.xml) at the frame times ``k / rate_hz`` (F,), returned first.
    Keypoints the set derives from others (means, regression hip centres) are not placed:
    a set whose derived keypoints come from file keypoints it does not place raises."""
    from ..estimation.keypoint_import import keypoint_locals
    from ..formats import io
    from ..physics import bodymodel, engines

    truth_dir = Path(truth_dir)
    truth, meta = io.read_table(truth_dir / "truth.parquet")
    geometry = bodymodel.geometry_from_json(meta["geometry"])
    mj, _, cmap = engines.load_model(truth_dir / str(meta.get("model_file", "truth_model.xml")))
    t = truth["time_s"].to_numpy(float)
    times = np.arange(int(np.floor(t[-1] * rate_hz + 1e-9)) + 1) / rate_hz
    from scipy.interpolate import make_interp_spline

    cols = [f"{c}_{cv.coordinate_unit(c)}" for c in cv.COORDINATES]
    q = make_interp_spline(t, truth[cols].to_numpy(float), k=5)(times)
    placed = [kp for kp in kset.keypoints.values() if not kp.mean and not kp.hip_regression]
    needed = {n for kp in kset.keypoints.values() for n in kp.sources()}
    lacking = sorted(needed - {kp.name for kp in placed})
    if lacking:
        raise KeypointError(
            f"keypoint set {kset.name}: the truth cannot give the file keypoints {lacking[:5]} "
            "(they are sources of derived keypoints only)"
        )
    sub = KeypointSet(kset.name, kset.description, {kp.name: kp for kp in placed})
    segments, places = keypoint_locals(geometry, sub)
    _, bodies = engines.site_and_body_trajectories(mj, cmap, q, bodies=tuple(set(segments)))
    pos = np.stack(
        [
            bodies[s][0] + np.einsum("fij,j->fi", bodies[s][1], p)
            for s, p in zip(segments, places, strict=True)
        ],
        axis=1,
    )
    return times, pos


def truth_keypoint_table(
    truth_dir: str | Path,
    kset: KeypointSet,
    rate_hz: float,
    *,
    drift_m: float = 0.0,
    drift_time_s: float = 0.25,
    frame_noise_m: float = 0.0,
    seed: int = 0,
) -> pd.DataFrame:
    """The keypoint CSV's table (``time_s``, ``<name>_x/_y/_z`` in metres, z up,
    ``<name>_conf``) of the truth in ``truth_dir`` (see the module docstring)."""
    from .degrade import gauss_markov

    times, pos = truth_keypoint_positions(truth_dir, kset, rate_hz)
    placed = [kp.name for kp in kset.keypoints.values() if not kp.mean and not kp.hip_regression]
    rng = np.random.default_rng([int(seed), 3141])
    n = pos.shape[1] * 3
    error = drift_m * gauss_markov(times, 1.0, drift_time_s, rng, n) if drift_m else 0.0
    error = error + frame_noise_m * rng.standard_normal((len(times), n))
    pos = pos + np.reshape(error, pos.shape)
    out = {"time_s": times}
    for k, name in enumerate(placed):
        for a, axis in enumerate("xyz"):
            out[f"{name}_{axis}"] = pos[:, k, a]
        out[f"{name}_conf"] = np.ones(len(times))
    return pd.DataFrame(out)
