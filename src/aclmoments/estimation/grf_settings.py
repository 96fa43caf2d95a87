"""Settings of the ground reaction force estimate
(:func:`aclmoments.estimation.grf.compute_grf`)."""

from __future__ import annotations

from dataclasses import dataclass, fields


@dataclass(frozen=True)
class GrfSettings:
    """Contact detection, COP and estimator settings (see the docstring of
    :mod:`aclmoments.estimation.grf` and config/README.md). Built from the ``grf`` keys a case reads
    (:func:`from_config`); the defaults are the config schema's alone
    (``aclmoments.pipeline.settings.schema_defaults``). A key the case does not read (a
    setting of another method) is None, so that reading it fails instead of taking a value
    nobody configured."""

    height_threshold_m: float | None
    speed_threshold_m_s: float | None
    min_contact_s: float | None
    min_gap_s: float | None
    ground_height_m: float | None
    cop_method: str | None
    cop_start_fraction: float | None
    cop_end_fraction: float | None
    forefoot_lift_m: float | None
    min_vertical_force_bw: float | None
    stance_end_force_bw: float | None
    stance_rise_m: float | None
    stance_force_window_s: float | None
    friction_mu: float | None
    estimator: str | None
    consistent_knot_s: float | None
    consistent_smoothing: float | str | None
    consistent_smoothing_fallback: float | None
    ic_peak_window_s: float | None
    takeoff: str | None
    takeoff_rise_s: float | None
    double_support: str | None
    share_ramp_s: float | None
    contact_height_scale_m: float | None
    contact_cop_prior_sd_m: float | None
    ic_lead_frames: float | None
    free_moment_limit_m: float | None
    cop_prior_sd_m: float | None
    cop_offset_order: int | None
    cop_offset_prior_sd_m: float | None
    lean_weight: float | None
    consistent_impact_s: float | None
    consistent_impact_relief: float | None

    @classmethod
    def from_config(cls, config_grf: dict, cop_method: str | None = None) -> GrfSettings:
        """From the ``grf`` keys of a case (a case's own ``cop_method`` wins); keys that are
        not settings of the estimator (``by_quality``, the measured force's) are ignored."""
        names = [f.name for f in fields(cls)]
        values = {k: config_grf.get(k) for k in names}
        values["cop_method"] = cop_method or config_grf.get("cop_method")
        return cls(**values)
