"""Snakemake script of rule inertia_table: de Leva vs Hanavan-style solid inertias."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parents[1] / "src"))  # noqa: F821

from aclmoments import runlog, stages, tables  # noqa: E402

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
rows = [row for path in sm.input for row in stages.inertia_comparison_rows(path)]
tables.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="inertia_comparison",
    caption="Principal moments of inertia about the segment COM (kg m^2): de Leva (1996) and "
    "uniform Hanavan-style solids of the same mass, and their ratio.",
)
