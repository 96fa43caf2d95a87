"""The one-chain library: ``run_case`` against the workflow's files, the moments recomputed from
the published outputs alone by an independent MuJoCo inverse dynamics, the rules' params against
what the stage scripts read, and the config file against the schema's defaults."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd
import pytest
import yaml

from aclmoments.formats.io import read_table
from aclmoments.pipeline import settings as st
from aclmoments.pipeline.tables import StageTable

REPO = Path(__file__).resolve().parents[1]

#: Foot body of each side in the MJCF (the loads act on these).
FOOT_BODIES = {"left": "left_foot", "right": "right_foot"}


def recomputed_moments(case_dir: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The hinges' generalised forces of a case from ``model.xml``, ``kinematics.parquet`` and
    ``applied_loads.parquet`` alone, by MuJoCo's ``mj_inverse`` (the joints found by name,
    each foot's force applied at its COP with ``mj_applyFT``, the free moment as a pure torque
    about the vertical): tau = qfrc_inverse - J^T f. Returns (recomputed, newton_euler)."""
    mj = mujoco.MjModel.from_xml_path(str(case_dir / "model.xml"))
    kin, _ = read_table(case_dir / "kinematics.parquet")
    loads, _ = read_table(case_dir / "applied_loads.parquet")
    ne, _ = read_table(case_dir / "newton_euler.parquet")
    assert np.array_equal(kin["time_s"].to_numpy(), loads["time_s"].to_numpy())
    data = mujoco.MjData(mj)
    names = [mj.joint(j).name for j in range(mj.njnt)]
    unit = {n: "m" if n in ("pelvis_x", "pelvis_y", "pelvis_z") else "rad" for n in names}
    adr = [int(mj.jnt_qposadr[j]) for j in range(mj.njnt)]
    q = np.column_stack([kin[f"{n}_{unit[n]}"] for n in names])
    v = np.column_stack([kin[f"{n}_{unit[n]}_s"] for n in names])
    a = np.column_stack([kin[f"{n}_{unit[n]}_s2"] for n in names])
    feet = {s: int(mj.body(b).id) for s, b in FOOT_BODIES.items()}
    out = np.empty((len(kin), mj.njnt))
    external = np.zeros(mj.nv)
    wrench = {
        side: (
            loads[[f"{side}_grf_{ax}_N" for ax in "xyz"]].to_numpy(float),
            loads[[f"{side}_cop_{ax}_m" for ax in "xyz"]].to_numpy(float),
            np.outer(loads[f"{side}_free_moment_Nm"].to_numpy(float), [0.0, 0.0, 1.0]),
        )
        for side in feet
    }
    for k in range(len(kin)):
        data.qpos[adr], data.qvel[adr], data.qacc[adr] = q[k], v[k], a[k]
        mujoco.mj_inverse(mj, data)
        external[:] = 0.0
        for side, body in feet.items():
            force, cop, torque = (x[k] for x in wrench[side])
            mujoco.mj_applyFT(mj, data, force, torque, cop, body, external)
        out[k] = (data.qfrc_inverse - external)[adr]
    return pd.DataFrame(out, columns=[f"{n}_Nm" for n in names]), ne


def worst_relative_difference(a: pd.DataFrame, b: pd.DataFrame) -> float:
    """Largest |a - b| of any column over that column's largest |b| (1 N m at least)."""
    worst = 0.0
    for col in a.columns:
        x, y = a[col].to_numpy(float), b[col].to_numpy(float)
        worst = max(worst, float(np.max(np.abs(x - y)) / max(np.max(np.abs(y)), 1.0)))
    return worst


def built_cases(repo: Path) -> list[str]:
    return sorted(p.parent.name for p in (repo / "results").glob("*/applied_loads.parquet"))


def test_moments_recompute_from_the_published_outputs_alone(built):
    """Every built case: the joint moments of newton_euler.parquet from model.xml,
    kinematics.parquet and applied_loads.parquet by MuJoCo within 1e-6 of their scale."""
    cases = built_cases(built)
    assert "cmu_127_13" in cases
    for case in cases:
        tau, ne = recomputed_moments(built / "results" / case)
        # The joints' hinges (the root's six coordinates are published as a world wrench).
        cols = [c for c in tau.columns if c in ne]
        assert len(cols) == 15 * 3 and "right_knee_valgus_Nm" in cols, cols
        worst = worst_relative_difference(tau[cols], ne[cols])
        assert worst < 1e-6, f"{case}: recomputed moments differ by {worst:.3g} of their scale"


def test_the_applied_loads_are_the_grf_at_the_kinematics_bandwidth(built):
    """applied_loads.parquet is grf.parquet brought to the kinematics' bandwidth (what the
    simulation applies too: pipeline.tables.applied_loads)."""
    from aclmoments.pipeline.tables import applied_loads

    case = built / "results" / "cmu_127_13"
    published, _ = read_table(case / "applied_loads.parquet")
    again = applied_loads(StageTable.from_file(case / "grf.parquet"))
    for col in published.columns:
        np.testing.assert_allclose(again[col].to_numpy(float), published[col].to_numpy(float),
                                   rtol=0, atol=1e-9)  # fmt: skip


