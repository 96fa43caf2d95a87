GROUNDTRUTH = config["groundtruth"]


rule groundtruth:
    """Forward-simulated ground-truth cases with known GRF, COP and moments, as BVH files at
    lab and video quality. Not part of the default target: snakemake --cores 2 groundtruth.
    Writes into results/groundtruth/; the shipped copies are in data/raw/."""
    output:
        rows="results/groundtruth/cases_rows.tsv",
        files=[
            f"results/groundtruth/{c['design']}/{c['case_id']}.bvh"
            for c in GROUNDTRUTH["cases"]
        ],
        truths=sorted(
            {
                f"results/groundtruth/{c['design']}/truth.parquet"
                for c in GROUNDTRUTH["cases"]
            }
        ),
    log:
        "logs/groundtruth/all.log",
    benchmark:
        "benchmarks/groundtruth/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("generate_truth.py"),
        groundtruth=GROUNDTRUTH,
    script:
        "../scripts/generate_truth.py"
