"""Uncertainty bands of the knee and ankle moments: perturbed re-runs of the load and
inverse-dynamics chain of one case.

A real injury video has no truth, so each moment gets an interval from Monte-Carlo draws of
its known error sources. Every draw runs the chain of the ``kinematics`` and ``dynamics``
rules with the stage functions of :mod:`aclmoments.pipeline` (smoothing and quintic
differentiation; the body model of :func:`aclmoments.pipeline.body.body_model`; the COM pass
of :func:`aclmoments.pipeline.body.com_and_sole`; the loads of
:func:`aclmoments.pipeline.loads.estimate_loads`; the inverse dynamics and published moments of
:func:`aclmoments.pipeline.dynamics.joint_moments`) on perturbed inputs. A draw with every
perturbation off reproduces the deterministic chain (tests/test_uncertainty.py).

Error sources and their distributions (one independent draw of each per Monte-Carlo draw):

``pose``
    The pose track gets the pose error of the case's input ``quality`` (``lab``,
    ``markerless``, ``video``), with the noise model and amplitudes with which the synthetic
    truth cases are degraded (:mod:`aclmoments.groundtruth.degrade`; amplitudes in
    ``groundtruth.qualities`` of config.yaml): a first-order Gauss-Markov drift of standard
    deviation ``drift_deg`` / ``drift_m`` and correlation time ``drift_time_s`` plus white
    frame noise ``frame_noise_deg`` / ``frame_noise_m``, on every coordinate (angles and root
    translations), sampled at the pose file's frame times. Sources of the amplitudes: Krosshaug
    and Bahr (2005, J Biomech 38:919) for model-based image matching of video (errors of several
    degrees, persistent over frames), Leardini et al. (2005, Gait Posture 21:212) for
    marker-based capture; markerless (OpenCap-like): Uhlrich et al. (2023, PLoS Comput Biol
    19:e1011462), mean absolute joint-angle errors of about 4 deg against marker-based capture.
    The draw is centred on the observed track, so the spread of the draws is the spread a
    capture of that quality has about the true motion. A coordinate the track holds constant
    (not measured: e.g. the knee valgus and rotation of an OpenSim model's one-degree-of-
    freedom knee) gets no error.
``body``
    The body model: the total body mass off the sheet's by a normal factor of standard
    deviation ``body_mass_sd_percent`` (limited to 3 SD; a player's match-day mass is known
    to a few kilograms from squad lists); segment masses each scaled by a factor uniform in
    ``1 +- mass_mismatch_percent / 100`` and renormalised to the body mass, inertias scaled
    alike (de Leva's 1996 tables against an individual: errors of 10-20 % per segment,
    as in :mod:`aclmoments.groundtruth.body`); segment lengths and hip centres off by lengths
    uniform in ``+- skeleton_error_m`` of the quality when the lengths come from the pose
    file's skeleton, else ``+- length_mismatch_m`` (de Leva's proportions of the height).
``ic``
    Initial contact: the sheet's (or the detected) IC moved by a whole number of pose frames,
    uniform in ``-ic_frames .. +ic_frames`` (IC is read from video to one frame).
``cop``
    The injured foot's centre of pressure moved by a constant shift, uniform in
    ``+- cop_shift_m`` along the heading frame's anterior and medial axes independently (the
    COP is assumed, not measured; 2 cm is a quarter of a forefoot's width).
``cutoff``
    The Butterworth cutoff of the kinematics (and of the loads, which share the bandwidth)
    scaled by a factor uniform in ``cutoff_factor`` (default 0.75-1.25: the spread of the
    cutoffs of Winter's residual analysis on the shipped cases; no effect for other filters).

The body mass enters the N m/kg columns of a draw with the draw's own mass (the per-kilogram
moment of the player with that mass). A case with a measured force keeps its measured loads in
every draw (no GRF estimate, so ``ic`` has no effect; the loads keep the deterministic
filter).

Seeds: draw ``k`` of a case uses ``numpy.random.default_rng([seed, crc32(case_id), stream, k])``
(``stream`` 0 for the draws, 1 + source index for the one-source batches of the variance
shares), so the result is deterministic and independent of how draws are batched.

Variance shares: for each source a batch of draws perturbs that source alone; the share of a
source in the spread of a peak is its variance over the sum of the sources' variances (the
shares sum to one; ``additivity`` = that sum over the variance of the all-source draws, near
one when the sources act independently and additively).

This module runs the draws (:func:`run_batch`, one job's batch); the bands, peaks, intervals
and coverage made of them are in :mod:`aclmoments.studies.uncertainty_bands`.
"""

