"""``run_case``: one case's chain in memory, as the workflow's jobs run it on files.

>>> from aclmoments import run_case
>>> result = run_case("cmu_127_13", config="config/config.yaml")   # doctest: +SKIP
>>> result.tables["newton_euler"]["right_knee_valgus_ext_Nm"].max()  # doctest: +SKIP

The case's row comes from the config's cases sheet (or is given as a dict, completed with the
sheet schema's defaults); each stage reads the parameters that its rule is given
(:func:`aclmoments.pipeline.settings.rule_params`), so the tables equal the workflow's Parquet
outputs of that case.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
import yaml

from . import settings as st
from .body import Body, body_model, case_body_mass_kg
from .body import com as com_stage
from .dynamics import inverse_dynamics
from .importing import import_pose, kinematics
from .loads import loads as loads_stage
from .loads import read_force
from .simulate import simulate as simulate_case
from .tables import StageTable


@dataclass(frozen=True, eq=False)
class CaseResult:
    """The outputs of one case: ``tables`` (stage output name -> the DataFrame its Parquet
    file holds: ``pose``, ``kinematics``, ``anthropometry``, ``com``, ``grf``,
    ``newton_euler``, ``applied_loads``, ``simulation``, ``sim_vs_id``, and for a case with a
    measured force ``grf_estimated`` and ``newton_euler_estimated``), the same with their
    metadata (``stage_tables``), the body model (``body``: MJCF texts, engines' models), the
    OpenSim export texts and the parameters of each rule (``params``)."""

    case_id: str
    row: dict
    stage_tables: dict[str, StageTable]
    body: Body
    opensim_files: dict[str, str] = field(default_factory=dict)
    params: dict = field(default_factory=dict)

    @property
    def tables(self) -> dict[str, pd.DataFrame]:
        return {name: table.data for name, table in self.stage_tables.items()}


def _repository(config_path: Path | None) -> Path:
    """The directory the workflow runs in: the current one when it holds the workflow, else
    the parent of the config file's ``config/`` directory."""
    cwd = Path.cwd()
    if (cwd / "workflow" / "schemas").is_dir() or config_path is None:
        return cwd
    return config_path.resolve().parent.parent


def load_config(config: str | Path | dict, base_dir: Path) -> dict:
    """The config (a YAML file or a dict), validated against the workflow's schema with its
    defaults filled in (a copy: a given dict is not changed)."""
    from ..workflow_config import validate_config

    if isinstance(config, dict):
        data = yaml.safe_load(yaml.safe_dump(config))
    else:
        data = yaml.safe_load(Path(config).read_text())
    return validate_config(data, base_dir / "workflow" / "schemas" / "config.schema.yaml")


def case_row(case: str | dict, config: dict, base_dir: Path) -> dict:
    """The case's row: looked up in the config's cases sheet by id, or a dict completed
    with the sheet schema's defaults (missing columns as None)."""
    from ..workflow_config import complete_case_row, load_cases

    schema = base_dir / "workflow" / "schemas" / "cases.schema.yaml"
    presets = tuple(str(base_dir / d) for d in config["preset_dirs"])
    if isinstance(case, dict):
        return complete_case_row(case, schema, base_dir=base_dir, preset_dirs=presets)
    cases = load_cases(base_dir / config["cases"], schema, base_dir=base_dir, preset_dirs=presets)
    if case not in cases.index:
        raise KeyError(f"case {case!r} is not in {config['cases']}; cases: {list(cases.index)}")
    return {k: st.plain(v) for k, v in cases.loc[case].items()}


def run_case(
    case: str | dict,
    config: str | Path | dict = "config/config.yaml",
    *,
    base_dir: str | Path | None = None,
    simulate: bool = True,
) -> CaseResult:
    """Run one case's chain in memory: import, kinematics, body model, COM, loads (the
    estimate, or the measured force with the estimate beside it), inverse dynamics and, with
    ``simulate``, the tracking simulation.

    ``case``: a case id of the config's cases sheet, or a row as a dict (the sheet's
    columns; paths relative to ``base_dir``). ``config``: the workflow's config file (or a
    dict), validated with the schema's defaults. ``base_dir``: the directory the workflow
    runs in (default: the current directory if it holds the workflow, else the config file's
    repository).
    """
    config_path = None if isinstance(config, dict) else Path(config)
    base = Path(base_dir) if base_dir is not None else _repository(config_path)
    if config_path is not None and not config_path.is_absolute() and not config_path.exists():
        config_path = base / config_path
    cfg = load_config(config if config_path is None else config_path, base)
    row = case_row(case, cfg, base)
    params = st.rule_params(cfg, row)
    kp, dp, sp = params["kinematics"], params["dynamics"], params["simulate"]
    cid = row["case_id"]

    files = {"pose_file": row["pose_file"]}
    if row["format"] == "opensim":
        files["model_file"] = row["model_file"]
    imports = st.ImportSettings(
        tuple(str(base / d) for d in kp["preset_dirs"]),
        float(kp["fold_warn_m"]),
        kp["gates"],
        kp.get("keypoints"),
    )
    pose = import_pose(kp["case"], files, imports, base_dir=str(base))
    kin = kinematics(pose, kp["case"], st.KinematicsSettings.from_params(kp))

    case = dp["case"]
    mass = case_body_mass_kg(case, pose)
    skeleton = kin.meta.get("skeleton") or {}
    body = body_model(case, skeleton, mass, st.BodySettings.from_params(dp))
    com = com_stage(body, kin)
    load_settings = st.LoadSettings.from_params(dp)
    dynamics = st.DynamicsSettings.from_params(dp)
    measured = None
    if load_settings.measured:
        force = {"force_file": row["force_file"], "external_loads_file": row["external_loads_file"]}
        measured = read_force(case, force, body, kin, load_settings, base_dir=str(base))
    loads = loads_stage(case, body, kin, com, pose, load_settings, dynamics, measured=measured)
    tables = {"pose": pose, "kinematics": kin, "anthropometry": body.anthropometry,
              "com": loads.com, "grf": loads.grf, **loads.estimated}  # fmt: skip
    tables.update(inverse_dynamics(case, body, kin, com, loads, dynamics, mass))
    opensim = {}
    if simulate:
        sim_tables, opensim = simulate_case(
            sp["case"], body.mj, body.cmap, kin, loads.grf, tables["newton_euler"],
            st.SimulationSettings.from_params(sp),
        )  # fmt: skip
        tables.update(sim_tables)
    return CaseResult(cid, row, tables, body, opensim, params)