RUN_CASE_CHECK = """
import sys
import numpy as np
from aclmoments import run_case
from aclmoments.formats.io import read_table
worst = {}
for case in sys.argv[1:]:
    result = run_case(case, config="config/config.yaml")
    for name, table in result.tables.items():
        ref, _ = read_table(f"results/{case}/{name}.parquet")
        assert list(ref.columns) == list(table.columns), (case, name)
        assert len(ref) == len(table), (case, name)
        w = 0.0
        for col in ref.columns:
            x, y = table[col].to_numpy(), ref[col].to_numpy()
            if x.dtype.kind == "f":
                assert np.array_equal(np.isnan(x), np.isnan(y)), (case, name, col)
                scale = max(float(np.nanmax(np.abs(y), initial=0.0)), 1e-300)
                w = max(w, float(np.nanmax(np.abs(x - y), initial=0.0)) / scale)
            else:
                assert (x == y).all(), (case, name, col)
        worst[f"{case}/{name}"] = w
print(repr(worst))
"""


def test_run_case_equals_the_workflow_outputs(built):
    """run_case of the built cases (the sample case; the measured-force case where built)
    equals every Parquet output of its jobs, column by column, to 1e-12 of the column's scale.
    Single-threaded BLAS, as in the workflow's jobs (a threaded BLAS sums in another order)."""
    cases = [c for c in ("cmu_127_13", "bmc_running") if c in built_cases(built)]
    env = {**os.environ, "PYTHONPATH": str(built / "src"), "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}  # fmt: skip
    proc = subprocess.run([sys.executable, "-c", RUN_CASE_CHECK, *cases], cwd=built, env=env,
                          capture_output=True, text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    worst = ast.literal_eval(proc.stdout.strip().splitlines()[-1])
    names = {k.split("/")[1] for k in worst}
    assert {"pose", "kinematics", "com", "grf", "newton_euler", "applied_loads"} <= names
    assert {"simulation", "sim_vs_id", "anthropometry"} <= names
    bad = {k: w for k, w in worst.items() if w > 1e-12}
    assert not bad, bad


# --------------------------------------------------------------------------------------------
# One source of parameters and defaults
# --------------------------------------------------------------------------------------------


def _script_params(script: Path) -> set[str]:
    """The ``sm.params`` keys a workflow script reads (attribute or ``get``) and those it
    hands on as ``sm.params`` to a settings object's ``from_params``."""
    tree = ast.parse(script.read_text())
    keys = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Attribute):
            if node.value.attr == "params" and node.attr != "get":
                keys.add(node.attr)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            owner = node.func.value
            if (node.func.attr == "get" and isinstance(owner, ast.Attribute)
                    and owner.attr == "params" and node.args):  # fmt: skip
                keys.add(node.args[0].value)
    return keys


def _from_params_keys(cls) -> set[str]:
    """The keys a settings class's ``from_params`` reads (subscripts and ``get``)."""
    import inspect
    import textwrap

    tree = ast.parse(textwrap.dedent(inspect.getsource(cls.from_params)))
    keys = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name):
            if node.value.id == "params" and isinstance(node.slice, ast.Constant):
                keys.add(node.slice.value)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            if node.func.attr == "get" and getattr(node.func.value, "id", "") == "params":
                keys.add(node.args[0].value)
    return keys


STAGE_SCRIPTS = {
    "kinematics": ("kinematics.py", (st.ImportSettings, st.KinematicsSettings)),
    "dynamics": ("dynamics.py", (st.BodySettings, st.LoadSettings, st.DynamicsSettings)),
    "simulate": ("simulate.py", (st.SimulationSettings,)),
}


@pytest.mark.parametrize("rule", sorted(STAGE_SCRIPTS))
def test_a_stage_reads_only_what_its_rule_passes(rule):
    """Every key the rule's script and its settings objects read is one its params carry
    (:func:`aclmoments.pipeline.settings.rule_params`, which the rule's ``params`` are), for
    a case with and one without a measured force."""
    script, classes = STAGE_SCRIPTS[rule]
    read = _script_params(REPO / "workflow" / "scripts" / script) - {"code"}
    for cls in classes:
        read |= _from_params_keys(cls)
    optional = {"measured"}  # read with params.get: only cases with a measured force have it
    config = _validated_config()
    from aclmoments.workflow_config import load_cases

    cases = load_cases(REPO / config["cases"], REPO / "workflow" / "schemas" / "cases.schema.yaml",
                       base_dir=REPO)  # fmt: skip
    for case in ("cmu_127_13", "bmc_running"):
        passed = set(st.rule_params(config, cases.loc[case])[rule])
        missing = read - passed - optional
        assert not missing, f"rule {rule}, case {case}: reads {sorted(missing)} it is not passed"
        unused = passed - read - {"case"}
        assert not unused, f"rule {rule}, case {case}: passed {sorted(unused)} nobody reads"


