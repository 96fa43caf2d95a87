"""The pins: requirements.txt is the single source; the conda environment must agree."""

import re
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^([A-Za-z0-9_.\-]+)==([^\s;#]+)$")


def pins(lines):
    out = {}
    for line in lines:
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        match = PIN.match(line)
        assert match, f"not an exact pin: {line!r}"
        out[match.group(1).lower().replace("_", "-")] = match.group(2)
    return out


def test_requirements_pin_every_direct_dependency_exactly():
    req = pins((REPO / "requirements.txt").read_text().splitlines())
    for name in (
        "snakemake",
        "numpy",
        "scipy",
        "pandas",
        "pyarrow",
        "matplotlib",
        "mujoco",
        "pin",
        "pyyaml",
        "jsonschema",
        "pytest",
        "ruff",
        "snakefmt",
        "opensim",
        "ezc3d",
    ):
        assert name in req, f"{name} is not pinned in requirements.txt"


def test_conda_environment_has_the_same_pins():
    req = pins((REPO / "requirements.txt").read_text().splitlines())
    env = yaml.safe_load((REPO / "workflow" / "envs" / "aclmoments.yaml").read_text())
    pip_section = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert pins(pip_section) == req
    assert "python=3.11" in env["dependencies"]


def test_every_rule_uses_the_environment_and_has_log_and_benchmark():
    for smk in (REPO / "workflow" / "rules").glob("*.smk"):
        text = smk.read_text()
        for rule in re.split(r"^rule ", text, flags=re.M)[1:]:
            name = rule.split(":")[0]
            for key in ("log:", "benchmark:", "conda:"):
                assert key in rule, f"rule {name} in {smk.name} lacks {key}"


def test_ci_runs_the_readme_test_command_verbatim():
    readme = (REPO / "README.md").read_text()
    ci = (REPO / ".ci" / "run").read_text()
    command = "pip install -r requirements.txt && python -m pytest"
    assert command in readme and command in ci
    assert "pip install -r requirements.txt && snakemake --cores 2" in readme
