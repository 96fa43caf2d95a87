"""From a truth to the inputs a capture of a given quality would give.

A pose file made from a truth differs from it as a real capture does:

* **Skeleton.** The file's segment lengths and hip centres are the truth body's, each off by a
  length drawn uniformly in ``+- skeleton_error_m`` (joint centres located from markers or
  matched by eye are off by one to a few centimetres).
* **Pose error, temporally correlated.** Every coordinate (root translations and all angles)
  gets a slow drift plus frame noise: the drift is a first-order Gauss-Markov process (an
  Ornstein-Uhlenbeck process sampled exactly at the frame times) of standard deviation
  ``drift_deg`` (``drift_m`` for translations) and correlation time ``drift_time_s``; the frame
  noise is white, ``frame_noise_deg`` (``frame_noise_m``). Errors of model-based image
  matching persist over many frames, because the operator matches a pose and then adjusts it
  (Krosshaug and Bahr 2005, J Biomech 38:919, report errors of several degrees in the main
  joint angles against marker-based capture, larger outside the sagittal plane); marker-based
  capture errors are dominated by soft-tissue artefact, which is slow and correlated with
  the motion (Leardini et al. 2005, Gait Posture 21:212), with millimetre frame noise.
* **Frame timing.** Frame k is written at ``k / rate_hz`` but sampled at that time plus a
  Gaussian jitter of ``jitter_s`` (limited to three standard deviations and to the record):
  broadcast video has dropped or repeated fields and uneven shutter timing.

Each draw is seeded; the amplitudes per quality are in ``config/config.yaml`` (``groundtruth``)
and the README's ground-truth section.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import conventions as cv
from ..physics.bodymodel import BodyGeometry
from .body import draw_geometry_errors, perturbed_geometry


@dataclass(frozen=True)
class Quality:
    """How a truth becomes a pose file (see the module docstring; angles deg, lengths m)."""

    name: str
    rate_hz: float
    drift_deg: float = 0.0
    drift_m: float = 0.0
    drift_time_s: float = 0.2
    frame_noise_deg: float = 0.0
    frame_noise_m: float = 0.0
    jitter_s: float = 0.0
    skeleton_error_m: float = 0.0

    def describe(self) -> str:
        return (
            f"{self.rate_hz:g} Hz, drift {self.drift_deg:g} deg / {self.drift_m * 1000:g} mm "
            f"(correlation time {self.drift_time_s * 1000:g} ms), frame noise "
            f"{self.frame_noise_deg:g} deg / {self.frame_noise_m * 1000:g} mm, jitter "
            f"{self.jitter_s * 1000:g} ms, skeleton error up to {self.skeleton_error_m * 100:g} cm"
        )


def frame_times(end_s: float, quality: Quality, rng: np.random.Generator):
    """Nominal frame times ``k / rate`` (N,) within [0, end_s] and the jittered times (N,) at
    which the truth is sampled for them."""
    n = int(math.floor(end_s * quality.rate_hz + 1e-9)) + 1
    nominal = np.arange(n) / quality.rate_hz
    jitter = np.clip(rng.standard_normal(n), -3.0, 3.0) * quality.jitter_s
    return nominal, np.clip(nominal + jitter, 0.0, end_s)


def gauss_markov(times_s: np.ndarray, sd: float, tau_s: float, rng, n: int) -> np.ndarray:
    """``n`` independent first-order Gauss-Markov processes (len(times), n) of stationary
    standard deviation ``sd`` and correlation time ``tau_s``, sampled exactly at ``times_s``."""
    out = np.zeros((len(times_s), n))
    if sd == 0.0:
        return out
    out[0] = sd * rng.standard_normal(n)
    for k in range(1, len(times_s)):
        rho = math.exp(-(times_s[k] - times_s[k - 1]) / tau_s)
        out[k] = rho * out[k - 1] + sd * math.sqrt(1.0 - rho**2) * rng.standard_normal(n)
    return out


def degrade(
    time_s: np.ndarray, q: np.ndarray, geometry: BodyGeometry, quality: Quality, seed: int
) -> tuple[float, np.ndarray, BodyGeometry, dict]:
    """The coordinates (N, n) and skeleton a pose file of ``quality`` would hold, from the
    exact coordinates ``q`` (M, n) at ``time_s`` (M,). Returns the frame time step, the noisy
    coordinates, the file's geometry and the draw's record (frame times, skeleton errors)."""
    from scipy.interpolate import make_interp_spline  # here: the uncertainty draws import
    # this module for gauss_markov alone, and SciPy's interpolate costs them a second

    rng = np.random.default_rng([int(seed), 2718])
    nominal, sample = frame_times(float(time_s[-1]), quality, rng)
    exact = make_interp_spline(time_s, q, k=5)(sample)
    angles = np.array([c not in cv.ROOT_TRANSLATIONS for c in cv.COORDINATES])
    n = len(cv.COORDINATES)
    drift = gauss_markov(nominal, 1.0, quality.drift_time_s, rng, n)
    noise = rng.standard_normal((len(nominal), n))
    drift_scale = np.where(angles, np.deg2rad(quality.drift_deg), quality.drift_m)
    noise_scale = np.where(angles, np.deg2rad(quality.frame_noise_deg), quality.frame_noise_m)
    noisy = exact + drift * drift_scale + noise * noise_scale
    lengths, hips = draw_geometry_errors(rng, quality.skeleton_error_m)
    file_geometry = perturbed_geometry(geometry, lengths, hips)
    record = {
        "frame_nominal_times_s": nominal.tolist(),
        "frame_sample_times_s": sample.tolist(),
        "skeleton_length_error_m": lengths,
        "skeleton_hip_shift_m": hips,
    }
    return 1.0 / quality.rate_hz, noisy, file_geometry, record
