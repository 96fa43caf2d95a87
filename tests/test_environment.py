"""The pins and the install: requirements.txt holds the runtime pins, the rules' conda
environment the same and nothing else, requirements-dev.txt adds the test and lint tools, and
CI runs the README's commands."""

import re
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^([A-Za-z0-9_.\-]+)==([^\s;#]+)$")
RUNTIME = (
    "snakemake",
    "numpy",
    "scipy",
    "pandas",
    "pyarrow",
    "matplotlib",
    "mujoco",
    "pin",
    "opensim",
    "ezc3d",
    "pyyaml",
    "jsonschema",
)
SLURM = ("snakemake-executor-plugin-slurm", "snakemake-executor-plugin-slurm-jobstep")
TOOLS = ("pytest", "ruff", "snakefmt")
INSTALL = "pip install -e . -r requirements.txt"
TEST_COMMAND = "pip install -e . -r requirements-dev.txt && python -m pytest"


def pins(lines, includes=()):
    out = {}
    for line in lines:
        line = line.strip()
        if not line or line.startswith("#") or line.startswith("-r ") and line in includes:
            continue
        match = PIN.match(line)
        assert match, f"not an exact pin: {line!r}"
        out[match.group(1).lower().replace("_", "-")] = match.group(2)
    return out


def runtime_pins():
    return pins((REPO / "requirements.txt").read_text().splitlines())


def test_requirements_pin_every_direct_dependency_exactly():
    runtime = runtime_pins()
    for name in RUNTIME:
        assert name in runtime, f"{name} is not pinned in requirements.txt"


def test_slurm_and_dev_requirements_add_to_the_runtime_pins():
    slurm_lines = (REPO / "requirements-slurm.txt").read_text().splitlines()
    assert "-r requirements.txt" in slurm_lines
    slurm = pins(slurm_lines, includes=("-r requirements.txt",))
    assert set(slurm) == set(SLURM)
    lines = (REPO / "requirements-dev.txt").read_text().splitlines()
    assert "-r requirements-slurm.txt" in lines
    dev = pins(lines, includes=("-r requirements-slurm.txt",))
    for name in TOOLS:
        assert name in dev, f"{name} is not pinned in requirements-dev.txt"
    assert not set(dev) & (set(runtime_pins()) | set(slurm)), "a pin is in two files"
    for name in (*SLURM, *TOOLS):
        assert name not in runtime_pins(), f"{name} is not a need of the rules"


def test_conda_environment_has_the_runtime_pins_only():
    env = yaml.safe_load((REPO / "workflow" / "envs" / "aclmoments.yaml").read_text())
    pip_section = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert pins(pip_section) == runtime_pins()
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
    assert TEST_COMMAND in readme and TEST_COMMAND in ci
    assert f"{INSTALL} && snakemake --cores 2" in readme


def test_no_script_touches_sys_path():
    for path in [*(REPO / "workflow").rglob("*.py"), *(REPO / "workflow").rglob("*.smk")]:
        assert "sys.path" not in path.read_text(), f"{path.name} edits sys.path"
