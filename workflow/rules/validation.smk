VALIDATION = config["validation"]
VALIDATION_DESIGNS = sorted(set(VALIDATION["designs"]))


rule validation:
    """Accuracy over many draws per truth design and input quality: the mean (bias) and SD
    (spread) of every error, and the shipped truth cases' errors by source. Not part of the
    default target: snakemake --cores 2 validation.
    """
    input:
        "results/tables/accuracy.md",
        "results/tables/error_sources.md",
        "results/tables/validation_error_sources.md",
        "results/tables/estimator_residuals.md",


for _design in VALIDATION_DESIGNS:

    rule:
        """Solve one design and write its truth and every validation draw's pose file."""
        name:
            f"validation_truth_{_design}"
        input:
            designs="src/aclmoments/data/groundtruth_designs.yaml",
        output:
            truth=f"results/validation/{_design}/truth.parquet",
            model=f"results/validation/{_design}/truth_model.xml",
            draws=f"results/validation/{_design}/draws.json",
            poses=[
                f"results/validation/{_design}/{c}.bvh"
                for c in VALIDATION_CASES.index[VALIDATION_CASES["design"] == _design]
            ],
        log:
            f"logs/validation_truth/{_design}.log",
        benchmark:
            f"benchmarks/validation_truth/{_design}.tsv"
        conda:
            "../envs/aclmoments.yaml"
        params:
            code=code("validation_truth.py"),
            design=_design,
            groundtruth=config["groundtruth"],
            validation=VALIDATION,
        script:
            "../scripts/validation_truth.py"


rule validation_table:
    """Every draw scored against its truth (accuracy_draws) and the mean and SD over draws
    per design, quality and metric (accuracy)."""
    input:
        grf=lambda wildcards: per_case(
            "results/{case}/grf.parquet", VALIDATION_CASES.index
        ),
        newton_euler=lambda wildcards: per_case(
            "results/{case}/newton_euler.parquet", VALIDATION_CASES.index
        ),
        simulation=lambda wildcards: per_case(
            "results/{case}/simulation.parquet", VALIDATION_CASES.index
        ),
        kinematics=lambda wildcards: per_case(
            "results/{case}/kinematics.parquet", VALIDATION_CASES.index
        ),
        truth=lambda wildcards: [
            f"results/validation/{d}/truth.parquet" for d in VALIDATION_CASES["design"]
        ],
    output:
        draws="results/tables/accuracy_draws.parquet",
        draws_csv="results/tables/accuracy_draws.csv",
        table="results/tables/accuracy.parquet",
        csv=report(
            "results/tables/accuracy.csv",
            caption="../report/accuracy.rst",
            category="Validation",
            labels={"table": "accuracy over draws"},
        ),
        md="results/tables/accuracy.md",
    log:
        "logs/validation_table/all.log",
    benchmark:
        "benchmarks/validation_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("validation_table.py"),
        draws=validation_records(
            "case_id",
            "design",
            "quality",
            "draw",
            "seed",
            "injured_side",
            "body_mass_kg",
            "height_m",
        ),
    script:
        "../scripts/validation_table.py"


rule estimator_residuals:
    """The estimator's error curves: every validation draw's published knee and ankle
    moments (inverse dynamics) minus the truth's, in % BW x height against time after the
    given IC, for the calibrated uncertainty bands."""
    input:
        newton_euler=lambda wildcards: per_case(
            "results/{case}/newton_euler.parquet", VALIDATION_CASES.index
        ),
        truth=lambda wildcards: [
            f"results/validation/{d}/truth.parquet" for d in VALIDATION_CASES["design"]
        ],
    output:
        residuals="results/tables/estimator_residuals.parquet",
        md="results/tables/estimator_residuals.md",
    log:
        "logs/estimator_residuals/all.log",
    benchmark:
        "benchmarks/estimator_residuals/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("estimator_residuals.py"),
        draws=validation_records(
            "case_id",
            "design",
            "quality",
            "draw",
            "injured_side",
            "body_mass_kg",
            "height_m",
            "ic_time_s",
        ),
        conventions=config["conventions"],
        window_s=UNCERTAINTY["window_s"],
    script:
        "../scripts/estimator_residuals.py"


rule accuracy_shipped:
    """The shipped ground-truth cases scored like validation draws (a few draws: the default
    run's accuracy, which the test suite bounds)."""
    input:
        grf=per_case("results/{case}/grf.parquet", TRUTH_CASES),
        newton_euler=per_case("results/{case}/newton_euler.parquet", TRUTH_CASES),
        simulation=per_case("results/{case}/simulation.parquet", TRUTH_CASES),
        kinematics=per_case("results/{case}/kinematics.parquet", TRUTH_CASES),
        truth=[CASES.loc[c, "truth_file"] for c in TRUTH_CASES],
    output:
        draws="results/tables/accuracy_shipped_draws.parquet",
        draws_csv="results/tables/accuracy_shipped_draws.csv",
        table="results/tables/accuracy_shipped.parquet",
        csv=report(
            "results/tables/accuracy_shipped.csv",
            caption="../report/accuracy.rst",
            category="Validation",
            labels={"table": "accuracy of the shipped cases"},
        ),
        md="results/tables/accuracy_shipped.md",
    log:
        "logs/accuracy_shipped/all.log",
    benchmark:
        "benchmarks/accuracy_shipped/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("validation_table.py"),
        draws=shipped_draws(),
    script:
        "../scripts/validation_table.py"
