"""Generating the ground-truth cases of the configuration (``groundtruth`` section)."""

from __future__ import annotations

import logging
from dataclasses import replace
from pathlib import Path

import pandas as pd

from .degrade import Quality
from .design import Design, load_designs
from .truth import Truth, make_truth, realism_checks
from .write import pose_case, write_truth

log = logging.getLogger(__name__)

#: Columns of the cases sheet a generated case fills.
ROW_COLUMNS = (
    "case_id", "pose_file", "format", "skeleton_preset", "metres_per_unit", "up_axis",
    "frame_rate_hz", "drop_first_frame", "body_mass_kg", "height_m", "sex", "injured_side",
    "ic_time_s", "source", "truth_file", "paper_reference",
)  # fmt: skip


def qualities(config: dict) -> dict[str, Quality]:
    return {name: Quality(name=name, **spec) for name, spec in config["qualities"].items()}


def configured_design(design: Design, config: dict) -> Design:
    """The design with the configuration's truth-body mismatch."""
    return replace(
        design,
        mass_mismatch_percent=float(config["mass_mismatch_percent"]),
        length_mismatch_m=float(config["length_mismatch_m"]),
    )


def truths(config: dict, names) -> dict[str, Truth]:
    designs = load_designs()
    out = {}
    for name in sorted(set(names)):
        if name not in designs:
            raise ValueError(f"groundtruth: unknown design {name!r} (known: {sorted(designs)})")
        out[name] = make_truth(configured_design(designs[name], config))
        log.info("design %s solved: constraint errors %s", name, out[name].motion.constraint_error)
    return out


def generate_cases(config: dict, out_dir: str | Path, data_dir: str = "data/raw") -> list[dict]:
    """Solve every design the configuration's cases use, write its truth into
    ``out_dir/<design>/`` and the cases' pose files beside it; returns the cases-sheet rows,
    with paths under ``data_dir`` (where the shipped copies live)."""
    out_dir = Path(out_dir)
    solved = truths(config, [c["design"] for c in config["cases"]])
    quality = qualities(config)
    rows = []
    for name, truth in solved.items():
        summary = write_truth(truth, out_dir / name)
        log.info("design %s: %s", name, summary)
        failed = [c for c in realism_checks(truth) if not c["pass"]]
        for check in failed:
            log.warning("design %s: check %s failed: %s", name, check["check"], check)
    for spec in config["cases"]:
        truth = solved[spec["design"]]
        row = pose_case(
            truth, quality[spec["quality"]], int(spec.get("draw", 0)),
            out_dir / spec["design"], spec["case_id"],
        )  # fmt: skip
        row.pop("draw")
        row["pose_file"] = f"{data_dir}/{spec['design']}/{spec['case_id']}.bvh"
        row["truth_file"] = f"{data_dir}/{spec['design']}/truth.parquet"
        row["paper_reference"] = spec.get("paper_reference", "")
        rows.append(row)
    return rows


def write_rows(rows: list[dict], path: str | Path) -> None:
    pd.DataFrame(rows, columns=list(ROW_COLUMNS)).to_csv(path, sep="\t", index=False)


def write_validation_design(
    name: str, groundtruth: dict, validation: dict, out_dir: str | Path
) -> list[dict]:
    """Solve design ``name``, write its truth and every validation draw's pose file into
    ``out_dir``; returns the draws' records (seed, frame times, skeleton errors)."""
    from .draws import validation_draws

    out_dir = Path(out_dir)
    truth = truths(groundtruth, [name])[name]
    write_truth(truth, out_dir)
    quality = qualities(groundtruth)
    records = []
    for spec in validation_draws(validation):
        if spec["design"] != name:
            continue
        row = pose_case(truth, quality[spec["quality"]], spec["seed"], out_dir, spec["case_id"])
        records.append({**spec, **row["draw"]})
    return records
