import sys
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
from aclmoments.fingerprint import script_fingerprint, use_parse_cache
from aclmoments.groundtruth.draws import validation_cases
from aclmoments.pipeline import settings as stage_settings
from aclmoments.formats.keypoints import available_keypoint_sets
from aclmoments.formats.pose import AUTO_PRESET, available_presets
from aclmoments.workflow_config import ConfigError, load_cases, validate_config

SCHEMAS = Path(workflow.basedir) / "workflow" / "schemas"
SCRIPTS = Path(workflow.basedir) / "workflow" / "scripts"
# The parses behind the code fingerprints (keyed by the sources' content), in the working
# directory's .snakemake/ beside Snakemake's own records: an unchanged module is not parsed again.
use_parse_cache(Path(".snakemake") / "aclmoments" / "parse_cache.json")

try:
    validate_config(config, SCHEMAS / "config.schema.yaml")
    CASES = load_cases(
        config["cases"],
        SCHEMAS / "cases.schema.yaml",
        preset_dirs=tuple(config["preset_dirs"]),
    )
except ConfigError as exc:
    # One clean line and exit status 1: a WorkflowError would add a traceback line.
    print(f"Invalid configuration: {exc}", file=sys.stderr)
    sys.exit(1)

# The validation draws (snakemake --cores 2 validation): cases of their own, never part of the
# default run; their rows are known from the designs without solving them.
VALIDATION_CASES = validation_cases(
    config["groundtruth"], config["validation"], CASES.columns, "results/validation"
)
#: Every case a job can be asked for: the sheet's and the validation draws.
LOOKUP = pd.concat([CASES, VALIDATION_CASES[CASES.columns]])

SIMULATION = config["simulation"]
TRUTH_CASES = [c for c in CASES.index if isinstance(CASES.loc[c, "truth_file"], str)]
#: Cases whose moments use their measured force (grf.method "measured" and a force_file).
MEASURED_CASES = [
    c
    for c in CASES.index
    if config["grf"]["method"] == "measured"
    and isinstance(CASES.loc[c, "force_file"], str)
]


def truth_groups():
    """Truth file -> cases made from it, for truths with more than one input quality."""
    groups = {}
    for case in TRUTH_CASES:
        groups.setdefault(CASES.loc[case, "truth_file"], []).append(case)
    return {Path(t).parent.name: c for t, c in groups.items() if len(c) > 1}


TRUTH_GROUPS = truth_groups()


wildcard_constraints:
    case="[A-Za-z0-9_-]+",


def code(script):
    """Fingerprint of the package modules that ``workflow/scripts/<script>`` imports,
    transitively: a rule takes it as a parameter, so that a change of that code, and of no
    other, reruns the rule (Snakemake tracks parameters, not imported modules)."""
    return script_fingerprint(SCRIPTS / script)


_plain = stage_settings.plain


#: Case -> its row of LOOKUP as a dict, made once (a lookup of one cell of the table costs
#: about as much as the whole row).
_ROWS = {}


def case_fields(case, fields):
    """The case id and the listed columns of one case: all a rule may see of its row."""
    if case not in _ROWS:
        _ROWS[case] = LOOKUP.loc[case].to_dict()
    return {f: _plain(_ROWS[case][f]) for f in ("case_id", *fields)}


def validation_records(*fields):
    """The listed columns of every validation case (one dict per case, in the sheet's
    order), as :func:`case_fields` gives one case's: built column-wise, since a per-cell
    lookup of 200 cases costs every run of the workflow a noticeable part of its parse.
    """
    rows = VALIDATION_CASES[list(fields)].to_dict("records")
    return [{f: _plain(row[f]) for f in fields} for row in rows]


def case_params(*fields):
    """Params function: :func:`case_fields` of the job's case."""
    return lambda wildcards: case_fields(wildcards.case, fields)


def all_case_fields(cases, *fields):
    return [case_fields(c, fields) for c in cases]


def pose_file(wildcards):
    return LOOKUP.loc[wildcards.case, "pose_file"]


def preset_file(wildcards):
    """The skeleton preset a BVH case is read with, or the keypoint set of a trc or
    keypoints case (none for CSV and OpenSim cases; every preset or set for ``auto``, which
    chooses among them)."""
    fmt = LOOKUP.loc[wildcards.case, "format"]
    if fmt in ("trc", "keypoints"):
        presets = available_keypoint_sets(tuple(config["preset_dirs"]))
    elif fmt == "bvh":
        presets = available_presets(tuple(config["preset_dirs"]))
    else:
        return []
    name = LOOKUP.loc[wildcards.case, "skeleton_preset"]
    if name == AUTO_PRESET:
        return sorted(str(p) for p in presets.values())
    return str(presets[name])


