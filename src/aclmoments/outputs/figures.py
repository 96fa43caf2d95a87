"""Figures of the workflow (matplotlib, Agg backend), saved as PNG and SVG."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .. import conventions as cv  # noqa: E402
from ..formats.io import save_figure  # noqa: E402, F401  (figures are saved with io.save_figure)

plt.rcParams.update(
    {
        "font.size": 9,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "svg.hashsalt": "aclmoments",  # deterministic SVG ids
        "svg.fonttype": "none",  # text stays text: editable in a paper, and fast to write
        "savefig.dpi": 150,
    }
)


def display_name(case_id: str, source: str | None = None) -> str:
    """The case id for figures, marked when the case is synthetic (its source says so)."""
    synthetic = str(source or "").lower().startswith("synthetic")
    return f"{case_id} (synthetic)" if synthetic else case_id


def figure_instants(time_s, ic_time_s: float | None) -> tuple[list[float], list[str]]:
    """Instants for per-case pictures: IC - 50 ms, IC, IC + 100 ms (inside the track) when IC
    is known, else the quartiles of the track."""
    t0, t1 = float(time_s[0]), float(time_s[-1])
    if ic_time_s is not None and t0 <= ic_time_s <= t1:
        times = [max(t0, ic_time_s - 0.05), ic_time_s, min(t1, ic_time_s + 0.1)]
        return times, ["IC - 50 ms", "initial contact", "IC + 100 ms"]
    times = [t0 + f * (t1 - t0) for f in (0.25, 0.5, 0.75)]
    return times, ["25 % of track", "50 % of track", "75 % of track"]


def plot_knee_ankle_angles(
    pose: pd.DataFrame,
    kinematics: pd.DataFrame,
    *,
    side: str,
    case_id: str,
    ic_time_s: float | None,
) -> plt.Figure:
    """Knee and ankle angles of one side in degrees: raw import and smoothed, IC marked."""
    fig, axes = plt.subplots(2, 3, figsize=(9, 5), sharex=True, constrained_layout=True)
    for row, joint in enumerate(("knee", "ankle")):
        for col, (coord, _) in enumerate(cv.JOINT_HINGES[f"{side}_{joint}"]):
            ax = axes[row, col]
            ax.plot(
                pose["time_s"],
                np.rad2deg(pose[f"{coord}_rad"]),
                ".",
                ms=2.5,
                color="0.55",
                label="imported",
            )
            ax.plot(
                kinematics["time_s"],
                np.rad2deg(kinematics[f"{coord}_rad"]),
                "-",
                lw=1.3,
                color="C0",
                label="smoothed",
            )
            if ic_time_s is not None:
                ax.axvline(ic_time_s, color="C3", lw=0.9, ls="--", label="initial contact")
            lo, hi = ax.get_ylim()
            if hi - lo < 2.0:  # keep round-off of a locked axis from filling the panel
                mid = 0.5 * (lo + hi)
                ax.set_ylim(mid - 1.0, mid + 1.0)
            axis_name = coord.removeprefix(f"{side}_{joint}_").replace("_", " ")
            ax.set_title(f"{joint} {axis_name} (+)")
            if col == 0:
                ax.set_ylabel("angle (deg)")
            if row == 1:
                ax.set_xlabel("time (s)")
    axes[0, 0].legend(frameon=False, fontsize=8)
    ic = "" if ic_time_s is not None else "; no initial contact found"
    fig.suptitle(f"{case_id}: {side} knee and ankle angles{ic}")
    return fig


#: Lines of the stick figure: pairs of site names of the model.
STICK_LINES = (
    ("pelvis_origin", "lumbar_centre"),
    ("lumbar_centre", "thoracic_centre"),
    ("thoracic_centre", "neck_centre"),
    ("neck_centre", "head_end"),
    *(
        pair
        for side in cv.SIDES
        for pair in (
            ("pelvis_origin", f"{side}_hip_centre"),
            (f"{side}_hip_centre", f"{side}_knee_centre"),
            (f"{side}_knee_centre", f"{side}_ankle_centre"),
            (f"{side}_ankle_centre", f"{side}_heel"),
            (f"{side}_heel", f"{side}_toe"),
            (f"{side}_ankle_centre", f"{side}_toe"),
            ("thoracic_centre", f"{side}_shoulder_centre"),
            (f"{side}_shoulder_centre", f"{side}_elbow_centre"),
            (f"{side}_elbow_centre", f"{side}_wrist_centre"),
            (f"{side}_wrist_centre", f"{side}_hand_end"),
        )
    ),
)


def plot_stick_figures(
    sites: list[dict[str, np.ndarray]],
    times_s: list[float],
    labels: list[str],
    com: pd.DataFrame,
    *,
    case_id: str,
    injured_side: str,
) -> plt.Figure:
    """The model as a 3-D stick figure at a few instants, with the whole-body COM path.

    ``sites``: per instant, site name -> world position (3,) in metres. The injured leg is
    drawn in red, the other in blue; equal axis scales.
    """
    fig = plt.figure(figsize=(12, 4.2), constrained_layout=True)
    path = com[["com_x_m", "com_y_m", "com_z_m"]].to_numpy()
    for i, (frame, t, label) in enumerate(zip(sites, times_s, labels, strict=True)):
        ax = fig.add_subplot(1, len(sites) + 1, i + 1, projection="3d")
        for a, b in STICK_LINES:
            colour = (
                "C3"
                if injured_side in a or injured_side in b
                else "C0"
                if ("left" in a + b or "right" in a + b)
                else "0.2"
            )
            p = np.stack([frame[a], frame[b]])
            ax.plot(p[:, 0], p[:, 1], p[:, 2], "-", color=colour, lw=1.6)
        k = int(np.argmin(np.abs(com["time_s"].to_numpy() - t)))
        ax.scatter(*path[k], color="k", s=18, label="COM")
        points = np.stack(list(frame.values()))
        centre = 0.5 * (points.max(axis=0) + points.min(axis=0))
        half = 0.55 * max(np.ptp(points, axis=0).max(), 1.0)
        inside = np.all(np.abs(path[:, :2] - centre[:2]) <= half, axis=1)
        ax.plot(*np.where(inside[:, None], path, np.nan).T, "-", color="0.6", lw=0.8)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(max(centre[2] - half, -0.05), max(centre[2] - half, -0.05) + 2 * half)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.set_title(f"{label}\nt = {t:.3f} s", fontsize=9)
        ax.view_init(elev=10, azim=-75)
    ax = fig.add_subplot(1, len(sites) + 1, len(sites) + 1)
    ax.plot(com["time_s"], com["com_z_m"], color="k", lw=1.2, label="COM height")
    for t in times_s:
        ax.axvline(t, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("COM height (m)")
    ax.set_title("whole-body COM height")
    fig.suptitle(f"{case_id}: 16-segment model ({injured_side} leg in red) and COM path")
    return fig


def _shade_contacts(ax, time, grf: pd.DataFrame, injured_side: str) -> None:
    from ..physics.loads import intervals

    other = "left" if injured_side == "right" else "right"
    for side, colour, label in (
        (injured_side, "C3", f"{injured_side} (injured) foot contact"),
        (other, "C0", f"{other} foot contact"),
    ):
        for k, (a, b) in enumerate(intervals(grf[f"{side}_contact"].to_numpy(bool))):
            ax.axvspan(
                time[a],
                time[b - 1],
                color=colour,
                alpha=0.12,
                lw=0,
                label=label if k == 0 else None,
            )


def plot_grf(
    grf: pd.DataFrame, *, case_id: str, injured_side: str, body_mass_kg: float
) -> plt.Figure:
    """Vertical, AP and ML GRF of the injured foot against time after IC, in N and BW."""
    from ..conventions import G_M_S2

    bw = body_mass_kg * G_M_S2
    has_ic = "time_from_ic_s" in grf
    time = (grf["time_from_ic_s"] if has_ic else grf["time_s"]).to_numpy()
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True, constrained_layout=True)
    names = (
        ("grf_vertical_N", "vertical"),
        ("grf_ap_N", "anterior-posterior (anterior +)"),
        ("grf_ml_N", "medial-lateral (medial +)"),
    )
    for ax, (col, title) in zip(axes, names, strict=True):
        _shade_contacts(ax, time, grf, injured_side)
        ax.plot(time, grf[col], color="k", lw=1.2, label=f"{injured_side} foot")
        ax.axhline(0, color="0.5", lw=0.6)
        if has_ic:
            ax.axvline(0, color="C3", lw=0.9, ls="--")
        ax.set_ylabel("force (N)")
        ax.set_title(title)
        sec = ax.secondary_yaxis("right", functions=(lambda n: n / bw, lambda b: b * bw))
        sec.set_ylabel("body weights")
    axes[0].legend(frameon=False, fontsize=8, loc="upper right")
    axes[-1].set_xlabel("time after initial contact (s)" if has_ic else "time (s)")
    fig.suptitle(
        f"{case_id}: ground reaction force of the {injured_side} foot "
        "(Newton's second law on the whole-body COM)"
    )
    return fig


def plot_cop_on_foot(
    grf: pd.DataFrame,
    foot_pos: np.ndarray,
    foot_rot: np.ndarray,
    sole_local: dict[str, np.ndarray],
    *,
    case_id: str,
    injured_side: str,
) -> plt.Figure:
    """Centre-of-pressure path of the injured foot in the foot's frame, on its sole outline.

    ``foot_pos`` (N, 3) and ``foot_rot`` (N, 3, 3): the foot frame in the world; ``sole_local``:
    point name -> position in the foot frame (heel, forefoot_medial, toe, forefoot_lateral).
    """
    side = injured_side
    contact = grf[f"{side}_contact"].to_numpy(bool)
    cop = grf[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy()
    # Where the vertical through the COP pierces the sole plane, in the foot frame.
    local = np.einsum("nji,nj->ni", foot_rot, cop - foot_pos)
    up_local = foot_rot[:, 2, :]  # world z in the foot frame: rows of R^T e_z
    sole_z = float(np.mean([sole_local[p][2] for p in sole_local]))
    lam = (sole_z - local[:, 2]) / np.where(np.abs(up_local[:, 2]) > 1e-6, up_local[:, 2], 1.0)
    local = local + lam[:, None] * up_local
    outline = np.stack(
        [sole_local[p] for p in ("heel", "forefoot_medial", "toe", "forefoot_lateral", "heel")]
    )
    fig, ax = plt.subplots(figsize=(4.2, 5.5), constrained_layout=True)
    ax.fill(outline[:, 1], outline[:, 0], color="0.9", ec="0.3", lw=1.0, label="sole outline")
    ax.plot(0, 0, "+", color="0.3", ms=10, label="ankle joint centre")
    t = (grf["time_from_ic_s"] if "time_from_ic_s" in grf else grf["time_s"]).to_numpy()
    if contact.any():
        sc = ax.scatter(
            local[contact, 1], local[contact, 0], c=t[contact], s=6, cmap="viridis", label="COP"
        )
        fig.colorbar(
            sc, ax=ax, label="time after IC (s)" if "time_from_ic_s" in grf else "time (s)"
        )
    ax.set_aspect("equal")
    ax.set_xlabel("foot y, left + (m)")
    ax.set_ylabel("foot x, anterior + (m)")
    ax.invert_xaxis()  # seen from above with anterior up: the body's left on the left
    ax.legend(frameon=False, fontsize=7, loc="lower center")
    ax.set_title(f"{case_id}: COP of the {side} foot\n(foot frame, seen from above)", fontsize=9)
    return fig


def _axis_title(coord: str) -> str:
    for joint in ("knee", "ankle", "hip"):
        if f"_{joint}_" in coord:
            return f"{joint} {coord.split(f'_{joint}_')[1].replace('_', ' ')}"
    return coord.replace("_", " ")


def moment_title(coord: str, convention: str | None, frame: str | None) -> str:
    """Panel title of a moment: its convention and frame, e.g. 'external knee abduction
    (valgus) moment (JCS)'; the bare axis name with '(+)' when no convention is given."""
    if convention is None:
        return f"{_axis_title(coord)} (+)"
    return cv.moment_label(coord, convention, frame or "jcs", unit="").removesuffix(", ")


