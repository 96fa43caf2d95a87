"""Figures of the workflow (matplotlib, Agg backend), saved as PNG and SVG."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from . import conventions as cv  # noqa: E402

plt.rcParams.update(
    {
        "font.size": 9,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "svg.hashsalt": "aclmoments",  # deterministic SVG ids
        "savefig.dpi": 150,
    }
)


def save_figure(fig: plt.Figure, path: str | Path) -> None:
    """Save atomically (temp file + rename), format from the suffix; closes the figure."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        metadata = {"Date": None} if path.suffix == ".svg" else {"Software": None}
        fig.savefig(tmp, bbox_inches="tight", metadata=metadata)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        plt.close(fig)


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
    ic = "" if ic_time_s is not None else "; initial contact not given"
    fig.suptitle(f"{case_id}: {side} knee and ankle angles{ic}")
    return fig
