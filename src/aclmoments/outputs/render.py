"""Offscreen pictures of the model with the GRF vector (MuJoCo, EGL), with a fallback.

MuJoCo renders on the CPU through Mesa's EGL when ``MUJOCO_GL=egl`` is set and EGL is present.
Where it is not, :func:`render_or_fallback` logs why and draws matplotlib stick figures instead,
so a figure is always produced and the run never fails for lack of a display.
"""

from __future__ import annotations

import logging
import os

# Before MuJoCo is first imported: offscreen rendering on the CPU through EGL.
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import pandas as pd

log = logging.getLogger(__name__)

#: Length of the drawn GRF arrow per newton (m/N): one body weight of 700 N is 0.7 m.
ARROW_M_PER_N = 0.001


def render_frames(
    mj,
    cmap,
    q_named: np.ndarray,
    forces: list[tuple[np.ndarray, np.ndarray]],
    *,
    ground_z_m: float,
    view_azimuth_deg: float = 90.0,
    width: int = 480,
    height: int = 480,
) -> list[np.ndarray]:
    """RGB images (height, width, 3) of the model ``mj`` (MuJoCo; ``cmap`` its
    :class:`~aclmoments.physics.engines.CoordinateMap`) at each state of ``q_named`` (K, n). The
    model's offscreen buffer is enlarged to the image size if needed.

    ``forces``: per image (application point (3,), force (3,) N) of the GRF arrow, world frame.
    ``view_azimuth_deg``: the direction the camera looks in, in the horizontal plane (MuJoCo's
    azimuth: 90 looks along +y).
    Raises RuntimeError (or the renderer's own error) when offscreen rendering is unavailable.
    """
    import mujoco

    mj.vis.global_.offwidth = max(mj.vis.global_.offwidth, width)
    mj.vis.global_.offheight = max(mj.vis.global_.offheight, height)
    data = mujoco.MjData(mj)
    images = []
    with mujoco.Renderer(mj, height, width) as renderer:
        option = mujoco.MjvOption()
        option.geomgroup[:] = 0
        option.geomgroup[1] = 1  # the visual solids
        camera = mujoco.MjvCamera()
        for q, (point, force) in zip(q_named, forces, strict=True):
            data.qpos[:] = cmap.to_mujoco(q)
            mujoco.mj_forward(mj, data)
            pelvis = data.xpos[mj.body("pelvis").id]
            camera.lookat[:] = [pelvis[0], pelvis[1], 0.5 * (pelvis[2] + ground_z_m) + 0.3]
            camera.distance, camera.azimuth, camera.elevation = 3.2, view_azimuth_deg, -10.0
            renderer.update_scene(data, camera=camera, scene_option=option)
            scene = renderer.scene
            _add_geom(
                mujoco,
                scene,
                mujoco.mjtGeom.mjGEOM_PLANE,
                [3.0, 3.0, 0.01],
                [pelvis[0], pelvis[1], ground_z_m],
                np.eye(3),
                [0.85, 0.85, 0.8, 1.0],
            )
            if np.linalg.norm(force) > 1.0:
                geom = _add_geom(
                    mujoco,
                    scene,
                    mujoco.mjtGeom.mjGEOM_ARROW,
                    [0.02, 0.02, 1.0],
                    point,
                    np.eye(3),
                    [0.9, 0.1, 0.1, 1.0],
                )
                mujoco.mjv_connector(
                    geom,
                    mujoco.mjtGeom.mjGEOM_ARROW,
                    0.025,
                    point,
                    point + ARROW_M_PER_N * np.asarray(force),
                )
            images.append(renderer.render().copy())
    if images and max(float(img.std()) for img in images) < 1.0:
        raise RuntimeError("offscreen rendering produced blank images")
    return images


def _add_geom(mujoco, scene, kind, size, pos, mat, rgba):
    if scene.ngeom >= scene.maxgeom:
        raise RuntimeError("no room in the MuJoCo scene for an extra geom")
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(
        geom,
        int(kind),
        np.asarray(size, float),
        np.asarray(pos, float),
        np.asarray(mat, float).ravel(),
        np.asarray(rgba, np.float32),
    )
    scene.ngeom += 1
    return geom


def instants_at_ic_peak_and_after(
    grf: pd.DataFrame, side: str, ic_time_s: float | None
) -> tuple[list[float], list[str]]:
    """IC, the peak vertical GRF of the injured foot's first contact, IC + 100 ms."""
    from .tables import first_contact

    t = grf["time_s"].to_numpy()
    contact = first_contact(grf, side)
    if contact is None or ic_time_s is None:
        picks = [t[0] + f * (t[-1] - t[0]) for f in (0.25, 0.5, 0.75)]
        return picks, ["25 % of track", "50 % of track", "75 % of track"]
    a, b = contact
    peak = t[a + int(np.argmax(grf["grf_vertical_N"].to_numpy()[a:b]))]
    return (
        [ic_time_s, float(peak), min(ic_time_s + 0.1, float(t[-1]))],
        ["initial contact", "peak vertical GRF", "IC + 100 ms"],
    )


