"""Snakemake script of rule simulate: the tracking simulation (simulation.parquet), its
comparison with the inverse dynamics (sim_vs_id.parquet) and the OpenSim exports of one case."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.physics import engines
from aclmoments.pipeline import settings, simulate
from aclmoments.pipeline.tables import StageTable, write_all

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, out = sm.params.case, sm.output
mj, _, cmap = engines.load_model(sm.input.model)
kin, grf = StageTable.from_file(sm.input.kinematics), StageTable.from_file(sm.input.grf)
newton_euler = StageTable.from_file(sm.input.newton_euler)
tables, files = simulate.simulate(
    case, mj, cmap, kin, grf, newton_euler, settings.SimulationSettings.from_params(sm.params)
)
write_all(tables, out, case_id=case["case_id"], code=sm.params.code)
for name, text in files.items():
    io.write_text_atomic(text, Path(out.opensim_coordinates).parent / name)
