"""Stage 7 of a case: the MuJoCo tracking simulation driven by net-muscle-torque motors at the
knees and ankles, its comparison with the inverse dynamics, and the OpenSim exports."""

from __future__ import annotations

import logging

import pandas as pd

from .. import conventions as cv
from ..formats import io
from ..physics import engines
from .dynamics import PUBLISHED_JOINTS
from .settings import SimulationSettings
from .tables import StageTable, applied_loads

log = logging.getLogger(__name__)


def simulate(
    case: dict,
    mj,
    cmap: engines.CoordinateMap,
    kin: StageTable,
    grf: StageTable,
    newton_euler: StageTable,
    settings: SimulationSettings,
) -> tuple[dict[str, StageTable], dict[str, str]]:
    """MuJoCo tracking simulation (knee and ankle motors, every other joint prescribed) under
    the applied loads, its comparison with the inverse dynamics, and the OpenSim Storage
    texts of the coordinates, the GRF and both sets of joint moments. Returns the tables
    (``simulation``, ``sim_vs_id``) and the OpenSim files (name -> text)."""
    from ..formats.opensim_export import case_storage_files
    from ..physics.simulation import (
        TRANSIENT_S,
        gains_from_config,
        moments_table,
        simulate_case,
        tracking_rms_rows,
    )
    from ..studies.comparison import KNEE_ANKLE, sim_vs_id_rows

    cid, config_sim = case["case_id"], settings.simulation
    grf_meta = grf.meta
    ic = grf_meta["diagnostics"].get("ic_time_s")
    if ic is None:
        from ..errors import NoContactError

        raise NoContactError(
            grf_meta["diagnostics"].get("no_ic_message")
            or f"case {cid}: no initial contact of the injured foot was found in the GRF stage"
        )
    # The sheet's body mass, else (an OpenSim case without one) the model's, as the dynamics
    # used.
    mass = case["body_mass_kg"] or grf_meta["body_mass_kg"]
    result, keep = simulate_case(
        mj, cmap, kin.data, applied_loads(grf), ic, gains_from_config(config_sim),
        config_sim["timestep_s"],
    )  # fmt: skip
    sim, window = moments_table(result, keep, config_sim["moment_smoothing_window_s"])
    conv = settings.conventions
    publish = dict(
        joints=PUBLISHED_JOINTS,
        convention=conv["moment_convention"],
        frame=conv["moment_frame"],
        angles=pd.DataFrame({f"{c}_rad": sim[f"{c}_actual_rad"] for c in KNEE_ANKLE}),
        body_mass_kg=float(mass),
        height_m=float(case["height_m"]),
    )
    sim = sim.join(cv.publish_moments(sim, **publish)).join(
        cv.publish_moments(sim, **publish, source_suffix="_smoothed_Nm", infix="_smoothed")
    )
    tag = cv.moment_tag(conv["moment_convention"])
    contact = grf.data[f"{case['injured_side']}_contact"].to_numpy(bool)[: len(keep)]
    rows = tracking_rms_rows(cid, result, keep, contact)
    worst = max(rows, key=lambda r: r["rms_run_deg"])
    log.info(
        "case %s: simulated %d steps of %.4g s; worst tracking RMS %.4f deg (%s)",
        cid, result.n_steps, result.timestep_s, worst["rms_run_deg"], worst["coordinate"],
    )  # fmt: skip
    metadata = cv.moment_metadata(conv["moment_convention"], conv["moment_frame"])
    simulation = StageTable(
        sim,
        "simulation",
        kin.meta.get("frame", io.WORLD_FRAME)
        + "; {coordinate}_Nm: motor + damping torque on the hinge (internal, proximal on "
        "distal, joint coordinate system); {coordinate}_ext_Nm / _int_Nm: the published "
        "moments (see moment_convention, moment_frame)",
        params={**config_sim, "smoothing_window_samples": window, "case": case, **conv},
        extra={**metadata, "tracking_rms": rows, "ic_time_s": ic, "transient_s": TRANSIENT_S,
               "n_steps": result.n_steps},
    )  # fmt: skip
    ne = newton_euler.data
    sim_vs_id = StageTable(
        pd.DataFrame(sim_vs_id_rows(cid, sim, ne, ic, mass, suffix=f"_{tag}_Nm")),
        "sim_vs_id",
        f"moments: {conv['moment_convention']}, projection {conv['moment_frame']}",
        params={**case, **conv},
        extra=metadata,
        allow_nan=True,
    )
    net = ["time_s"] + [f"{coord}_Nm" for coord in KNEE_ANKLE]
    files = case_storage_files(
        case_id=cid,
        kinematics=kin.data,
        grf=grf.data,
        moments={"inverse_dynamics": ne, "simulation": sim[net]},
    )
    return {"simulation": simulation, "sim_vs_id": sim_vs_id}, files
