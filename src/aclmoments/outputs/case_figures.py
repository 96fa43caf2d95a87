"""Every figure of one case (rule ``case_figures``), from its stage tables.

:func:`case_figures` makes them one at a time (a generator: a figure is saved and closed before
the next is drawn), each marked with the case's failed quality gates.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator

import pandas as pd

from ..conventions import moment_tag
from ..physics import engines
from ..physics.com import state_arrays
from ..physics.sole import sole_trajectories
from . import figures, render

log = logging.getLogger(__name__)

#: The stage tables a case's figures are made of (names of the rule's inputs).
TABLES = ("pose", "kinematics", "com", "grf", "simulation", "newton_euler", "qc", "bands")


def case_figures(
    case: dict, mj, cmap: engines.CoordinateMap, tables: dict[str, tuple[pd.DataFrame, dict]]
) -> Iterator[tuple[str, object]]:
    """(name, figure) of every figure of a case: ``angles``, ``stick``, ``grf``, ``cop``,
    ``frames`` (the model rendered at three instants), ``fig2``, ``six``, ``overview`` and
    ``bands``. ``case``: the sheet's ``case_id``, ``injured_side``, ``ic_time_s``, ``source``;
    ``mj``, ``cmap``: the case's model; ``tables``: each of :data:`TABLES` as (table,
    metadata)."""
    side, name = case["injured_side"], figures.display_name(case["case_id"], case["source"])
    pose, kin, com = (tables[k][0] for k in ("pose", "kinematics", "com"))
    (grf, grf_meta), (sim, _) = tables["grf"], tables["simulation"]
    (ne, ne_meta), (qc_table, _) = tables["newton_euler"], tables["qc"]
    convention, frame = ne_meta["moment_convention"], ne_meta["moment_frame"]
    named = dict(suffix=f"_{moment_tag(convention)}_Nm", convention=convention, frame=frame)
    diagnostics = grf_meta["diagnostics"]
    failed = qc_table.loc[qc_table["status"] == "fail", "gate"].tolist()  # marked on every one
    ic = diagnostics.get("ic_time_s")  # given in the cases sheet, or detected
    q, _, _ = state_arrays(kin)
    time_s = kin["time_s"].to_numpy()

    def marked(key, figure):
        return key, figures.mark_failed_gates(figure, failed)

    yield marked(
        "angles", figures.plot_knee_ankle_angles(pose, kin, side=side, case_id=name, ic_time_s=ic)
    )
    times, labels = figures.figure_instants(time_s, case["ic_time_s"])
    sites = engines.sites_at(mj, cmap, time_s, q, times)
    yield marked(
        "stick",
        figures.plot_stick_figures(sites, times, labels, com, case_id=name, injured_side=side),
    )
    yield marked(
        "grf",
        figures.plot_grf(grf, case_id=name, injured_side=side,
                         body_mass_kg=grf_meta["body_mass_kg"]),
    )  # fmt: skip
    sole, feet, _ = sole_trajectories(mj, cmap, q)
    pos, rot = feet[side]
    sole_local = {p: rot[0].T @ (xyz[0] - pos[0]) for p, xyz in sole[side].items()}
    yield marked(
        "cop",
        figures.plot_cop_on_foot(grf, pos, rot, sole_local, case_id=name, injured_side=side),
    )
    fig, how = render.model_frames_figure(
        mj, cmap, kin, grf, diagnostics, case_id=name, injured_side=side
    )
    log.info("case %s: model frames drawn with %s", case["case_id"], how)
    yield marked("frames", fig)
    fig2, six = figures.plot_sim_vs_id(sim, ne, ic, side=side, case_name=name, **named)
    yield marked("fig2", fig2)
    yield marked("six", six)
    yield marked(
        "overview",
        figures.plot_overview(kin, grf, sim, ne, ic_time_s=ic, side=side, case_id=name, **named),
    )
    bands, bands_meta = tables["bands"]
    bands_convention = bands_meta["moment_convention"]
    yield marked(
        "bands",
        figures.plot_overview_bands(
            bands,
            side=side,
            case_id=case["case_id"],
            tag=moment_tag(bands_convention),
            convention=bands_convention,
            frame=bands_meta["moment_frame"],
        ),
    )
