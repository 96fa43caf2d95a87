"""What each stage of a case reads of the validated configuration and of the case's row.

One function per stage builds the stage's parameters from the config (with the schema's
defaults filled in by :func:`aclmoments.workflow_config.validate_config`) and from the case's
row of the cases sheet (:func:`aclmoments.workflow_config.load_cases`): the workflow's rules pass
exactly these as their ``params`` (``workflow/rules/common.smk`` calls them), and
:func:`aclmoments.pipeline.case.run_case` builds the same from a config file, so a case run in
memory reads what its jobs read. Only the keys a stage's result depends on are passed (a change of
another key reruns nothing).

The typed settings objects that the stage functions take (:class:`ImportSettings`,
:class:`KinematicsSettings`, ...) are made from these parameters; none of them holds a default
of its own for a configured value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: The cases-sheet columns the import of each format reads.
IMPORT_FIELDS = {
    "bvh": ("format", "skeleton_preset", "metres_per_unit", "up_axis", "frame_rate_hz",
            "drop_first_frame"),
    "csv": ("format", "skeleton_preset", "metres_per_unit", "up_axis", "frame_rate_hz",
            "drop_first_frame"),
    "opensim": ("format", "body_map", "height_m", "frame_rate_hz"),
    "trc": ("format", "skeleton_preset", "up_axis", "frame_rate_hz", "sex"),
    "keypoints": ("format", "skeleton_preset", "metres_per_unit", "up_axis", "frame_rate_hz",
                  "sex"),
}  # fmt: skip
#: Formats fitted by inverse kinematics (they read the ``import.keypoints`` section).
KEYPOINT_FORMATS = ("trc", "keypoints")
#: The cases-sheet columns the smoothing and the import gates read (every format).
KINEMATICS_FIELDS = (
    "smoothing_cutoff_hz", "window_start_s", "window_end_s", "height_m", "ic_time_s",
    "contact_end_s",
)  # fmt: skip
#: The cases-sheet columns the body model, loads and inverse dynamics read.
DYNAMICS_FIELDS = (
    "body_mass_kg", "height_m", "sex", "injured_side", "ic_time_s", "contact_end_s",
    "cop_method",
)  # fmt: skip
#: ... and those a case with a measured force reads besides.
MEASURED_FIELDS = ("force_plate_feet",)
#: The cases-sheet columns the simulation reads.
SIMULATION_FIELDS = ("injured_side", "body_mass_kg", "height_m")
#: The grf keys that only the measured force reads.
MEASURED_GRF_KEYS = ("method", "measured_cutoff_hz", "contact_threshold_N")
#: The consistent estimator's own keys.
CONSISTENT_GRF_KEYS = (
    "consistent_knot_s", "consistent_smoothing", "consistent_smoothing_fallback", "takeoff",
    "takeoff_rise_s", "lean_weight",
    "consistent_impact_s", "consistent_impact_relief",
)  # fmt: skip
#: Largest relative difference between the MuJoCo and Pinocchio models of a case (a check
#: of the model file, not a setting).
MODEL_TOLERANCE = 1e-9


def plain(value):
    """A cases-sheet cell as a plain Python value (missing as None)."""
    if isinstance(value, float) and math.isnan(value):
        return None
    return value.item() if hasattr(value, "item") else value


def case_fields(row, fields) -> dict:
    """The case id and the listed columns of one case's row (a mapping or a pandas row)."""
    return {f: plain(row[f]) for f in ("case_id", *fields)}


def case_quality(config: dict, row) -> str:
    """The input quality of a case: the sheet's ``quality``, else the groundtruth section's for
    a shipped truth case, else ``lab`` at a sheet frame rate of 100 Hz or more and ``video``
    otherwise (also without a rate: the widest bands)."""
    own = plain(row["quality"])
    if own:
        return own
    spec = {c["case_id"]: c for c in config["groundtruth"]["cases"]}
    case = plain(row["case_id"])
    if case in spec:
        return spec[case]["quality"]
    rate = plain(row["frame_rate_hz"]) or 0.0
    return "lab" if rate >= 100 else "video"


def has_measured_force(config: dict, row) -> bool:
    """Whether a case's moments use its measured force (``grf.method`` measured and a
    ``force_file``)."""
    return config["grf"]["method"] == "measured" and isinstance(plain(row["force_file"]), str)


# --------------------------------------------------------------------------------------------
# Parameters of each stage (the rules' params)
# --------------------------------------------------------------------------------------------