from __future__ import annotations

import logging
import math
import time
import zlib
from dataclasses import dataclass, field, fields, replace

import numpy as np
import pandas as pd

from .. import conventions as cv
from ..estimation.grf import GrfSettings
from ..estimation.kinematics import SmoothingSettings
from ..estimation.kinematics import batch_kinematics as kinematics_of_tracks
from ..formats.pose import coordinate_columns
from ..groundtruth.body import LENGTH_SEGMENTS, perturbed_geometry
from ..groundtruth.degrade import gauss_markov
from ..outputs.tables import kinematics_summary_row
from ..physics import bodymodel
from ..physics.loads import FootLoads
from ..pipeline.body import Body, body_model, com_and_sole
from ..pipeline.body import raw_com as raw_com_of
from ..pipeline.dynamics import joint_moments
from ..pipeline.loads import estimate_loads
from ..pipeline.settings import MODEL_TOLERANCE, BodySettings
from ..pipeline.tables import StageTable
from .band_keys import (  # noqa: F401 (the names of the bands, importable from here too)
    PEAK_WINDOWS,
    PERCENTILES,
    SOURCES,
    TABLE1_KEYS,
    percentile_column,
)
from .comparison import window_mask

#: GRF components of the injured foot (heading frame) that get bands.
GRF_COLUMNS = ("grf_vertical_N", "grf_ap_N", "grf_ml_N")
JOINTS = tuple(f"{s}_{j}" for s in cv.SIDES for j in ("knee", "ankle"))

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class UncertaintySettings:
    """The ``uncertainty`` section of config.yaml (see config/README.md) and the amplitudes
    of the case's quality (``groundtruth.qualities``) and of the body mismatch
    (``groundtruth.mass_mismatch_percent``, ``length_mismatch_m``). The values are the
    config's (the schema's defaults); a key a batch is not given (``draws``,
    ``batch_size``, and ``share_draws`` outside the variance-share batch) is None."""

    draws: int | None
    batch_size: int | None
    share_draws: int | None
    body_variants: int
    seed: int
    body_mass_sd_percent: float
    ic_frames: int
    cop_shift_m: float
    cutoff_factor: tuple[float, float]
    window_s: tuple[float, float]
    mass_mismatch_percent: float
    length_mismatch_m: float
    quality: dict = field(default_factory=dict)

    @classmethod
    def from_config(cls, section: dict, quality: dict, body: dict) -> UncertaintySettings:
        names = {f.name for f in fields(cls)} - {"quality", *body}
        keys = {k: section.get(k) for k in names}
        for k in ("cutoff_factor", "window_s"):
            keys[k] = tuple(float(x) for x in keys[k])
        return cls(**keys, **body, quality=dict(quality))


def default_quality(rate_hz: float) -> str:
    """The input quality of a case whose sheet leaves ``quality`` empty: ``lab`` at 100 Hz or
    more (motion capture), else ``video`` (broadcast video is 25-60 Hz)."""
    return "lab" if rate_hz >= 100.0 else "video"


def draw_seed(seed: int, case_id: str, stream: int, k: int) -> list[int]:
    return [int(seed), zlib.crc32(case_id.encode()), int(stream), int(k)]


