"""Settings of the tests, stated explicitly: the configured defaults (the config schema's,
``aclmoments.pipeline.settings.schema_defaults``) with the overrides a test names."""

from __future__ import annotations

from aclmoments.estimation.grf import GrfSettings
from aclmoments.estimation.kinematics import SmoothingSettings
from aclmoments.pipeline.settings import schema_defaults

#: The plain methods of the paper, which many GRF tests take as their baseline: the foot-point
#: COP, Newton's-law force, a linear transfer between feet, and no prior, lead or impact relief.
PLAIN_GRF = {
    "cop_method": "foot_point",
    "estimator": "newton_filtered",
    "double_support": "ramp",
    "ic_lead_frames": 0.0,
    "free_moment_limit_m": float("inf"),
    "cop_prior_sd_m": 0.0,
    "cop_offset_order": None,
    "lean_weight": 0.0,
    "consistent_impact_s": 0.0,
    "consistent_impact_relief": 1.0,
}


def plain_grf(**overrides) -> GrfSettings:
    """The configured ``grf`` defaults with :data:`PLAIN_GRF` and ``overrides`` applied."""
    return GrfSettings.from_config({**schema_defaults()["grf"], **PLAIN_GRF, **overrides})


def smoothing(**overrides) -> SmoothingSettings:
    """The configured ``kinematics.smoothing`` defaults with field ``overrides``
    (SmoothingSettings' names, e.g. ``butterworth_cutoff_hz``)."""
    from dataclasses import replace

    base = SmoothingSettings.from_config(schema_defaults()["kinematics"]["smoothing"])
    return replace(base, **overrides)