def plot_moment_comparison(
    curves: dict[str, tuple[np.ndarray, pd.DataFrame]],
    coords: tuple[str, ...],
    *,
    title: str,
    styles: dict[str, dict] | None = None,
    shade_s: tuple[float, float] | None = None,
    per_kg: float | None = None,
    ncols: int = 3,
    suffix: str = "_Nm",
    convention: str | None = None,
    frame: str | None = None,
) -> plt.Figure:
    """Moment curves against time after IC, one panel per coordinate.

    ``curves``: label -> (time after IC (s), table with ``{coord}{suffix}``, e.g.
    ``_ext_Nm``). With ``per_kg`` the moments are divided by that body mass (N m/kg). IC is
    marked by a dashed line. A table that has the band columns of ``{coord}{suffix}``
    (:func:`aclmoments.conventions.band_columns`) shows them as a band: the moments'
    sensitivity to the COP. ``convention`` and ``frame`` name the moments in the panel
    titles.
    """
    nrows = int(np.ceil(len(coords) / ncols))
    fig, axes = plt.subplots(
        nrows,
        ncols,
        figsize=(3.6 * ncols, 2.8 * nrows),
        sharex=True,
        constrained_layout=True,
        squeeze=False,
    )
    unit = "N m/kg" if per_kg else "N m"
    for ax, coord in zip(axes.flat, coords, strict=False):
        if shade_s is not None:
            ax.axvspan(*shade_s, color="0.9", lw=0)
        for label, (t, table) in curves.items():
            style = {"lw": 1.2, **((styles or {}).get(label, {}))}
            col = f"{coord}{suffix}"
            y = table[col].to_numpy() / (per_kg or 1.0)
            lines = ax.plot(t, y, label=label, **style)
            lo, hi = cv.band_columns(col) if col.endswith("Nm") else (None, None)
            if lo in table and hi in table:
                ax.fill_between(
                    t,
                    table[lo].to_numpy() / (per_kg or 1.0),
                    table[hi].to_numpy() / (per_kg or 1.0),
                    color=lines[0].get_color(),
                    alpha=0.2,
                    lw=0,
                    label=f"{label}: COP +-2 cm AP/ML",
                )
        ax.axvline(0.0, color="C3", lw=0.8, ls="--")
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.set_title(moment_title(coord, convention, frame), fontsize=8)
        ax.set_ylabel(f"moment ({unit})")
    for ax in axes[-1]:
        ax.set_xlabel("time after initial contact (s)")
    for ax in list(axes.flat)[len(coords) :]:
        ax.set_visible(False)
    axes.flat[0].legend(frameon=False, fontsize=7)
    fig.suptitle(title)
    return fig


