rule benchmark:
    """How long the workflow takes (full rebuild, no-op rerun, job seconds per rule and per
    case, the start-up of an empty job, scale runs with copies of the sample case) and how fast the simulation and the
    inverse dynamics run against bare mj_step and pin.rnea, and the time and peak memory of
    the GRF estimate on long synthetic trials. Runs in temporary copies of the
    repository; not part of the default target: snakemake --cores 2 benchmark"""
    output:
        md="results/tables/benchmark.md",
    log:
        "logs/benchmark/all.log",
    benchmark:
        "benchmarks/benchmark/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    threads: workflow.cores
    params:
        code=code("benchmark.py"),
        repo=workflow.basedir,
        cores=2,
        sample_case=config["benchmark"]["sample_case"],
        scale=config["benchmark"]["scale_cases"],
        repeats=config["benchmark"]["repeats"],
        trials={
            "lengths_s": config["benchmark"]["trial_lengths_s"],
            "rate_hz": config["benchmark"]["trial_rate_hz"],
            "search_s": config["benchmark"]["trial_search_s"],
            "case_s": config["benchmark"]["long_case_s"],
        },
        targets={
            "rebuild_s": 45,
            "per_case_s": 8,
            "noop_s": 1.5,
            "startup_s": 0.6,
            "figure_job_s": 3,
            "ratio": 0.5,
            "long_trial_s": 60,
            "long_trial_MB": 1500,
        },
    script:
        "../scripts/benchmark.py"
