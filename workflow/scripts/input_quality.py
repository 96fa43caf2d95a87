"""Snakemake script of rule input_quality: lab against video quality against the truth."""

from pathlib import Path

from aclmoments import figures, io, runlog, tables
from aclmoments.accuracy import truth_ic_time_s
from aclmoments.comparison import input_quality_rows
from aclmoments.conventions import moment_tag, publish_moments

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
truth, _ = io.read_table(sm.input.truth)
first = sm.params.cases[0]
side = first["injured_side"]
ic = truth_ic_time_s(truth, side)
rows, curves = [], {}
for case, path in zip(sm.params.cases, sm.input.simulation, strict=True):
    sim, meta = io.read_table(path)
    convention, frame = meta["moment_convention"], meta["moment_frame"]
    curves[case["case_id"]] = (sim["time_s"].to_numpy() - ic, sim)
    # The truth's generalised forces in the same convention and frame as the estimate.
    published = publish_moments(
        truth,
        (f"{side}_knee", f"{side}_ankle"),
        convention=convention,
        frame=frame,
        angles=truth,
        body_mass_kg=float(case["body_mass_kg"]),
        height_m=float(case["height_m"]),
    )
    truth_published = truth[["time_s"]].join(published)
    suffix = f"_{moment_tag(convention)}_Nm"
    rows += input_quality_rows(case["case_id"], sim, truth_published, ic, side, suffix=suffix)
curves = {"truth": (truth["time_s"].to_numpy() - ic, truth_published), **curves}
fig = figures.plot_input_quality(curves, side, suffix=suffix, convention=convention, frame=frame)
io.save_figure(fig, sm.output.png, sm.output.svg)
io.write_table_set(
    rows,
    Path(sm.output.table).with_suffix(""),
    stage="input_quality",
    caption=tables.CAPTIONS["input_quality"],
    code=sm.params.code,
)