#: One colour per case, the same in every figure of the report.
def case_colours(case_ids: list[str]) -> dict[str, str]:
    return {case: f"C{i % 10}" for i, case in enumerate(sorted(case_ids))}


def plot_gain_heatmap(study: pd.DataFrame) -> plt.Figure:
    """Largest tracking RMS over all cases (deg) for each Kp, Kv pair, and the truth error."""
    worst = study.groupby(["kp_per_s", "kv_Nm_s_per_rad"])["max_rms_deg"].max().unstack()
    panels = [("max tracking RMS over cases and axes (deg)", worst)]
    if "truth_moment_rms_Nm" in study and study["truth_moment_rms_Nm"].notna().any():
        truth = study.groupby(["kp_per_s", "kv_Nm_s_per_rad"])["truth_moment_rms_Nm"].mean()
        panels.append(("knee/ankle moment RMS error vs truth (N m)", truth.unstack()))
    fig, axes = plt.subplots(
        1, len(panels), figsize=(5.5 * len(panels), 4.2), constrained_layout=True, squeeze=False
    )
    for ax, (title, grid) in zip(axes[0], panels, strict=True):
        image = ax.imshow(grid.to_numpy(), origin="lower", cmap="viridis", aspect="auto")
        ax.set_xticks(range(grid.shape[1]), [f"{v:g}" for v in grid.columns])
        ax.set_yticks(range(grid.shape[0]), [f"{v:g}" for v in grid.index])
        ax.set_xlabel("Kv (N m s/rad)")
        ax.set_ylabel("Kp (1/s)")
        for (i, j), value in np.ndenumerate(grid.to_numpy()):
            ax.text(j, i, f"{value:.3g}", ha="center", va="center", color="w", fontsize=8)
        fig.colorbar(image, ax=ax)
        ax.set_title(title, fontsize=9)
    fig.suptitle("Gain study of the knee and ankle motors")
    return fig


