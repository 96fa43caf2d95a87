GROUNDTRUTH = config["groundtruth"]
TRUTH_DESIGNS = sorted({c["design"] for c in GROUNDTRUTH["cases"]})


rule groundtruth:
    """Ground-truth cases with known GRF, COP and moments (only gravity and the feet's
    contacts act on the body), as BVH files at lab and video quality. Not part of the default target:
    snakemake --cores 2 groundtruth. Writes into results/groundtruth/; the shipped copies are
    in data/raw/."""
    input:
        designs="src/aclmoments/data/groundtruth_designs.yaml",
    output:
        rows="results/groundtruth/cases_rows.tsv",
        files=[
            f"results/groundtruth/{c['design']}/{c['case_id']}.bvh"
            for c in GROUNDTRUTH["cases"]
        ],
        truths=[f"results/groundtruth/{d}/truth.parquet" for d in TRUTH_DESIGNS],
        models=[f"results/groundtruth/{d}/truth_model.xml" for d in TRUTH_DESIGNS],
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
