"""Snakemake script of rule case_figures: every figure of one case in one job."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering; before MuJoCo is imported

from aclmoments import engines, figures, io, render, runlog  # noqa: E402
from aclmoments.com import state_arrays  # noqa: E402
from aclmoments.conventions import moment_tag  # noqa: E402
from aclmoments.sole import sole_trajectories  # noqa: E402

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, out = sm.params.case, sm.output
side, name = case["injured_side"], figures.display_name(case["case_id"], case["source"])
pose, _ = io.read_table(sm.input.pose)
kin, _ = io.read_table(sm.input.kinematics)
com, _ = io.read_table(sm.input.com)
grf, grf_meta = io.read_table(sm.input.grf)
sim, _ = io.read_table(sm.input.simulation)
ne, ne_meta = io.read_table(sm.input.newton_euler)
convention, frame = ne_meta["moment_convention"], ne_meta["moment_frame"]
named = dict(suffix=f"_{moment_tag(convention)}_Nm", convention=convention, frame=frame)
diagnostics = grf_meta["diagnostics"]
qc_table, _ = io.read_table(sm.input.qc)
failed = qc_table.loc[qc_table["status"] == "fail", "gate"].tolist()  # marked on every figure
ic = diagnostics.get("ic_time_s")  # given in the cases sheet, or detected
mj, _, cmap = engines.load_model(sm.input.model)
q, _, _ = state_arrays(kin)
time_s = kin["time_s"].to_numpy()


def save(figure, *paths):
    io.save_figure(figures.mark_failed_gates(figure, failed), *paths)


fig = figures.plot_knee_ankle_angles(pose, kin, side=side, case_id=name, ic_time_s=ic)
save(fig, out.angles_png, out.angles_svg)
times, labels = figures.figure_instants(time_s, case["ic_time_s"])
sites = engines.sites_at(mj, cmap, time_s, q, times)
fig = figures.plot_stick_figures(sites, times, labels, com, case_id=name, injured_side=side)
save(fig, out.stick_png, out.stick_svg)
fig = figures.plot_grf(grf, case_id=name, injured_side=side, body_mass_kg=grf_meta["body_mass_kg"])
save(fig, out.grf_png, out.grf_svg)
sole, feet, _ = sole_trajectories(mj, cmap, q)
pos, rot = feet[side]
sole_local = {p: rot[0].T @ (xyz[0] - pos[0]) for p, xyz in sole[side].items()}
fig = figures.plot_cop_on_foot(grf, pos, rot, sole_local, case_id=name, injured_side=side)
save(fig, out.cop_png, out.cop_svg)
fig, how = render.model_frames_figure(
    mj, cmap, kin, grf, diagnostics, case_id=name, injured_side=side
)
log.info("case %s: model frames drawn with %s", case["case_id"], how)
save(fig, out.frames_png)
fig2, six = figures.plot_sim_vs_id(sim, ne, ic, side=side, case_name=name, **named)
save(fig2, out.fig2_png, out.fig2_svg)
save(six, out.six_png, out.six_svg)
fig = figures.plot_overview(kin, grf, sim, ne, ic_time_s=ic, side=side, case_id=name, **named)
save(fig, out.overview_png, out.overview_svg)
bands, bands_meta = io.read_table(sm.input.bands)
fig = figures.plot_overview_bands(
    bands,
    side=side,
    case_id=case["case_id"],
    tag=moment_tag(bands_meta["moment_convention"]),
    convention=bands_meta["moment_convention"],
    frame=bands_meta["moment_frame"],
)
save(fig, out.bands_png, out.bands_svg)