def opensim_files(wildcards):
    """The model (and a body-map file) of an OpenSim case; none for other formats."""
    row = LOOKUP.loc[wildcards.case]
    if row["format"] != "opensim":
        return []
    files = [row["model_file"]]
    body_map = _plain(row["body_map"])
    if body_map and Path(str(body_map)).suffix:
        files.append(body_map)
    return files


#: Case -> :func:`aclmoments.pipeline.settings.rule_params` of it, built once per case.
_RULE_PARAMS = {}


def case_rule_params(case):
    """Every stage rule's params of one case (once per case: each rule has several params
    functions, and the validation target plans hundreds of cases)."""
    if case not in _RULE_PARAMS:
        _RULE_PARAMS[case] = stage_settings.rule_params(config, LOOKUP.loc[case])
    return _RULE_PARAMS[case]


def stage_params(job, key):
    """Params function: the ``key`` parameter of rule ``job`` for the job's case, as
    :func:`aclmoments.pipeline.settings.rule_params` gives it (and ``run_case`` reads it).
    """
    return lambda wildcards: case_rule_params(wildcards.case)[job][key]


def smoothing_params(wildcards):
    """The smoothing keys the case's filter reads (the selected method's)."""
    return stage_settings.smoothing_params(config, LOOKUP.loc[wildcards.case])


def grf_params(wildcards):
    """The ``grf`` keys the case's contact detection and COP method read, with the
    ``grf.by_quality`` overrides of the case's input quality applied."""
    return stage_settings.grf_params(config, LOOKUP.loc[wildcards.case])


def all_grf_params(cases):
    """:func:`grf_params` of each case, in the order of ``cases``."""
    return [grf_params(SimpleNamespace(case=c)) for c in cases]


def measured_params(wildcards):
    """What the measured force of a case reads (its threshold and low-pass filter)."""
    return stage_settings.measured_params(config, CASES.loc[wildcards.case])


def force_files(wildcards):
    """The measured force of a case and its ExternalLoads file (for an OpenSim .mot)."""
    row = CASES.loc[wildcards.case]
    files = {"force": row["force_file"]}
    if isinstance(row["external_loads_file"], str):
        files["external_loads"] = row["external_loads_file"]
    return files


def per_case(pattern, cases=None):
    return expand(pattern, case=CASES.index if cases is None else cases)


def measured_inputs(cases):
    """The stage files that the scores of the measured cases read."""
    names = ("pose", "grf", "grf_estimated", "newton_euler", "newton_euler_estimated")
    return {name: per_case(f"results/{{case}}/{name}.parquet", cases) for name in names}


def reference_files(cases):
    return [
        CASES.loc[c, "reference_moments_file"]
        for c in cases
        if isinstance(CASES.loc[c, "reference_moments_file"], str)
    ]


def case_figure(name, caption, category, label):
    """A per-case PNG figure that goes into the report."""
    return report(
        f"results/figures/{{case}}/{name}.png",
        caption=f"../report/{caption}.rst",
        category=category,
        labels={"case": "{case}", "figure": label},
    )


def svg_outputs(**files):
    """The SVG outputs of a figure rule (name -> path), when ``figures.svg`` is on; none by
    default: every figure is a PNG, and its SVG (editable text) makes a figure job a quarter to a
    half longer."""
    return files if config["figures"]["svg"] else {}


def table_set(name, caption, category, label):
    """Parquet, CSV (in the report) and Markdown of one table across cases."""
    return {
        name: f"results/tables/{name}.parquet",
        f"{name}_csv": report(
            f"results/tables/{name}.csv",
            caption=f"../report/{caption}.rst",
            category=category,
            labels={"table": label},
        ),
        f"{name}_md": f"results/tables/{name}.md",
    }


def all_outputs(wildcards):
    outputs = []
    for case in CASES.index:
        outputs += [
            f"results/{case}/pose.parquet",
            f"results/{case}/kinematics.parquet",
            f"results/{case}/anthropometry.parquet",
            f"results/{case}/model.xml",
            f"results/{case}/com.parquet",
            f"results/{case}/grf.parquet",
            f"results/{case}/newton_euler.parquet",
            f"results/{case}/simulation.parquet",
            f"results/{case}/sim_vs_id.parquet",
            f"results/{case}/opensim/coordinates.mot",
            f"results/figures/{case}/overview.png",
        ]
    outputs += [
        "results/tables/qc.md",
        "results/tables/kinematics_summary.md",
        "results/tables/grf_quality.md",
        "results/tables/residuals.md",
        "results/tables/inertia_comparison.md",
        "results/tables/tracking_rms.md",
        "results/tables/sim_vs_id.md",
        "results/figures/fig3_moments.png",
    ]
    if MEASURED_CASES:
        outputs.append("results/tables/grf_vs_measured.md")
        outputs.append("results/tables/measured_error_sources.md")
        outputs += per_case(
            "results/figures/{case}/grf_vs_measured.png", MEASURED_CASES
        )
    outputs += per_case("results/{case}/uncertainty.parquet")
    outputs += per_case("results/figures/{case}/overview_bands.png")
    outputs += [
        "results/tables/peaks_with_intervals.md",
        "results/tables/uncertainty_coverage.md",
        "results/figures/fig3_moments_bands.png",
    ]
    if UNCERTAINTY.get("calibration_file"):
        outputs.append("results/tables/calibration_check.md")
        if MEASURED_CASES:
            outputs.append("results/tables/calibration_on_plates.md")
    if TRUTH_CASES:
        outputs.append("results/tables/accuracy_cases.md")
        outputs.append("results/tables/accuracy_shipped.md")
        outputs += [f"results/figures/input_quality_{g}.png" for g in TRUTH_GROUPS]
    if config["figures"]["svg"]:
        # Snakemake reruns a job for its missing outputs only where they are asked for: the
        # SVG beside each figure asked for brings its job's other SVGs along.
        outputs += [
            f.removesuffix(".png") + ".svg"
            for f in outputs
            if f.startswith("results/figures/") and f.endswith(".png")
        ]
    return outputs


