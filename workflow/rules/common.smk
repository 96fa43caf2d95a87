import sys
from pathlib import Path

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from aclmoments.workflow_config import (
    ConfigError,
    load_cases,
    package_fingerprint,
    validate_config,
)  # noqa: E402
from snakemake.exceptions import WorkflowError  # noqa: E402

SCHEMAS = Path(workflow.basedir) / "workflow" / "schemas"
SIMULATION = config["simulation"]
# Changes of the package's numerics rerun the rules that use them.
CODE = package_fingerprint()

try:
    validate_config(config, SCHEMAS / "config.schema.yaml")
    CASES = load_cases(
        config["cases"],
        SCHEMAS / "cases.schema.yaml",
        preset_dirs=tuple(config["preset_dirs"]),
    )
except ConfigError as exc:
    raise WorkflowError(f"Invalid configuration: {exc}") from None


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


def case_record(case):
    """The row of the cases sheet for ``case`` as a plain dict (missing values as None)."""
    row = CASES.loc[case].to_dict()
    return {k: (None if isinstance(v, float) and v != v else v) for k, v in row.items()}


def case_param(wildcards):
    return case_record(wildcards.case)


def pose_file(wildcards):
    return CASES.loc[wildcards.case, "pose_file"]


def all_outputs(wildcards):
    outputs = []
    for case in CASES.index:
        outputs += [
            f"results/{case}/pose.parquet",
            f"results/{case}/kinematics.parquet",
            f"results/figures/{case}/knee_ankle_angles.png",
            f"results/figures/{case}/knee_ankle_angles.svg",
            f"results/{case}/anthropometry.parquet",
            f"results/{case}/model.xml",
            f"results/{case}/com.parquet",
            f"results/figures/{case}/stick_figure.png",
            f"results/{case}/grf.parquet",
            f"results/figures/{case}/grf.png",
            f"results/{case}/newton_euler.parquet",
            f"results/{case}/opensim/coordinates.mot",
            f"results/figures/{case}/model_frames.png",
            f"results/{case}/simulation.parquet",
            f"results/figures/{case}/fig2_knee_sim_vs_id.png",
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
    if CASES["truth_file"].notna().any():
        outputs.append("results/tables/accuracy.md")
        outputs += [f"results/figures/input_quality_{g}.png" for g in TRUTH_GROUPS]
    return outputs