def injured_leg_table(table: pd.DataFrame, side: str, suffix: str = "_Nm") -> pd.DataFrame:
    """``injured_{joint}_{axis}{suffix}`` columns from the ``{side}_{joint}_{axis}{suffix}``
    ones (with their COP band where the table has one)."""
    out = {}
    for joint in ("knee", "ankle"):
        for coord, _ in cv.JOINT_HINGES[f"{side}_{joint}"]:
            name = f"injured_{coord.removeprefix(side + '_')}"
            out[f"{name}{suffix}"] = table[f"{coord}{suffix}"]
            if suffix.endswith("Nm"):
                for mine, theirs in zip(
                    cv.band_columns(f"{name}{suffix}"),
                    cv.band_columns(f"{coord}{suffix}"),
                    strict=True,
                ):
                    if theirs in table:
                        out[mine] = table[theirs]
    return pd.DataFrame(out)


INJURED_COORDS = tuple(
    f"injured_{joint}_{axis}"
    for joint, axes in (
        ("knee", ("flexion", "valgus", "int_rotation")),
        ("ankle", ("dorsiflexion", "inversion", "int_rotation")),
    )
    for axis in axes
)


def _style_moment_axis(ax, coord: str, convention, frame, unit: str) -> None:
    """IC line, zero line, title and y label of one panel of a Fig. 3 grid."""
    ax.axvline(0.0, color="0.3", lw=0.8, ls="--")
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.set_title(moment_title(coord, convention, frame), fontsize=8)
    ax.set_ylabel(f"moment ({unit})")