# --------------------------------------------------------------------------------------------
# One draw's perturbation
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Perturbation:
    """The inputs of one draw that differ from the deterministic chain."""

    index: int
    pose_error: np.ndarray | None  # (frames, coordinates), added to pose.parquet
    mass_factor: float
    segment_mass_factors: np.ndarray | None  # (16,) in anthropometry row order
    length_change_m: dict | None
    hip_shift_m: dict | None
    ic_shift_frames: int
    cop_shift_m: tuple[float, float]  # (anterior, medial)
    cutoff_factor: float
    body_variant: int | None = None  # draws of one variant share one body model

    @property
    def body_changed(self) -> bool:
        return self.body_variant is not None


def nominal_perturbation(index: int = -1) -> Perturbation:
    """No perturbation: the deterministic chain."""
    return Perturbation(index, None, 1.0, None, None, None, 0, (0.0, 0.0), 1.0, None)


def draw_perturbation(
    settings: UncertaintySettings,
    pose_time_s: np.ndarray,
    n_segments: int,
    from_skeleton: bool,
    rng_seed: list[int],
    index: int,
    sources: tuple[str, ...] = SOURCES,
) -> Perturbation:
    """One draw of the sources in ``sources`` (the others stay nominal). Every source is
    drawn from the generator whether active or not, so a draw's values of one source are the
    same in the all-source and the one-source batches of the same index."""
    rng = np.random.default_rng(rng_seed)
    qual = settings.quality
    n = len(cv.COORDINATES)
    angles = np.array([c not in cv.ROOT_TRANSLATIONS for c in cv.COORDINATES])
    tau = float(qual.get("drift_time_s", 0.2))
    drift = gauss_markov(np.asarray(pose_time_s, float), 1.0, tau, rng, n)
    noise = rng.standard_normal((len(pose_time_s), n))
    drift_scale = np.where(angles, np.deg2rad(qual.get("drift_deg", 0.0)), qual.get("drift_m", 0.0))
    noise_scale = np.where(
        angles, np.deg2rad(qual.get("frame_noise_deg", 0.0)), qual.get("frame_noise_m", 0.0)
    )
    pose_error = drift * drift_scale + noise * noise_scale
    # The body: one of body_variants models (its own generator), shared by the draws
    # index, index + body_variants, ...: a model costs more than the rest of a draw.
    variant = index % max(1, settings.body_variants)
    body_rng = np.random.default_rng([*rng_seed[:2], 1000, variant])
    mass_factor = 1.0 + settings.body_mass_sd_percent / 100.0 * float(
        np.clip(body_rng.standard_normal(), -3.0, 3.0)
    )
    pct = settings.mass_mismatch_percent / 100.0
    seg = 1.0 + body_rng.uniform(-pct, pct, n_segments)
    amp = float(qual.get("skeleton_error_m", 0.0)) if from_skeleton else settings.length_mismatch_m
    lengths = {s: float(body_rng.uniform(-amp, amp)) for s in LENGTH_SEGMENTS}
    hips = {s: float(body_rng.uniform(-amp, amp)) for s in cv.SIDES}
    ic = int(rng.integers(-settings.ic_frames, settings.ic_frames + 1))
    cop = tuple(float(x) for x in rng.uniform(-settings.cop_shift_m, settings.cop_shift_m, 2))
    lo, hi = settings.cutoff_factor
    cutoff = float(rng.uniform(lo, hi))
    on = set(sources)
    return Perturbation(
        index=index,
        pose_error=pose_error if "pose" in on else None,
        mass_factor=mass_factor if "body" in on else 1.0,
        segment_mass_factors=seg if "body" in on else None,
        length_change_m=lengths if "body" in on else None,
        hip_shift_m=hips if "body" in on else None,
        ic_shift_frames=ic if "ic" in on else 0,
        cop_shift_m=cop if "cop" in on else (0.0, 0.0),
        cutoff_factor=cutoff if "cutoff" in on else 1.0,
        body_variant=variant if "body" in on else None,
    )


