"""Snakemake script of rule export_opensim: OpenSim .mot/.sto files of one case."""

from pathlib import Path

from aclmoments import io, runlog
from aclmoments.comparison import KNEE_ANKLE
from aclmoments.opensim_export import case_storage_files

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
kin, _ = io.read_table(sm.input.kinematics)
grf, _ = io.read_table(sm.input.grf)
moments, _ = io.read_table(sm.input.newton_euler)
sim, _ = io.read_table(sm.input.simulation)
net = ["time_s"] + [f"{coord}_Nm" for coord in KNEE_ANKLE]
files = case_storage_files(
    case_id=sm.params.case["case_id"],
    kinematics=kin,
    grf=grf,
    moments={"inverse_dynamics": moments, "simulation": sim[net]},
)
out_dir = Path(sm.output.coordinates).parent
for name, text in files.items():
    io.write_text_atomic(text, out_dir / name)