def _label_moment_grid(axes) -> None:
    """Time labels of the bottom row and the case legend of a Fig. 3 grid."""
    for ax in axes[-1]:
        ax.set_xlabel("time after initial contact (s)")
    axes[0, 0].legend(frameon=False, fontsize=7)


def plot_fig3(
    curves: dict[str, tuple[np.ndarray, pd.DataFrame, float]],
    *,
    per_kg: bool,
    suffix: str = "_Nm",
    convention: str | None = None,
    frame: str | None = None,
) -> plt.Figure:
    """The paper's Fig. 3: knee and ankle moments of every case against time after IC.

    ``curves``: case -> (time after IC (s), injured_leg_table with ``{coord}{suffix}``, body
    mass kg). The 80-150 ms window, where the paper judges the results reasonable, is shaded.
    """
    colours = case_colours(list(curves))
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, constrained_layout=True)
    unit = "N m/kg" if per_kg else "N m"
    for ax, coord in zip(axes.flat, INJURED_COORDS, strict=True):
        ax.axvspan(0.08, 0.15, color="0.9", lw=0)
        for case, (t, table, mass) in curves.items():
            y = table[f"{coord}{suffix}"].to_numpy() / (mass if per_kg else 1.0)
            ax.plot(t, y, color=colours[case], lw=1.3, label=case)
        _style_moment_axis(ax, coord, convention, frame, unit)
        ax.set_xlim(-0.05, 0.3)
    _label_moment_grid(axes)
    kind = f"{convention} moments" if convention else "moments"
    fig.suptitle(
        f"Knee (top) and ankle (bottom) {kind} of the injured leg, tracking "
        "simulation, smoothed; shaded 80-150 ms after initial contact"
    )
    return fig


def mark_failed_gates(fig: plt.Figure, failed: list[str]) -> plt.Figure:
    """Put a visible mark on a figure of a case with failed quality gates: a red frame round
    the figure and a red banner naming the gates (results/tables/qc.md). No gates: unchanged."""
    if not failed:
        return fig
    names = ", ".join(failed[:4]) + (f" and {len(failed) - 4} more" if len(failed) > 4 else "")
    fig.patches.append(
        matplotlib.patches.Rectangle(
            (0.0, 0.0),
            1.0,
            1.0,
            transform=fig.transFigure,
            fill=False,
            edgecolor="red",
            linewidth=6,
            zorder=1000,
        )
    )
    fig.text(
        0.5,
        0.995,
        f"QC FAILED: {names} (see qc.md)",
        ha="center",
        va="top",
        color="white",
        fontsize=10,
        fontweight="bold",
        zorder=1001,
        bbox={"facecolor": "red", "edgecolor": "red", "boxstyle": "round,pad=0.3"},
    )
    return fig


