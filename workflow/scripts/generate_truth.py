"""Snakemake script of rule groundtruth: simulate the designs, write BVH and truth files."""

from pathlib import Path

import pandas as pd

from aclmoments import groundtruth, runlog

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
config = sm.params.groundtruth
designs = groundtruth.load_designs()
qualities = {
    name: groundtruth.NoiseModel(name=name, **spec) for name, spec in config["qualities"].items()
}
truths = {}
rows = []
out = Path(sm.output.rows).parent
for spec in config["cases"]:
    design = designs[spec["design"]]
    if design.name not in truths:
        truths[design.name] = groundtruth.simulate_truth(
            design, seed=config["seed"], mass_mismatch_percent=config["mass_mismatch_percent"]
        )
        log.info("design %s: %s", design.name, truths[design.name].summary)
    quality = qualities[spec["quality"]]
    row = groundtruth.write_case(
        out / design.name,
        design,
        quality,
        seed=config["seed"],
        case_id=spec["case_id"],
        mass_mismatch_percent=config["mass_mismatch_percent"],
        truth=truths[design.name],
    )
    # What a user of video knows: initial contact to the nearest frame.
    row["ic_time_s"] = round(row["ic_time_s"] * quality.rate_hz) / quality.rate_hz
    row["pose_file"] = f"data/raw/{design.name}/{spec['case_id']}.bvh"
    row["truth_file"] = f"data/raw/{design.name}/truth.parquet"
    row["paper_reference"] = spec.get("paper_reference", "")
    rows.append(row)
pd.DataFrame(rows).to_csv(sm.output.rows, sep="\t", index=False)