def import_params(row) -> dict:
    """The case's columns that its import and smoothing read."""
    fields = IMPORT_FIELDS[plain(row["format"])]
    return case_fields(row, (*fields, *KINEMATICS_FIELDS))


def smoothing_params(config: dict, row) -> dict:
    """The smoothing keys the case's filter reads (the selected method's)."""
    from ..estimation.kinematics import used_smoothing_config

    cutoff = plain(row["smoothing_cutoff_hz"])
    return used_smoothing_config(config["kinematics"]["smoothing"], cutoff)


def grf_params(config: dict, row) -> dict:
    """The ``grf`` keys the case's contact detection, COP method and estimator read, with the
    ``grf.by_quality`` overrides of the case's input quality applied."""
    grf = {k: v for k, v in config["grf"].items() if k != "by_quality"}
    grf.update((config["grf"].get("by_quality") or {}).get(case_quality(config, row), {}))
    own = plain(row["cop_method"])
    method = own or grf["cop_method"]
    drop = {"cop_method"} if own else set()
    if method != "angular_momentum":
        drop |= {"min_vertical_force_bw", "free_moment_limit_m", "cop_offset_order",
                 "cop_offset_prior_sd_m"}  # fmt: skip
    elif grf.get("cop_offset_order") is not None:
        drop.add("cop_prior_sd_m")  # the offset fit replaces the per-sample average
    else:
        drop.add("cop_offset_prior_sd_m")
    drop.update(MEASURED_GRF_KEYS)
    # angular_momentum falls back to the foot point and leans on it (cop_prior_sd_m)
    split = "contact_points" in (grf["double_support"], method)
    split_prior = split and float(grf.get("contact_cop_prior_sd_m") or 0.0) > 0
    if method in ("sole_weighted", "contact_points"):
        drop.add("cop_prior_sd_m")
        if not split_prior:  # the split's COP prior is the foot point's progression
            drop |= {"cop_start_fraction", "cop_end_fraction", "forefoot_lift_m"}
    elif method == "foot_point":
        drop.add("cop_prior_sd_m")
    if method in ("sole_weighted", "foot_point"):  # the progression as the paper has it
        drop.add("forefoot_lift_m")
    if grf["estimator"] != "consistent":
        drop.update(CONSISTENT_GRF_KEYS)
    if grf.get("consistent_smoothing") != "discrepancy":
        drop.add("consistent_smoothing_fallback")
    if grf["double_support"] != "lever":
        drop.add("share_ramp_s")
    if not split:
        drop |= {"contact_height_scale_m", "contact_cop_prior_sd_m"}
    drop.add("ic_peak_window_s")  # read by the tables, not by the dynamics
    return {k: v for k, v in grf.items() if k not in drop}


def measured_params(config: dict, row) -> dict:
    """What the measured force of a case reads: the contact threshold and its low-pass filter
    (``grf.measured_cutoff_hz``, else the case's Butterworth cutoff; the order of the
    kinematics' filter)."""
    butterworth = config["kinematics"]["smoothing"]["butterworth"]
    out = {
        "measured_cutoff_hz": config["grf"]["measured_cutoff_hz"],
        "contact_threshold_N": config["grf"]["contact_threshold_N"],
        "butterworth_order": butterworth["order"],
    }
    if out["measured_cutoff_hz"] is None:
        own = plain(row["smoothing_cutoff_hz"])
        out["butterworth_cutoff_hz"] = own or butterworth["cutoff_hz"]
        out["cutoff_selection"] = butterworth["cutoff_selection"]
    return out


def simulation_params(config: dict) -> dict:
    """The simulation keys of one case's run (the gain study's grid is not among them)."""
    return {k: v for k, v in config["simulation"].items() if not k.startswith("sweep_")}


