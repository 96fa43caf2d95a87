from pathlib import Path

from aclmoments.fingerprint import script_fingerprint
from aclmoments.kinematics import used_smoothing_config
from aclmoments.pose import available_presets
from aclmoments.workflow_config import ConfigError, load_cases, validate_config
from snakemake.exceptions import WorkflowError

SCHEMAS = Path(workflow.basedir) / "workflow" / "schemas"
SCRIPTS = Path(workflow.basedir) / "workflow" / "scripts"

try:
    validate_config(config, SCHEMAS / "config.schema.yaml")
    CASES = load_cases(
        config["cases"],
        SCHEMAS / "cases.schema.yaml",
        preset_dirs=tuple(config["preset_dirs"]),
    )
except ConfigError as exc:
    raise WorkflowError(f"Invalid configuration: {exc}") from None

SIMULATION = config["simulation"]
#: The simulation keys of one case's run (the gain study's grid is not among them).
SIMULATION_RUN = {k: v for k, v in SIMULATION.items() if not k.startswith("sweep_")}
TRUTH_CASES = [c for c in CASES.index if isinstance(CASES.loc[c, "truth_file"], str)]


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


def _plain(value):
    """A cases-sheet cell as a plain Python value (missing as None)."""
    if isinstance(value, float) and value != value:
        return None
    return value.item() if hasattr(value, "item") else value


def case_fields(case, fields):
    """The case id and the listed columns of one case: all a rule may see of its row."""
    return {f: _plain(CASES.loc[case, f]) for f in ("case_id", *fields)}


def case_params(*fields):
    """Params function: :func:`case_fields` of the job's case."""
    return lambda wildcards: case_fields(wildcards.case, fields)


def all_case_fields(cases, *fields):
    return [case_fields(c, fields) for c in cases]


def pose_file(wildcards):
    return CASES.loc[wildcards.case, "pose_file"]


def preset_file(wildcards):
    """The skeleton preset a BVH case is read with (none for CSV cases)."""
    if CASES.loc[wildcards.case, "format"] != "bvh":
        return []
    presets = available_presets(tuple(config["preset_dirs"]))
    return str(presets[CASES.loc[wildcards.case, "skeleton_preset"]])


def smoothing_params(wildcards):
    """The smoothing keys the case's filter reads (the selected method's)."""
    cutoff = _plain(CASES.loc[wildcards.case, "smoothing_cutoff_hz"])
    return used_smoothing_config(config["kinematics"]["smoothing"], cutoff)


def grf_params(wildcards):
    """The ``grf`` keys the case's contact detection and COP method read."""
    own = _plain(CASES.loc[wildcards.case, "cop_method"])
    method = own or config["grf"]["cop_method"]
    drop = {"cop_method"} if own else set()
    if method != "angular_momentum":
        drop.add("min_vertical_force_bw")
    if method != "foot_point":
        drop |= {"cop_start_fraction", "cop_end_fraction"}
    if config["grf"].get("estimator", "consistent") != "consistent":
        drop |= {"consistent_knot_s", "consistent_smoothing"}
    drop.add("ic_peak_window_s")  # read by the tables, not by the dynamics
    return {k: v for k, v in config["grf"].items() if k not in drop}


def per_case(pattern, cases=None):
    return expand(pattern, case=CASES.index if cases is None else cases)


def case_figure(name, caption, category, label):
    """A per-case PNG figure that goes into the report."""
    return report(
        f"results/figures/{{case}}/{name}.png",
        caption=f"../report/{caption}.rst",
        category=category,
        labels={"case": "{case}", "figure": label},
    )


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
        "results/tables/kinematics_summary.md",
        "results/tables/grf_quality.md",
        "results/tables/residuals.md",
        "results/tables/inertia_comparison.md",
        "results/tables/tracking_rms.md",
        "results/tables/sim_vs_id.md",
        "results/figures/fig3_moments.png",
    ]
    if TRUTH_CASES:
        outputs.append("results/tables/accuracy.md")
        outputs += [f"results/figures/input_quality_{g}.png" for g in TRUTH_GROUPS]
    return outputs
