"""The validation draws of the configuration, known without solving any design.

``snakemake --cores 2 validation`` runs the whole pipeline on ``validation.draws`` pose files
per design and input quality, each with its own seed (``first_seed + k``), and scores every
draw against its truth. This module only needs the design file and the configuration, so the
workflow can list the draws (and their cases-sheet rows) when it is parsed.
"""

from __future__ import annotations

import math

import pandas as pd

from .design import load_designs

#: Columns of the draws' records that are not cases-sheet columns.
DRAW_FIELDS = ("design", "quality", "draw", "seed")


def ic_at_frame(ic_s: float, rate_hz: float) -> float:
    """The initial contact to the nearest frame of a file at ``rate_hz`` (what a user of the
    file knows), s."""
    return round(round(ic_s * rate_hz) / rate_hz, 6)


def validation_case_id(design: str, quality: str, draw: int) -> str:
    return f"val_{design}_{quality}_{draw:03d}"


def validation_draws(validation: dict) -> list[dict]:
    """Every draw: design, quality, draw index, seed and case id."""
    out = []
    for design in validation["designs"]:
        for quality in validation["qualities"]:
            for k in range(int(validation["draws"])):
                out.append({
                    "design": design, "quality": quality, "draw": k,
                    "seed": int(validation["first_seed"]) + k,
                    "case_id": validation_case_id(design, quality, k),
                })  # fmt: skip
    return out


def validation_rows(groundtruth: dict, validation: dict, out_dir: str) -> list[dict]:
    """Cases-sheet rows of the draws: body and side from the design, frame rate from the
    quality, initial contact to the nearest frame (what a user of video knows), the
    smoothing cutoff of the quality, the pose and truth files under ``out_dir/<design>/``."""
    designs = load_designs()
    rows = []
    for spec in validation_draws(validation):
        if spec["design"] not in designs:
            raise ValueError(f"validation: unknown design {spec['design']!r}")
        if spec["quality"] not in groundtruth["qualities"]:
            raise ValueError(f"validation: unknown quality {spec['quality']!r}")
        design = designs[spec["design"]]
        rate = float(groundtruth["qualities"][spec["quality"]]["rate_hz"])
        cutoff = validation.get("cutoff_hz", {}).get(spec["quality"])
        rows.append({
            "case_id": spec["case_id"],
            "pose_file": f"{out_dir}/{design.name}/{spec['case_id']}.bvh",
            "format": "bvh", "skeleton_preset": "aclmoments", "metres_per_unit": 0.01,
            "up_axis": "+y", "frame_rate_hz": rate, "drop_first_frame": False,
            "body_mass_kg": design.body_mass_kg, "height_m": design.height_m,
            "sex": design.sex, "injured_side": design.injured_side,
            "ic_time_s": ic_at_frame(design.pre_ic_s, rate),
            "smoothing_cutoff_hz": math.nan if cutoff is None else float(cutoff),
            "source": f"synthetic: validation draw {spec['draw']} (seed {spec['seed']}) of "
            f"ground truth {design.name} at {spec['quality']} quality",
            "truth_file": f"{out_dir}/{design.name}/truth.parquet",
            **{k: spec[k] for k in DRAW_FIELDS},
        })  # fmt: skip
    return rows


def validation_cases(
    groundtruth: dict, validation: dict, columns, out_dir: str = "results/validation"
) -> pd.DataFrame:
    """The draws as a cases table with the sheet's ``columns`` (others missing, as NaN),
    indexed by case id, plus the :data:`DRAW_FIELDS`."""
    rows = validation_rows(groundtruth, validation, out_dir)
    table = pd.DataFrame(rows)
    for column in columns:
        if column not in table:
            table[column] = math.nan
    return table.set_index("case_id", drop=False)