def _validated_config() -> dict:
    from aclmoments.workflow_config import validate_config

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    return validate_config(config, REPO / "workflow" / "schemas" / "config.schema.yaml")


def test_rules_take_their_params_from_the_stage_settings():
    """The stage rules' params are built by aclmoments.pipeline.settings (stage_params), not
    by hand-kept key lists."""
    for rules in ("kinematics.smk", "dynamics.smk", "simulation.smk"):
        text = (REPO / "workflow" / "rules" / rules).read_text()
        block = text.split("params:")[1].split("script:")[0]
        lines = [ln.strip() for ln in block.splitlines() if "=" in ln]
        assert lines and all(ln.startswith("code=") or "stage_params(" in ln for ln in lines), (
            rules,
            lines,
        )


def _leaves(config: dict, schema: dict, path: str = ""):
    props = schema.get("properties", {})
    for key, value in config.items():
        sub = props.get(key)
        assert sub is not None, f"config/config.yaml: {path}{key} is not in the schema"
        if isinstance(value, dict) and "properties" in sub:
            yield from _leaves(value, sub, f"{path}{key}.")
        else:
            yield f"{path}{key}", value, sub


def test_config_file_and_schema_defaults_cannot_drift():
    """Every value config/config.yaml sets is the schema's default for that key, so the
    shipped config and a config that leaves a key out run the same."""
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    for key, value, sub in _leaves(config, schema):
        assert "default" in sub, f"{key}: the schema gives no default"
        assert sub["default"] == value, f"{key}: config.yaml {value!r}, schema {sub['default']!r}"


def test_a_row_given_as_a_dict_runs_as_the_sheet_row():
    """run_case of the sheet's row of a case, given as a dict, equals run_case of its id; a
    row naming a missing file is refused with the column and the path."""
    from aclmoments.pipeline.case import run_case
    from aclmoments.workflow_config import ConfigError

    row = {"case_id": "copy", "pose_file": "data/raw/L2/L2.bvh", "format": "bvh",
           "skeleton_preset": "aclmoments", "metres_per_unit": 0.01, "up_axis": "+y",
           "frame_rate_hz": 50.0, "body_mass_kg": 67.0, "height_m": 1.75, "sex": "male",
           "injured_side": "right", "ic_time_s": 0.12, "quality": "video",
           "smoothing_cutoff_hz": 6.0}  # fmt: skip
    config = REPO / "config" / "config.yaml"
    mine = run_case(row, config=config, base_dir=REPO, simulate=False)
    sheet = run_case("L2", config=config, base_dir=REPO, simulate=False)
    for name in ("kinematics", "grf", "newton_euler"):
        pd.testing.assert_frame_equal(mine.tables[name], sheet.tables[name], check_exact=True)
    with pytest.raises(ConfigError, match="column 'pose_file': no such file"):
        run_case({**row, "pose_file": "data/raw/none.bvh"}, config=config, base_dir=REPO)


def _documented_defaults() -> dict[str, str]:
    """config/README.md's config table: key -> the default column's text."""
    text = (REPO / "config" / "README.md").read_text()
    section = text.split("## `config/config.yaml`", 1)[1].split("\n## ", 1)[0]
    out = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4 and cells[0].startswith("`") and cells[0].endswith("`"):
            keys = [k.strip().strip("`") for k in cells[0].split(",")]
            # A row of several keys states their defaults together: only the keys are checked.
            for key in keys:
                out[key] = cells[2] if len(keys) == 1 else ""
    return out


def _schema_default(schema: dict, key: str):
    node = schema
    for part in key.split("."):
        node = node["properties"][part]
    return node.get("default", "<none>")


def test_config_readme_documents_the_schema_defaults():
    """Every key config/README.md documents exists in the schema, and a default it states
    (a number, a word or a list; prose is left alone) is the schema's."""
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    documented = _documented_defaults()
    assert len(documented) > 40
    checked = 0
    for key, text in documented.items():
        default = _schema_default(schema, key)
        assert default != "<none>" or text in ("", "required"), f"{key}: no schema default"
        if not text:
            continue
        try:
            value = yaml.safe_load(text.replace("`", ""))
        except yaml.YAMLError:
            continue
        if isinstance(value, (int, float, bool, list)) or value is None:
            if isinstance(value, (int, float)) and isinstance(default, (int, float)):
                assert float(value) == pytest.approx(float(default)), key
            else:
                assert value == default, f"{key}: README {value!r}, schema {default!r}"
            checked += 1
        elif isinstance(value, str) and " " not in value and isinstance(default, str):
            assert value == default, f"{key}: README {value!r}, schema {default!r}"
            checked += 1
    assert checked > 30, checked