def shipped_draws():
    """The sheet's ground-truth cases as draws: design (the truth's folder) and quality (from
    the groundtruth section's case list, else lab above 100 Hz and video below)."""
    spec = {c["case_id"]: c for c in config["groundtruth"]["cases"]}
    out = []
    for c in TRUTH_CASES:
        given = spec.get(c, {})
        rate = _plain(CASES.loc[c, "frame_rate_hz"]) or 0.0
        out.append(
            {
                **case_fields(c, ("injured_side", "body_mass_kg", "height_m")),
                "design": Path(CASES.loc[c, "truth_file"]).parent.name,
                "quality": given.get("quality", "lab" if rate >= 100 else "video"),
                "draw": given.get("draw", 0),
                "seed": given.get("draw", 0),
            }
        )
    return out


# Uncertainty bands (workflow/rules/uncertainty.smk)
UNCERTAINTY = config["uncertainty"]
#: Keys of the uncertainty section that the bands and tables read, not the draws.
UNCERTAINTY_TABLE_KEYS = (
    "coverage_window_s",
    "coverage_target",
    "calibration_file",
    "calibration_pool_s",
    "calibration_widening",
)


def case_quality(case):
    """The input quality of a case (:func:`aclmoments.pipeline.settings.case_quality`)."""
    return stage_settings.case_quality(config, LOOKUP.loc[case])


def case_design(case):
    """The truth design of a case (its truth file's folder), else None."""
    truth = _plain(LOOKUP.loc[case, "truth_file"])
    return Path(truth).parent.name if truth else None


def calibration_input():
    """The shipped residual curves of the validation draws (uncertainty.calibration_file),
    if configured."""
    path = UNCERTAINTY.get("calibration_file")
    return {"calibration": path} if path else {}


def quality_params(wildcards):
    """The pose-error amplitudes of the case's quality (``groundtruth.qualities``)."""
    quality = case_quality(wildcards.case)
    return {"name": quality, **config["groundtruth"]["qualities"][quality]}


def body_mismatch_params(wildcards):
    """The de Leva mismatch of the truth bodies, reused as the body-parameter error."""
    gt = config["groundtruth"]
    return {k: gt[k] for k in ("mass_mismatch_percent", "length_mismatch_m")}


def uncertainty_params(wildcards):
    """The uncertainty keys a batch of draws reads: the distributions, and the indices of
    its draws (so a larger draw count adds batches without rerunning the full ones)."""
    keys = {
        k: v
        for k, v in UNCERTAINTY.items()
        if k not in UNCERTAINTY_TABLE_KEYS + ("draws", "batch_size", "share_draws")
    }
    if wildcards.batch == "shares":
        keys["share_draws"] = UNCERTAINTY["share_draws"]
    else:
        batches = uncertainty_batches()
        keys["indices"] = batches[int(wildcards.batch)]
    return keys


def uncertainty_batches():
    from aclmoments.workflow_config import batch_indices

    return batch_indices(UNCERTAINTY["draws"], UNCERTAINTY["batch_size"])


def uncertainty_batch_files(kind):
    """Params/input function: the files of every batch of draws of the job's case."""
    names = [f"{i:03d}" for i in range(len(uncertainty_batches()))]
    return lambda wildcards: [
        f"results/{wildcards.case}/uncertainty/{kind}_{b}.parquet" for b in names
    ]


def uncertainty_inputs(wildcards):
    """The files a batch of draws reads: the pose track and kinematics, and the measured
    loads (grf.parquet) of a case with a measured force."""
    files = {
        "pose": f"results/{wildcards.case}/pose.parquet",
        "kinematics": f"results/{wildcards.case}/kinematics.parquet",
    }
    if wildcards.case in MEASURED_CASES:
        files["grf"] = f"results/{wildcards.case}/grf.parquet"
    return files