# --------------------------------------------------------------------------------------------
# The chain, vectorised where the stages allow
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CaseInputs:
    """What the chain of one case needs (from pose.parquet, kinematics.parquet and the sheet).

    ``measured_loads``: the applied loads of a case with a measured force (grf.parquet of its
    ``dynamics_measured`` job), None for the Newton's-law estimate.
    """

    case_id: str
    pose: pd.DataFrame
    skeleton: dict
    smoothing: SmoothingSettings
    analysis_rate_hz: float
    window_s: tuple[float, float] | None
    body_mass_kg: float
    height_m: float
    sex: str
    injured_side: str
    ic_time_s: float | None
    contact_end_s: float | None
    grf_settings: GrfSettings
    body_model: BodySettings
    conventions: dict
    measured_loads: pd.DataFrame | None = None
    measured_info: dict | None = None
    #: The deterministic (table, geometry) of ``bodymodel.case_anthropometry``, to reuse.
    anthropometry: tuple | None = None

    @property
    def pose_rate_hz(self) -> float:
        return float(1.0 / np.median(np.diff(self.pose["time_s"].to_numpy(float))))


def case_inputs(
    case: dict,
    pose: pd.DataFrame,
    kinematics_meta: dict,
    *,
    smoothing: dict,
    analysis_rate_hz: float,
    grf: dict,
    body_model: dict,
    conventions: dict,
    body_mass_kg: float,
    measured_loads: pd.DataFrame | None = None,
    measured_info: dict | None = None,
) -> CaseInputs:
    """The inputs of a case's draws from what its stages read: the sheet's columns
    (``case``), pose.parquet's table, kinematics.parquet's metadata, and the parameters of
    the ``kinematics`` and ``dynamics`` rules (:func:`aclmoments.pipeline.settings.
    rule_params`: ``smoothing``, ``analysis_rate_hz``, ``grf``, ``body_model``,
    ``conventions``)."""
    window = kinematics_meta["params"].get("window_s")
    skeleton = kinematics_meta.get("skeleton") or {}
    body = BodySettings.from_params({"body_model": body_model, "model_tolerance": MODEL_TOLERANCE})
    return CaseInputs(
        case_id=case["case_id"],
        pose=pose,
        skeleton=skeleton,
        smoothing=case_smoothing(smoothing, case["smoothing_cutoff_hz"]),
        analysis_rate_hz=float(analysis_rate_hz),
        window_s=tuple(window) if window else None,
        body_mass_kg=float(body_mass_kg),
        height_m=float(case["height_m"]),
        sex=case["sex"],
        injured_side=case["injured_side"],
        ic_time_s=case["ic_time_s"],
        contact_end_s=case["contact_end_s"],
        grf_settings=GrfSettings.from_config(grf, case["cop_method"]),
        body_model=body,
        conventions=conventions,
        measured_loads=measured_loads,
        measured_info=measured_info,
        anthropometry=bodymodel.case_anthropometry(
            skeleton, body_mass_kg, case["height_m"], case["sex"], body.inertia_source
        ),
    )


def build_body(inputs: CaseInputs, p: Perturbation) -> Body:
    """The case's body model (:func:`aclmoments.pipeline.body.body_model`, as the dynamics
    rule builds it) with the draw's body perturbation."""
    mass = inputs.body_mass_kg * p.mass_factor
    if inputs.anthropometry is not None:
        table, geometry = inputs.anthropometry
    else:
        table, geometry = bodymodel.case_anthropometry(
            inputs.skeleton,
            inputs.body_mass_kg,
            inputs.height_m,
            inputs.sex,
            inputs.body_model.inertia_source,
        )
    if p.length_change_m or p.mass_factor != 1.0:
        if p.length_change_m:
            geometry = perturbed_geometry(geometry, p.length_change_m, p.hip_shift_m or {})
        table = bodymodel.anthropometry_table(mass, inputs.height_m, inputs.sex, geometry)
        if inputs.body_model.inertia_source == "solids":
            table = bodymodel.with_solid_inertia(table, geometry)
    if p.segment_mass_factors is not None:
        m = table["mass_kg"].to_numpy(float)
        f = p.segment_mass_factors * m.sum() / (m * p.segment_mass_factors).sum()
        table = table.copy()
        table["mass_kg"] = m * f
        for ax in ("xx", "yy", "zz"):
            table[f"i{ax}_kg_m2"] = table[f"i{ax}_kg_m2"].to_numpy(float) * f
    case = {"case_id": inputs.case_id, "height_m": inputs.height_m, "sex": inputs.sex}
    return body_model(
        case, inputs.skeleton, mass, inputs.body_model, anthropometry=(table, geometry)
    )


