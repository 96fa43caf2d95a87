"""Snakemake script of rule docs: the README's results page from the workflow's outputs."""

import shutil
from pathlib import Path

from aclmoments import runlog
from aclmoments.formats.io import write_text_atomic

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
Path(sm.output.fig3).parent.mkdir(parents=True, exist_ok=True)
shutil.copyfile(sm.input.fig3, sm.output.fig3)
shutil.copyfile(sm.input.fig3_bands, sm.output.fig3_bands)
shutil.copyfile(sm.input.quality, sm.output.quality)
parts = [
    "# Results of the shipped cases",
    "",
    "Written by `snakemake --cores 2 docs` from the workflow's own outputs (`results/tables/`"
    " and `results/figures/`); rerun it after a change to refresh this page.",
    "",
    "![Fig. 3](figures/fig3_moments.png)",
    "",
    "Fig. 3 of the inverse-dynamics moments with the 90 % bands of the perturbed re-runs"
    " (`results/tables/peaks_with_intervals.md`; the bands carry the input errors, not the"
    " estimator's systematic ones: see the coverage table below).",
    "",
    "![Fig. 3 with bands](figures/fig3_moments_bands.png)",
    "",
    "Input quality: the plant-and-cut from lab-quality and video-quality input against its truth.",
    "",
    "![input quality](figures/input_quality_lab_cut.png)",
    "",
]
for path in sm.input.tables:
    parts += [f"## {Path(path).stem.replace('_', ' ')}", "", Path(path).read_text(), ""]
write_text_atomic("\n".join(parts), sm.output.results)