def rule_params(config: dict, row) -> dict:
    """Every stage's parameters of one case, by rule: what ``kinematics``, ``dynamics`` and
    ``simulate`` are given for it (the keys of each rule's ``params`` but ``code``)."""
    measured = has_measured_force(config, row)
    dynamics = {
        "case": case_fields(row, DYNAMICS_FIELDS + (MEASURED_FIELDS if measured else ())),
        "body_model": config["body_model"],
        "model_tolerance": MODEL_TOLERANCE,
        "grf": grf_params(config, row),
        "engine_tolerance": config["newton_euler"]["engine_tolerance"],
        "cop_shift_m": config["newton_euler"]["cop_shift_m"],
        "conventions": config["conventions"],
    }
    if measured:
        dynamics["measured"] = measured_params(config, row)
    gates = {k: v for k, v in config["gates"].items() if k != "by_quality"}
    # The IC gates of the case's input quality (gates.by_quality).
    gates.update((config["gates"].get("by_quality") or {}).get(case_quality(config, row), {}))
    dynamics["gates"] = {k: v for k, v in gates.items() if not k.startswith("glitch_")}
    if not measured:
        dynamics["gates"] = {k: v for k, v in dynamics["gates"].items() if k.startswith("ic_")}
    keypoints = plain(row["format"]) in KEYPOINT_FORMATS
    return {
        "kinematics": {
            "case": import_params(row),
            "preset_dirs": config["preset_dirs"],
            "fold_warn_m": config["import"]["fold_warn_m"],
            "gates": {k: v for k, v in gates.items() if k.startswith("glitch_")},
            "keypoints": dict(config["import"]["keypoints"]) if keypoints else None,
            "analysis_rate_hz": config["kinematics"]["analysis_rate_hz"],
            "smoothing": smoothing_params(config, row),
        },
        "dynamics": dynamics,
        "simulate": {
            "case": case_fields(row, SIMULATION_FIELDS),
            "simulation": simulation_params(config),
            "conventions": config["conventions"],
        },
    }


# --------------------------------------------------------------------------------------------
# Typed settings of the stage functions, from those parameters
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ImportSettings:
    """Pose import: extra skeleton-preset (and keypoint-set) directories, the fold warning (m),
    the glitch repair's keys of ``gates`` (``glitch_*``) and, for a trc or keypoints case, the
    ``import.keypoints`` section (else None)."""

    preset_dirs: tuple[str, ...]
    fold_warn_m: float
    glitch: dict
    keypoints: dict | None = None

    @classmethod
    def from_params(cls, params) -> ImportSettings:
        keypoints = params.get("keypoints")
        return cls(
            tuple(params["preset_dirs"]),
            float(params["fold_warn_m"]),
            dict(params["gates"]),
            dict(keypoints) if keypoints else None,
        )


@dataclass(frozen=True)
class KinematicsSettings:
    """Smoothing and differentiation: the analysis grid's rate (Hz) and the used part of
    ``kinematics.smoothing`` (:func:`aclmoments.estimation.kinematics.used_smoothing_config`)."""

    analysis_rate_hz: float
    smoothing: dict

    @classmethod
    def from_params(cls, params) -> KinematicsSettings:
        return cls(float(params["analysis_rate_hz"]), dict(params["smoothing"]))


@dataclass(frozen=True)
class BodySettings:
    """Body model: the ``body_model`` section and the engine-agreement check of the model."""

    inertia_source: str
    timestep_s: float
    contact_friction: float
    contact_radius_m: float
    model_tolerance: float

    @classmethod
    def from_params(cls, params) -> BodySettings:
        body = params["body_model"]
        return cls(
            body["inertia_source"],
            float(body["timestep_s"]),
            float(body["contact_friction"]),
            float(body["contact_radius_m"]),
            float(params["model_tolerance"]),
        )


@dataclass(frozen=True)
class LoadSettings:
    """Loads: the used ``grf`` keys (:func:`grf_params`), for a case whose moments use
    its measured force what reading that force takes (:func:`measured_params`, else None), and
    the consistency gates' keys of ``gates`` (the ``ic_*`` ones, and the force plate's for a
    measured force)."""

    grf: dict
    measured: dict | None
    gates: dict

    @classmethod
    def from_params(cls, params) -> LoadSettings:
        measured = params.get("measured")
        return cls(dict(params["grf"]), dict(measured) if measured else None, dict(params["gates"]))


@dataclass(frozen=True)
class DynamicsSettings:
    """Inverse dynamics: engine tolerance, the COP shift of the sensitivity band (m) and the
    published moment convention and frame."""

    engine_tolerance: float
    cop_shift_m: float
    conventions: dict

    @classmethod
    def from_params(cls, params) -> DynamicsSettings:
        return cls(
            float(params["engine_tolerance"]),
            float(params["cop_shift_m"]),
            dict(params["conventions"]),
        )


@dataclass(frozen=True)
class SimulationSettings:
    """Tracking simulation: the ``simulation`` keys of a run and the published convention."""

    simulation: dict
    conventions: dict

    @classmethod
    def from_params(cls, params) -> SimulationSettings:
        return cls(dict(params["simulation"]), dict(params["conventions"]))


from ..defaults import schema_defaults, schema_dir  # noqa: E402, F401  (re-exported)
