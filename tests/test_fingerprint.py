"""Code fingerprints: the modules a rule's script runs, found by parsing, transitively."""

import hashlib
import json
from pathlib import Path

import pytest

from aclmoments import fingerprint as fp

SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"


def test_imports_found_anywhere_and_resolved_relative_to_the_module():
    source = (
        "import numpy\n"
        "from .. import conventions as cv\n"
        "from ..physics.engines import CoordinateMap\n"
        "def f():\n"
        "    from .figures import STICK_LINES\n"
        "    import aclmoments.formats.io\n"
    )
    found = fp.imported_modules(source, "aclmoments.outputs.render")
    assert found == {
        "aclmoments",
        "aclmoments.conventions",
        "aclmoments.physics",
        "aclmoments.physics.engines",
        "aclmoments.outputs",
        "aclmoments.outputs.figures",
        "aclmoments.formats",
        "aclmoments.formats.io",
    }


def test_closure_follows_imports_and_stays_in_the_package():
    closure = fp.module_closure("aclmoments.physics.simulation")
    expected = {
        "aclmoments.physics.simulation",
        "aclmoments.physics.engines",
        "aclmoments.estimation.smoothing",
    }
    assert expected <= set(closure)
    assert "aclmoments.outputs.figures" not in closure
    assert "aclmoments.conventions" in fp.module_closure("aclmoments.outputs.figures")


def test_scripts_see_only_what_they_import():
    figures = fp.module_closure(*fp.script_modules(SCRIPTS / "case_figures.py"))
    simulate = fp.module_closure(*fp.script_modules(SCRIPTS / "simulate.py"))
    assert "aclmoments.outputs.figures" in figures and "aclmoments.outputs.figures" not in simulate
    assert fp.script_fingerprint(SCRIPTS / "simulate.py") != fp.script_fingerprint(
        SCRIPTS / "case_figures.py"
    )


def test_data_files_named_by_a_module_are_part_of_its_fingerprint():
    anthropometry = fp.PACKAGE_DIR / "physics" / "anthropometry.py"
    files = fp._data_files(anthropometry.read_text(), anthropometry)
    assert [p.name for p in files] == ["de_leva_1996.csv"]
    pose = fp.PACKAGE_DIR / "formats" / "pose.py"
    assert {p.parent.name for p in fp._data_files(pose.read_text(), pose)} == {"presets"}


def test_unknown_module_is_an_error():
    with pytest.raises(ModuleNotFoundError):
        fp.module_closure("aclmoments.no_such_module")


@pytest.mark.parametrize(
    "script", ["validation_truth.py", "kinematics.py", "simulate.py", "case_figures.py"]
)
def test_the_load_estimator_is_outside_the_code_of_the_truth_kinematics_and_figures(script):
    # A change of the GRF estimator (aclmoments.estimation.grf) reruns the dynamics and what reads
    # its
    # outputs, never the truth generator (whose new pose files would rerun every kinematics
    # job), the kinematics or the simulation by their code.
    closure = fp.module_closure(*fp.script_modules(SCRIPTS / script))
    assert "aclmoments.estimation.grf" not in closure


def test_the_calibration_is_outside_the_code_of_the_uncertainty_draws():
    # The draws are the expensive part of the bands; the calibrated band and its check are
    # made from their results and the shipped error curves, so they may change alone.
    draws = fp.module_closure(*fp.script_modules(SCRIPTS / "uncertainty_draws.py"))
    assert "aclmoments.studies.calibration" not in draws
    assert "aclmoments.studies.calibration" in fp.module_closure(
        *fp.script_modules(SCRIPTS / "calibration_check.py")
    )


@pytest.mark.parametrize("script", ["kinematics.py", "dynamics.py", "uncertainty_draws.py"])
def test_the_per_case_jobs_start_without_scipy(script):
    # SciPy's subpackages cost a job about a second of start-up each; the per-case numeric
    # jobs import them only inside the functions that need them.
    import subprocess
    import sys

    modules = sorted(fp.script_modules(SCRIPTS / script))
    code = (
        "import importlib, sys\n"
        f"for m in {modules!r}: importlib.import_module(m)\n"
        "print(sorted(m for m in sys.modules if m.startswith('scipy')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def test_parse_cache_is_keyed_by_content_and_kept_on_disk(tmp_path):
    path = tmp_path / "parse_cache.json"
    source, module = "from .figures import STICK_LINES\n", "aclmoments.outputs.render"
    cache = fp.ParseCache(path)
    names = cache.names(_sha(source), source, module, False)
    assert names == fp.import_names(source, module) and cache.misses == 1
    assert "aclmoments.outputs.figures" in names
    cache.save()
    again = fp.ParseCache(path)
    assert again.names(_sha(source), source, module, False) == names and again.misses == 0
    # An edited source is another key: parsed again, its new import found.
    edited = source + "import aclmoments.formats.io\n"
    assert "aclmoments.formats.io" in again.names(_sha(edited), edited, module, False)
    assert again.misses == 1
    # The same source as another module resolves its relative imports there.
    other = again.names(_sha(source), source, "aclmoments.studies.benchmark", False)
    assert "aclmoments.studies.figures" in other and again.misses == 2
    # Written by another version of this module, or unreadable: dropped whole.
    path.write_text(json.dumps({"version": "other", "imports": {"k": ["aclmoments"]}}))
    assert fp.ParseCache(path).entries == {}
    path.write_text("{not json")
    assert fp.ParseCache(path).entries == {}


def test_script_fingerprints_from_a_warm_cache_equal_those_from_parsing(tmp_path):
    path = tmp_path / "aclmoments" / "parse_cache.json"
    scripts = sorted(SCRIPTS.glob("*.py"))
    try:
        cold = fp.use_parse_cache(path)
        first = [fp.script_fingerprint(s) for s in scripts]
        assert cold.misses > len(scripts) and path.is_file()
        warm = fp.use_parse_cache(path)
        assert [fp.script_fingerprint(s) for s in scripts] == first and warm.misses == 0
    finally:
        fp.use_parse_cache(None)
