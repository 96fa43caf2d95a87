"""Snakemake script of rule export_opensim: OpenSim .mot/.sto files of one case."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog  # noqa: E402
from aclmoments.comparison import KNEE_ANKLE  # noqa: E402
from aclmoments.io import read_table  # noqa: E402
from aclmoments.opensim_export import export_case  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
kin, _ = read_table(sm.input.kinematics)
grf, _ = read_table(sm.input.grf)
moments, _ = read_table(sm.input.newton_euler)
sim, _ = read_table(sm.input.simulation)
net = ["time_s"] + [f"{coord}_Nm" for coord in KNEE_ANKLE]
export_case(
    Path(sm.output.coordinates).parent,
    case_id=sm.params.case["case_id"],
    kinematics=kin,
    grf=grf,
    moments={"inverse_dynamics": moments, "simulation": sim[net]},
)
