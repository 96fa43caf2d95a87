"""Writing a truth and the pose files made from it.

``truth.parquet`` (1 kHz, time from the start of the record) and ``truth_model.xml`` (the truth
body as MJCF, no contact) go beside the pose files of the design; :func:`pose_case` writes one
BVH of a quality and draw and returns its row of the cases sheet.
"""

from __future__ import annotations

from pathlib import Path

from ..formats.bvh_export import write_bvh
from ..formats.io import write_table, write_text_atomic
from ..physics.bodymodel import geometry_to_json
from .degrade import Quality, degrade
from .draws import ic_at_frame
from .truth import Truth, realism_checks, table1_summary, truth_table


def write_truth(truth: Truth, out_dir: str | Path) -> dict:
    """Write ``truth.parquet`` and ``truth_model.xml`` into ``out_dir``; returns the summary."""
    out_dir = Path(out_dir)
    design = truth.design
    summary = table1_summary(truth)
    checks = realism_checks(truth)
    extra = {
        "ic_time_s": truth.motion.ic_s,
        "contact_end_s": truth.motion.takeoff_s,
        "contacts_s": {side: list(span) for side, span in truth.motion.contacts.items()},
        "injured_side": design.injured_side,
        "body_mass_kg": truth.mass_kg,
        "height_m": design.height_m,
        "geometry": geometry_to_json(truth.body.geometry),
        "anthropometry": truth.body.anthropometry.to_dict(orient="list"),
        "segment_mass_factors": truth.body.mass_factors,
        "segment_length_change_m": truth.body.length_change_m,
        "hip_shift_m": truth.body.hip_shift_m,
        "summary": summary,
        "checks": checks,
        "constraint_error": truth.motion.constraint_error,
        "model_file": "truth_model.xml",
        "moment_convention": (
            "{coordinate}_Nm: generalised force of the hinge = internal moment of the proximal "
            "segment on the distal one, positive in the direction of the coordinate"
        ),
    }
    table = truth_table(truth)
    # The COP is reported only where the foot carries load (NaN elsewhere, as a plate does).
    nan_columns = table.columns[table.isna().any()]
    if any("_cop_" not in c for c in nan_columns):
        raise ValueError(f"design {design.name!r}: NaN in {list(nan_columns)}")
    write_table(
        table,
        out_dir / "truth.parquet",
        case_id=design.name,
        stage="groundtruth",
        frame="world: x = direction of travel at IC, y = left, z = up; ground at z = 0",
        params={"design": design.to_dict()},
        extra=extra,
        allow_nan=True,
    )
    write_text_atomic(truth.body.mjcf, out_dir / "truth_model.xml")
    return summary


def pose_case(truth: Truth, quality: Quality, seed: int, out_dir: str | Path, case_id: str) -> dict:
    """Write ``<case_id>.bvh`` of ``quality`` (draw ``seed``) into ``out_dir``; returns the
    case's row of the cases sheet (the caller sets the pose file's path as the sheet should
    name it) and the draw's record under ``"draw"``."""
    out_dir = Path(out_dir)
    m = truth.motion
    step, q, geometry, record = degrade(m.time_s, m.q, truth.body.geometry, quality, seed)
    path = out_dir / f"{case_id}.bvh"
    write_bvh(path, step, q, geometry)
    design = truth.design
    source = (
        f"synthetic: ground truth {design.name} ({design.description.strip()}), "
        f"{quality.name} quality ({quality.describe()}), draw {seed}"
    )
    return {
        "case_id": case_id,
        "pose_file": str(path),
        "format": "bvh",
        "skeleton_preset": "aclmoments",
        "metres_per_unit": 0.01,
        "up_axis": "+y",
        "frame_rate_hz": quality.rate_hz,
        "drop_first_frame": False,
        "body_mass_kg": design.body_mass_kg,
        "height_m": design.height_m,
        "sex": design.sex,
        "injured_side": design.injured_side,
        "ic_time_s": ic_at_frame(m.ic_s, quality.rate_hz),
        "source": source,
        "draw": record,
    }