def plot_overview(
    kin: pd.DataFrame,
    grf: pd.DataFrame,
    sim: pd.DataFrame,
    ne: pd.DataFrame,
    *,
    ic_time_s: float | None,
    side: str,
    case_id: str,
    suffix: str = "_Nm",
    convention: str | None = None,
    frame: str | None = None,
) -> plt.Figure:
    """Kinematics, GRF and moments (``{coord}{suffix}`` columns) of the injured leg stacked
    on one time axis (after IC).

    Without an initial contact (none found) the axis is the file's time."""
    no_contact = ic_time_s is None
    ic_time_s = 0.0 if no_contact else ic_time_s
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True, constrained_layout=True)
    t_kin = kin["time_s"].to_numpy() - ic_time_s
    for k, (coord, _) in enumerate(cv.JOINT_HINGES[f"{side}_knee"]):
        axes[0].plot(
            t_kin, np.rad2deg(kin[f"{coord}_rad"]), color=f"C{k}", label=_axis_title(coord)
        )
    axes[0].set_ylabel("knee angle (deg)")
    t_grf = grf["time_s"].to_numpy() - ic_time_s
    for k, (col, label) in enumerate(
        (("grf_vertical_N", "vertical"), ("grf_ap_N", "AP"), ("grf_ml_N", "ML (medial +)"))
    ):
        axes[1].plot(t_grf, grf[col], color=f"C{k}", label=label)
    axes[1].set_ylabel("GRF (N)")
    t_sim = sim["time_s"].to_numpy() - ic_time_s
    t_ne = ne["time_s"].to_numpy() - ic_time_s
    for ax, joint in ((axes[2], "knee"), (axes[3], "ankle")):
        for k, (coord, _) in enumerate(cv.JOINT_HINGES[f"{side}_{joint}"]):
            ax.plot(t_sim, sim[f"{coord}{suffix}"], color=f"C{k}", label=_axis_title(coord))
            ax.plot(t_ne, ne[f"{coord}{suffix}"], color=f"C{k}", ls="--", lw=0.9)
            band = cv.band_columns(f"{coord}{suffix}")
            if all(b in ne for b in band):
                ax.fill_between(t_ne, ne[band[0]], ne[band[1]], color=f"C{k}", alpha=0.15, lw=0)
        kind = f"{convention} " if convention else ""
        where = {"jcs": ", JCS", "distal": ", distal frame"}.get(frame or "", "")
        ax.set_ylabel(f"{joint} {kind}moment (N m{where})", fontsize=8)
    axes[2].text(
        0.99,
        0.02,
        "solid: simulation, dashed: inverse dynamics (band: COP +-2 cm AP/ML)",
        ha="right",
        va="bottom",
        transform=axes[2].transAxes,
        fontsize=7,
    )
    for ax in axes:
        ax.axvline(0.0, color="0.3", lw=0.8, ls="--")
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.legend(frameon=False, fontsize=7, loc="upper right")
    axes[-1].set_xlabel(
        "time (s); no initial contact found" if no_contact else "time after initial contact (s)"
    )
    fig.suptitle(f"{case_id}: {side} leg, kinematics, GRF and moments")
    return fig


#: Line styles of the simulation and the inverse dynamics in the comparison figures.
SIM_VS_ID_STYLES = {
    "simulation (motor + damping)": {"color": "C0"},
    "inverse dynamics": {"color": "k", "ls": "--"},
}


def plot_sim_vs_id(
    sim: pd.DataFrame,
    ne: pd.DataFrame,
    ic_time_s: float,
    *,
    side: str,
    case_name: str,
    suffix: str = "_Nm",
    convention: str | None = None,
    frame: str | None = None,
) -> tuple[plt.Figure, plt.Figure]:
    """The paper's Fig. 2 (knee valgus and internal-rotation moments, simulation against
    inverse dynamics) and the same for all six knee and ankle axes of ``side``; the inverse
    dynamics with its COP sensitivity band where ``ne`` has one. Without an initial contact
    the time axis is the file's."""
    no_contact = ic_time_s is None
    ic_time_s = 0.0 if no_contact else ic_time_s
    t_sim = sim["time_s"].to_numpy() - ic_time_s
    curves = {
        "simulation (motor + damping)": (t_sim, sim),
        "inverse dynamics": (ne["time_s"].to_numpy() - ic_time_s, ne),
    }
    leg = tuple(
        name for joint in ("knee", "ankle") for name, _ in cv.JOINT_HINGES[f"{side}_{joint}"]
    )
    out = []
    for coords, ncols in (((f"{side}_knee_valgus", f"{side}_knee_int_rotation"), 2), (leg, 3)):
        fig = plot_moment_comparison(
            curves,
            coords,
            ncols=ncols,
            styles=SIM_VS_ID_STYLES,
            title=f"{case_name}: {side} knee and ankle moments, simulation against "
            "inverse dynamics (IC dashed)",
            suffix=suffix,
            convention=convention,
            frame=frame,
        )
        for ax in fig.axes:
            if not no_contact:
                ax.set_xlim(-0.08, min(0.4, float(t_sim[-1])))
        out.append(fig)
    return out[0], out[1]