def moving_coordinates(pose: pd.DataFrame) -> np.ndarray:
    """Coordinates (bool, model order) that the track does not hold constant. A constant one
    is not measured (the model lacks it, e.g. the one-degree-of-freedom knee of an OpenSim
    model): it gets no pose error."""
    return np.ptp(pose[coordinate_columns()].to_numpy(float), axis=0) > 0.0


def raw_pose(inputs: CaseInputs, p: Perturbation) -> np.ndarray:
    """The draw's pose frames (frames, coordinates): the track plus the draw's pose error."""
    x0 = inputs.pose[coordinate_columns()].to_numpy(float)
    if p.pose_error is None:
        return x0
    return x0 + p.pose_error * moving_coordinates(inputs.pose)


def batch_kinematics(
    inputs: CaseInputs, perturbations: list[Perturbation]
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]]:
    """(time, q, qdot, qddot, smoothing info) of every draw on the analysis grid: the
    kinematics stage's batched form (:func:`aclmoments.estimation.kinematics.
    batch_kinematics`) of the draws' pose frames and cutoff factors."""
    return kinematics_of_tracks(
        inputs.pose,
        [raw_pose(inputs, p) for p in perturbations],
        [p.cutoff_factor for p in perturbations],
        analysis_rate_hz=inputs.analysis_rate_hz,
        settings=inputs.smoothing,
        window_s=inputs.window_s,
    )


@dataclass
class DrawResult:
    """One draw: the published moments and the injured foot's GRF on the analysis grid, the
    IC of its GRF, the Table 1 values and the draw's body mass."""

    index: int
    time_s: np.ndarray
    series: pd.DataFrame  # published moment columns (N m, N m/kg) and GRF_COLUMNS
    ic_time_s: float | None
    table1: dict
    mass_kg: float
    cache: dict = field(default_factory=dict, repr=False)


def run_draws(
    inputs: CaseInputs,
    perturbations: list[Perturbation],
    nominal: DrawResult | None = None,
    window_s: tuple[float, float] | None = None,
) -> list[DrawResult]:
    """Run the chain for every perturbation. Stages whose inputs equal the deterministic
    chain's (``nominal``, from a run with :func:`nominal_perturbation`) are taken from it: a
    COP-only draw reruns the inverse dynamics alone, an IC-only draw the GRF and the inverse
    dynamics. With ``window_s`` (and ``nominal``) the inverse dynamics runs only on the
    frames in that window after the nominal IC (frames are independent in inverse dynamics;
    the smoothing, COM, contact and GRF always see the whole track).

    The draws' kinematics are smoothed together in chunks of at most
    ``draws_per_chunk(inputs)`` draws, so a batch's memory is bounded whatever the trial's
    length; a draw's result does not depend on the chunk it is in."""
    bodies: dict[int, Body] = {}
    results = []
    per_chunk = draws_per_chunk(inputs)
    for start in range(0, len(perturbations), per_chunk):
        chunk = perturbations[start : start + per_chunk]
        need_kin = [
            p
            for p in chunk
            if nominal is None or p.pose_error is not None or p.cutoff_factor != 1.0
        ]
        kin = dict(
            zip([p.index for p in need_kin], batch_kinematics(inputs, need_kin), strict=True)
        )
        for p in chunk:
            body = None
            if p.body_changed:
                if p.body_variant not in bodies:
                    bodies[p.body_variant] = build_body(inputs, p)
                body = bodies[p.body_variant]
            results.append(_run_one(inputs, p, kin.pop(p.index, None), nominal, body, window_s))
    return results


#: The draws smoothed together hold at most this many analysis-grid samples of
#: kinematics between them (draws x samples): about 120 MB of q, qdot and qddot over the
#: model's coordinates, so that a batch of a 60 s trial at a 1000 Hz analysis rate stays
#: well under the 1.5 GB the cluster profile gives a job.
CHUNK_SAMPLES = 300_000