def side_view_azimuth_deg(anterior: np.ndarray, side: str) -> float:
    """Camera azimuth that looks at the ``side`` of a body facing ``anterior`` (3,)."""
    heading = np.degrees(np.arctan2(anterior[1], anterior[0]))
    return float(heading + (90.0 if side == "right" else -90.0))


def model_frames_figure(
    mj,
    cmap,
    kinematics: pd.DataFrame,
    grf: pd.DataFrame,
    diagnostics: dict,
    *,
    case_id: str,
    injured_side: str,
):
    """Figure of the model ``mj`` (MuJoCo; ``cmap`` its coordinate map) at IC, at the peak
    vertical GRF and at IC + 100 ms, with the GRF arrow of the injured foot: MuJoCo offscreen
    images, or matplotlib stick figures where rendering is unavailable (logged). Returns
    (figure, "mujoco" or "matplotlib")."""
    import matplotlib.pyplot as plt

    from ..physics.com import state_arrays

    side = injured_side
    times, labels = instants_at_ic_peak_and_after(grf, side, diagnostics.get("ic_time_s"))
    t = kinematics["time_s"].to_numpy()
    idx = [int(np.abs(t - when).argmin()) for when in times]
    q, _, _ = state_arrays(kinematics)
    cop = grf[[f"{side}_cop_{a}_m" for a in "xyz"]].to_numpy()
    force = grf[[f"{side}_grf_{a}_N" for a in "xyz"]].to_numpy()
    arrows = [(cop[i], force[i]) for i in idx]
    anterior = np.asarray(diagnostics.get("heading_anterior", [1.0, 0.0, 0.0]))
    try:
        images = render_frames(
            mj,
            cmap,
            q[idx],
            arrows,
            ground_z_m=float(diagnostics.get("ground_height_m", 0.0)),
            view_azimuth_deg=side_view_azimuth_deg(anterior, side),
        )
    except Exception as exc:  # any failure of the GL stack: fall back, never crash
        log.warning(
            "case %s: offscreen rendering unavailable (%s: %s); drawing matplotlib "
            "stick figures instead",
            case_id,
            type(exc).__name__,
            exc,
        )
        return _stick_frames(
            mj, cmap, kinematics, times, labels, arrows, case_id, side
        ), "matplotlib"
    fig, axes = plt.subplots(
        1, len(images), figsize=(4 * len(images), 4.3), constrained_layout=True
    )
    for ax, image, label, when, (_, f) in zip(axes, images, labels, times, arrows, strict=True):
        ax.imshow(image)
        ax.set_title(f"{label}\nt = {when:.3f} s, |GRF| = {np.linalg.norm(f):.0f} N", fontsize=9)
        ax.axis("off")
    fig.suptitle(
        f"{case_id}: model and GRF of the {side} foot (red arrow, "
        f"{ARROW_M_PER_N * 1000:.0f} mm per N)"
    )
    return fig, "mujoco"


def _stick_frames(mj, cmap, kinematics, times, labels, arrows, case_id, side):
    import matplotlib.pyplot as plt

    from ..physics.com import state_arrays
    from ..physics.engines import sites_at
    from .figures import STICK_LINES

    q, _, _ = state_arrays(kinematics)
    sites = sites_at(mj, cmap, kinematics["time_s"].to_numpy(), q, times)
    fig = plt.figure(figsize=(4 * len(times), 4.3), constrained_layout=True)
    for i, (frame, label, when, (point, force)) in enumerate(
        zip(sites, labels, times, arrows, strict=True)
    ):
        ax = fig.add_subplot(1, len(times), i + 1, projection="3d")
        for a, b in STICK_LINES:
            p = np.stack([frame[a], frame[b]])
            colour = "C3" if side in a or side in b else "0.3"
            ax.plot(p[:, 0], p[:, 1], p[:, 2], color=colour, lw=1.6)
        tip = point + ARROW_M_PER_N * force
        ax.plot([point[0], tip[0]], [point[1], tip[1]], [point[2], tip[2]], color="r", lw=2.5)
        pts = np.stack(list(frame.values()))
        centre = 0.5 * (pts.max(axis=0) + pts.min(axis=0))
        half = 0.6 * max(np.ptp(pts, axis=0).max(), 1.0)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(centre[2] - half, centre[2] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.set_title(f"{label}\nt = {when:.3f} s", fontsize=9)
    fig.suptitle(
        f"{case_id}: model and GRF of the {side} foot (stick figures; offscreen "
        "rendering unavailable)"
    )
    return fig