def plot_input_quality(
    curves: dict[str, tuple[np.ndarray, pd.DataFrame]],
    side: str,
    suffix: str = "_Nm",
    convention: str | None = None,
    frame: str | None = None,
) -> plt.Figure:
    """Moments of one movement at several input qualities (``curves``: case id -> (time after
    IC, simulation table)) against its truth (key ``truth``, drawn black)."""
    colours = case_colours([c for c in curves if c != "truth"])
    styles = {
        "truth": {"color": "k", "lw": 2.0},
        **{c: {"color": colours[c], "lw": 1.0} for c in colours},
    }
    leg = tuple(
        name for joint in ("knee", "ankle") for name, _ in cv.JOINT_HINGES[f"{side}_{joint}"]
    )
    fig = plot_moment_comparison(
        curves,
        leg,
        styles=styles,
        shade_s=(0.08, 0.15),
        title=f"Input quality: {side} knee and ankle moments (simulation) against the "
        "truth (black)",
        suffix=suffix,
        convention=convention,
        frame=frame,
    )
    for ax in fig.axes:
        ax.set_xlim(-0.05, 0.3)
    return fig


def plot_grf_vs_measured(
    estimated: pd.DataFrame,
    measured: pd.DataFrame,
    moments_estimated: pd.DataFrame,
    moments_measured: pd.DataFrame,
    *,
    case_id: str,
    side: str,
    body_mass_kg: float,
    height_m: float,
    reference: pd.DataFrame | None = None,
    correspondence: dict | None = None,
) -> plt.Figure:
    """Estimated against measured GRF of one foot (world x, y, z, in body weights), and the
    knee and ankle moments computed with each load (external moments, % BW x height), with
    OpenSim's inverse-dynamics result where given; the measured stance is shaded."""
    from ..conventions import G_M_S2
    from ..formats.forceplate import KNEE_ANKLE_AXES

    bw = body_mass_kg * G_M_S2
    scale = bw * height_m / 100.0
    t = measured["time_s"].to_numpy()
    on = measured[f"{side}_contact"].to_numpy(bool)
    span = (t[on][0], t[on][-1]) if on.any() else None
    fig, axes = plt.subplots(3, 3, figsize=(11, 8), sharex=True, constrained_layout=True)
    for ax, axis, title in zip(
        axes[0], "zxy", ("vertical (z)", "forward (world x)", "left (world y)"), strict=True
    ):
        for table, label, style in (
            (measured, "measured (force plate)", {"color": "k", "lw": 1.4}),
            (estimated, "estimated (Newton's law)", {"color": "C0", "lw": 1.2, "ls": "--"}),
        ):
            ax.plot(table["time_s"], table[f"{side}_grf_{axis}_N"] / bw, label=label, **style)
        ax.set_title(f"GRF {title}")
        ax.set_ylabel("body weights")
    ref_t = reference["time"].to_numpy() if reference is not None else None
    for row, (joint, names) in zip(axes[1:], KNEE_ANKLE_AXES, strict=True):
        for ax, name in zip(row, names, strict=True):
            col = f"{side}_{joint}_{name}_Nm"
            for table, label, style in (
                (moments_measured, "measured load", {"color": "k", "lw": 1.4}),
                (moments_estimated, "estimated load", {"color": "C0", "lw": 1.2, "ls": "--"}),
            ):
                ax.plot(table["time_s"], -table[col] / scale, label=label, **style)
            spec = (correspondence or {}).get(f"{side}_{joint}_{name}")
            if reference is not None and spec and f"{spec['coordinate']}_moment" in reference:
                ref = spec["sign"] * reference[f"{spec['coordinate']}_moment"].to_numpy()
                ax.plot(ref_t, -ref / scale, color="C3", lw=1.0, label="OpenSim ID")
            ax.set_title(f"{joint} {name.replace('_', ' ')} (external, +)")
            ax.set_ylabel("% BW x height")
    for ax in axes.flat:
        if span is not None:
            ax.axvspan(*span, color="0.92", lw=0, zorder=0)
        ax.axhline(0.0, color="0.6", lw=0.5)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(frameon=False, fontsize=7)
    axes[1, 0].legend(frameon=False, fontsize=7)
    fig.suptitle(f"{case_id}: {side} foot, estimated against measured load")
    return fig


def _band_column(column: str, pct: int) -> str:
    for unit in ("_Nm_kg", "_Nm", "_N"):
        if column.endswith(unit):
            return f"{column.removesuffix(unit)}_p{pct:02d}{unit}"
    raise ValueError(f"no unit in {column!r}")