def draws_per_chunk(inputs: CaseInputs) -> int:
    """How many draws of ``inputs`` are smoothed together (:data:`CHUNK_SAMPLES`): the
    number of analysis-grid samples follows from the pose's time span (or the analysis
    window) and the analysis rate."""
    t = inputs.pose["time_s"].to_numpy(float)
    span_s = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    if inputs.window_s is not None:
        span_s = min(span_s, float(inputs.window_s[1]) - float(inputs.window_s[0]))
    samples = max(1, int(span_s * inputs.analysis_rate_hz) + 1)
    return max(1, CHUNK_SAMPLES // samples)


def _run_one(
    inputs: CaseInputs,
    p: Perturbation,
    kin,
    nominal: DrawResult | None,
    body: Body | None,
    window_s: tuple[float, float] | None = None,
) -> DrawResult:
    base = nominal.cache if nominal is not None else {}
    kin = base["kin"] if kin is None else kin
    t, q, v, a, info = kin
    if body is None:
        body = base["body"] if nominal is not None else build_body(inputs, p)
    side = inputs.injured_side
    settings = inputs.grf_settings
    same_motion = nominal is not None and kin is base["kin"] and body is base["body"]
    com = sole = raw_com = None
    if inputs.measured_loads is not None:
        grf = _on_grid(inputs.measured_loads, t)
        applied = FootLoads.from_table(grf)
        ginfo = dict(inputs.measured_info or {})
    elif same_motion and p.ic_shift_frames == 0:
        grf, ginfo, applied = base["grf"]
    else:
        if same_motion:
            com, sole = base["com"], base["sole"]
        else:
            # The COM stage's pass (angular momentum only where the COP method reads it).
            momentum = settings.cop_method == "angular_momentum"
            com, sole = com_and_sole(body, t, q, v, a, momentum=momentum, segments=False)
        # The COM of the draw's raw pose frames: what the consistent estimator fits.
        if same_motion:
            raw_com = base["raw_com"]
        else:
            raw_com = raw_com_of(body, inputs.pose, raw_pose(inputs, p))
        ic = inputs.ic_time_s
        if ic is None and nominal is not None:
            ic = nominal.ic_time_s
        if ic is not None and p.ic_shift_frames:
            ic = ic + p.ic_shift_frames / inputs.pose_rate_hz
        grf, ginfo, applied = estimate_loads(
            t, com, sole, body.mass_kg, side, settings, ic_time_s=ic,
            contact_end_s=inputs.contact_end_s, raw_com=raw_com, smoothing_info=info,
        )  # fmt: skip
    loads = applied
    if any(p.cop_shift_m):
        shift = p.cop_shift_m[0] * np.asarray(ginfo["heading_anterior"], float)
        shift = shift + p.cop_shift_m[1] * np.asarray(ginfo["heading_medial"], float)
        cop = {s: np.array(loads.cop_m[s], float) for s in cv.SIDES}
        cop[side] = cop[side] + shift[None, :]
        loads = FootLoads(loads.time_s, loads.force_N, cop, loads.free_moment_Nm, loads.contact)
    names = body.cmap.names
    knee = pd.DataFrame({f"{side}_knee_{ax}_rad": q[:, names.index(f"{side}_knee_{ax}")]
                         for ax in KNEE_AXES})  # fmt: skip
    frames = np.ones(len(t), bool)
    if window_s is not None and nominal is not None and nominal.ic_time_s is not None:
        frames = window_mask(t - nominal.ic_time_s, *window_s)
        q, v, a, loads = q[frames], v[frames], a[frames], _frames(loads, frames)
    _, published = joint_moments(body, q, v, a, loads, inputs.conventions, inputs.height_m)
    series = {c: published[c].to_numpy() for c in published if not c.endswith("_pct_BWh")}
    series.update({col: grf[col].to_numpy(float)[frames] for col in GRF_COLUMNS})
    series = pd.DataFrame(series)
    case = {"case_id": inputs.case_id, "injured_side": side, "body_mass_kg": body.mass_kg}
    row = kinematics_summary_row(case, knee, grf, ginfo)
    table1 = {k: float(row.get(k, np.nan)) for k in TABLE1_KEYS}
    result = DrawResult(p.index, t[frames], series, ginfo.get("ic_time_s"), table1, body.mass_kg)
    if nominal is None:
        result.cache = {"kin": kin, "body": body, "grf": (grf, ginfo, applied)}
        result.cache.update(com=com, sole=sole, raw_com=raw_com)
    return result


KNEE_AXES = ("flexion", "valgus", "int_rotation")


def _frames(loads: FootLoads, frames: np.ndarray) -> FootLoads:
    """The loads at the selected frames."""
    return FootLoads(
        loads.time_s[frames],
        {s: f[frames] for s, f in loads.force_N.items()},
        {s: c[frames] for s, c in loads.cop_m.items()},
        {s: m[frames] for s, m in loads.free_moment_Nm.items()},
        {s: c[frames] for s, c in loads.contact.items()},
    )


def _on_grid(table: pd.DataFrame, t: np.ndarray) -> pd.DataFrame:
    if len(table) != len(t) or not np.allclose(table["time_s"].to_numpy(float), t):
        raise ValueError("the measured loads are not on the kinematics' grid")
    return table


# --------------------------------------------------------------------------------------------
# A batch of draws and its tables (bands, peaks and coverage: aclmoments.studies.uncertainty_bands)
# --------------------------------------------------------------------------------------------


def draws_table(results: list[DrawResult], ic_time_s: float, window_s) -> pd.DataFrame:
    """Long table of the draws in ``window_s`` after the nominal IC: ``time_s``,
    ``time_from_ic_s``, ``draw``, the series columns; sorted by time then draw."""
    frames = []
    for r in results:
        tic = r.time_s - ic_time_s
        mask = window_mask(tic, *window_s)
        df = r.series.loc[mask].reset_index(drop=True)
        df.insert(0, "draw", float(r.index))
        df.insert(0, "time_from_ic_s", tic[mask])
        df.insert(0, "time_s", r.time_s[mask])
        df["body_mass_kg"] = r.mass_kg
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    return out.sort_values(["time_s", "draw"], kind="stable").reset_index(drop=True)


def summary_table(results: list[DrawResult], source: str) -> pd.DataFrame:
    """One row per draw: its Table 1 values, IC and body mass."""
    rows = [
        {"draw": float(r.index), "source": source, "ic_time_s": r.ic_time_s or np.nan,
         "body_mass_kg": r.mass_kg, **r.table1}
        for r in results
    ]  # fmt: skip
    return pd.DataFrame(rows)


def ic_frames_time(rate_hz: float, frames: int) -> float:
    return frames / rate_hz if rate_hz > 0 else math.nan


def case_smoothing(smoothing: dict, cutoff_hz: float | None) -> SmoothingSettings:
    """The case's filter as :func:`aclmoments.estimation.kinematics.case_kinematics` sets it: the
    ``kinematics.smoothing`` section with the sheet's own Butterworth cutoff (fixed)."""
    settings = SmoothingSettings.from_config(smoothing)
    if cutoff_hz is not None:
        settings = replace(settings, butterworth_cutoff_hz=cutoff_hz, cutoff_selection="fixed")
    return settings


def measured_loads_info(case: dict, grf_meta: dict | None) -> tuple[float, dict | None]:
    """The body mass of a case's draws and what its draws take of a measured force: with
    ``grf_meta`` (the metadata of the case's measured grf.parquet) the mass it was written
    with and its IC and heading; without, the sheet's mass and None."""
    if grf_meta is None:
        return float(case["body_mass_kg"]), None
    diagnostics = grf_meta["diagnostics"]
    info = {k: diagnostics.get(k) for k in ("ic_time_s", "heading_anterior", "heading_medial")}
    return float(grf_meta["body_mass_kg"]), info


def batch_groups(
    settings: UncertaintySettings, batch: str, indices: list[int]
) -> list[tuple[str, int, list[int], tuple[str, ...]]]:
    """The draws of batch ``batch`` as (source label, seed stream, draw indices, active
    sources): batch ``shares`` runs :attr:`UncertaintySettings.share_draws` draws of every
    source alone (stream 1 + the source's index), any other batch the draws ``indices`` with
    every source (stream 0)."""
    if batch == "shares":
        return [
            (source, 1 + i, list(range(settings.share_draws)), (source,))
            for i, source in enumerate(SOURCES)
        ]
    return [("all", 0, list(indices), SOURCES)]


#: How the draws' generators are seeded (metadata of the draws tables).
SEEDS_NOTE = (
    "numpy default_rng([seed, crc32(case_id), stream, draw]); stream 0: all sources, "
    f"1-{len(SOURCES)}: {', '.join(SOURCES)} alone; body models from "
    "default_rng([seed, crc32(case_id), 1000, draw % body_variants])"
)


def run_batch(
    inputs: CaseInputs,
    settings: UncertaintySettings,
    batch: str,
    indices: list[int],
    params: dict | None = None,
) -> dict[str, StageTable]:
    """One batch of a case's draws (:func:`batch_groups`) after the deterministic chain
    (draw -1, source ``nominal``): the long table of every draw in ``settings.window_s``
    after the nominal IC (``draws``, sorted by time, source and draw) and the Table 1 values
    of each draw (``summary``). ``params`` (the rule's parameters) goes into both tables'
    metadata, with the batch, its cost (CPU and wall seconds), the nominal IC and the
    seeds."""
    start_cpu, start_wall = time.process_time(), time.perf_counter()
    nominal = run_draws(inputs, [nominal_perturbation()])[0]
    nominal_cpu = time.process_time() - start_cpu
    pose_t = inputs.pose["time_s"].to_numpy(float)
    n_segments = len(inputs.anthropometry[0])
    draw_tables = [draws_table([nominal], nominal.ic_time_s, settings.window_s)]
    draw_tables[0]["source"] = "nominal"
    summaries = [summary_table([nominal], "nominal")]
    count = 0
    for source, stream, draw_indices, active in batch_groups(settings, batch, indices):
        perturbations = [
            draw_perturbation(
                settings,
                pose_t,
                n_segments,
                bool(inputs.skeleton),
                draw_seed(settings.seed, inputs.case_id, stream, k),
                k,
                active,
            )
            for k in draw_indices
        ]
        results = run_draws(inputs, perturbations, nominal, settings.window_s)
        table = draws_table(results, nominal.ic_time_s, settings.window_s)
        table["source"] = source
        draw_tables.append(table)
        summaries.append(summary_table(results, source))
        count += len(results)
    cpu = time.process_time() - start_cpu - nominal_cpu
    cost = {
        "draws": count,
        "cpu_s_per_draw": cpu / max(count, 1),
        "cpu_s_nominal": nominal_cpu,
        "wall_s": time.perf_counter() - start_wall,
    }
    log.info("case %s batch %s: %d draws, %s", inputs.case_id, batch, count, cost)
    draws = pd.concat(draw_tables, ignore_index=True).sort_values(
        ["time_s", "source", "draw"], kind="stable"
    )
    extra = {
        "batch": batch,
        "cost": cost,
        "nominal_ic_time_s": nominal.ic_time_s,
        "seeds": SEEDS_NOTE,
        "moment_convention": inputs.conventions["moment_convention"],
        "moment_frame": inputs.conventions["moment_frame"],
    }
    frame = (
        "published knee and ankle moments (see moment_convention, moment_frame) and the "
        "injured foot's GRF in the heading frame; time_from_ic_s after the deterministic IC"
    )
    return {
        "draws": StageTable(draws.reset_index(drop=True), "uncertainty_draws", frame,
                            params or {}, extra),
        "summary": StageTable(pd.concat(summaries, ignore_index=True), "uncertainty_summary",
                              "Table 1 values of each draw (deg, N, BW, s)", params or {}, extra,
                              allow_nan=True),
    }  # fmt: skip