def _plot_band(ax, t, band: pd.DataFrame, column: str, colour, label=None, scale=1.0) -> None:
    """The deterministic curve of ``column`` with its 5-95 % (light) and 25-75 % (dark) bands
    (``{stem}_pNN{unit}`` columns of uncertainty.parquet)."""
    lo, q1, q3, hi = (band[_band_column(column, p)].to_numpy() * scale for p in (5, 25, 75, 95))
    ax.fill_between(t, lo, hi, color=colour, alpha=0.18, lw=0)
    ax.fill_between(t, q1, q3, color=colour, alpha=0.3, lw=0)
    ax.plot(t, band[column].to_numpy() * scale, color=colour, lw=1.2, label=label)


def plot_fig3_bands(
    curves: dict[str, tuple[pd.DataFrame, str]],
    *,
    per_kg: bool,
    tag: str,
    convention: str | None = None,
    frame: str | None = None,
) -> plt.Figure:
    """The paper's Fig. 3 with uncertainty bands: the knee and ankle moments of the injured
    leg of every case (inverse dynamics, the deterministic curve) with the 5-95 % and 25-75 %
    bands of the perturbed re-runs, against time after IC.

    ``curves``: case -> (uncertainty.parquet table, injured side)."""
    colours = case_colours(list(curves))
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, constrained_layout=True)
    unit, suffix = ("N m/kg", "_Nm_kg") if per_kg else ("N m", "_Nm")
    for ax, coord in zip(axes.flat, INJURED_COORDS, strict=True):
        ax.axvspan(0.08, 0.15, color="0.93", lw=0)
        for case, (band, side) in curves.items():
            column = f"{side}_{coord.removeprefix('injured_')}_{tag}{suffix}"
            t = band["time_from_ic_s"].to_numpy()
            _plot_band(ax, t, band, column, colours[case], label=case)
        _style_moment_axis(ax, coord, convention, frame, unit)
    _label_moment_grid(axes)
    kind = f"{convention} moments" if convention else "moments"
    fig.suptitle(
        f"Knee (top) and ankle (bottom) {kind} of the injured leg, inverse dynamics, with "
        "5-95 % (light) and 25-75 % (dark) bands of the perturbed re-runs; shaded 80-150 ms"
    )
    return fig


def plot_overview_bands(
    band: pd.DataFrame,
    *,
    side: str,
    case_id: str,
    tag: str,
    convention: str | None = None,
    frame: str | None = None,
) -> plt.Figure:
    """One case's injured-foot GRF and knee and ankle moments (inverse dynamics) with the
    5-95 % and 25-75 % bands of the perturbed re-runs, stacked on the time after IC."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True, constrained_layout=True)
    t = band["time_from_ic_s"].to_numpy()
    for k, (col, label) in enumerate(
        (("grf_vertical_N", "vertical"), ("grf_ap_N", "AP"), ("grf_ml_N", "ML (medial +)"))
    ):
        _plot_band(axes[0], t, band, col, f"C{k}", label=label)
    axes[0].set_ylabel("GRF (N)")
    kind = f"{convention} " if convention else ""
    where = {"jcs": ", JCS", "distal": ", distal frame"}.get(frame or "", "")
    for ax, joint in ((axes[1], "knee"), (axes[2], "ankle")):
        for k, (coord, _) in enumerate(cv.JOINT_HINGES[f"{side}_{joint}"]):
            column = f"{coord}_{tag}_Nm"
            _plot_band(ax, t, band, column, f"C{k}", label=_axis_title(coord))
            stem = column.removesuffix("_Nm")
            if f"{stem}_cal_p05_Nm" in band:  # the calibrated band (aclmoments.studies.calibration)
                for p in (5, 95):
                    ax.plot(t, band[f"{stem}_cal_p{p:02d}_Nm"], color=f"C{k}", lw=0.8, ls=":")
        ax.set_ylabel(f"{joint} {kind}moment (N m{where})", fontsize=8)
    for ax in axes:
        ax.axvline(0.0, color="0.3", lw=0.8, ls="--")
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.legend(frameon=False, fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time after initial contact (s)")
    fig.suptitle(
        f"{case_id}: {side} leg, GRF and inverse-dynamics moments with 5-95 % and 25-75 % "
        "bands of the perturbed re-runs"
        + (
            "; dotted: calibrated 5-95 % band (the validation draws' errors)"
            if any(c.endswith("_cal_p05_Nm") for c in band.columns)
            else ""
        ),
        fontsize=10,
    )
    return fig
