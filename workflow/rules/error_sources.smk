rule error_sources:
    """The accuracy errors of the ground-truth cases by source: each variant swaps one input
    (loads, COP, force, kinematics) for the truth and is scored like a validation draw. Part
    of the validation target (snakemake --cores 2 error_sources builds it alone)."""
    input:
        kinematics=per_case("results/{case}/kinematics.parquet", TRUTH_CASES),
        grf=per_case("results/{case}/grf.parquet", TRUTH_CASES),
        model=per_case("results/{case}/model.xml", TRUTH_CASES),
        newton_euler=per_case("results/{case}/newton_euler.parquet", TRUTH_CASES),
        truth=[CASES.loc[c, "truth_file"] for c in TRUTH_CASES],
    output:
        table="results/tables/error_sources.parquet",
        csv=report(
            "results/tables/error_sources.csv",
            caption="../report/error_sources.rst",
            category="Validation",
            labels={"table": "error sources"},
        ),
        md="results/tables/error_sources.md",
    log:
        "logs/error_sources/all.log",
    benchmark:
        "benchmarks/error_sources/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("error_sources.py"),
        cases=all_case_fields(
            TRUTH_CASES,
            "injured_side",
            "body_mass_kg",
            "height_m",
            "ic_time_s",
            "contact_end_s",
            "cop_method",
            "frame_rate_hz",
        ),
        grf=all_grf_params(TRUTH_CASES),
        engine_tolerance=config["newton_euler"]["engine_tolerance"],
    script:
        "../scripts/error_sources.py"


rule validation_error_sources:
    """The error sources of every validation draw (each variant swaps one input for the
    truth) and their mean and SD over the draws of each design and input quality: every
    floor quoted from the validation comes from this table (part of the validation target;
    snakemake --cores 2 validation_error_sources builds it alone)."""
    input:
        kinematics=lambda wildcards: per_case(
            "results/{case}/kinematics.parquet", VALIDATION_CASES.index
        ),
        grf=lambda wildcards: per_case(
            "results/{case}/grf.parquet", VALIDATION_CASES.index
        ),
        model=lambda wildcards: per_case(
            "results/{case}/model.xml", VALIDATION_CASES.index
        ),
        newton_euler=lambda wildcards: per_case(
            "results/{case}/newton_euler.parquet", VALIDATION_CASES.index
        ),
        truth=lambda wildcards: [
            f"results/validation/{d}/truth.parquet" for d in VALIDATION_CASES["design"]
        ],
    output:
        draws="results/tables/validation_error_sources_draws.parquet",
        table="results/tables/validation_error_sources.parquet",
        csv=report(
            "results/tables/validation_error_sources.csv",
            caption="../report/error_sources.rst",
            category="Validation",
            labels={"table": "error sources over draws"},
        ),
        md="results/tables/validation_error_sources.md",
    log:
        "logs/validation_error_sources/all.log",
    benchmark:
        "benchmarks/validation_error_sources/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("validation_error_sources.py"),
        cases=lambda wildcards: validation_records(
            "case_id",
            "injured_side",
            "body_mass_kg",
            "height_m",
            "ic_time_s",
            "contact_end_s",
            "cop_method",
            "frame_rate_hz",
        ),
        draws=lambda wildcards: validation_records(
            "case_id", "design", "quality", "draw"
        ),
        grf=lambda wildcards: all_grf_params(VALIDATION_CASES.index),
        engine_tolerance=config["newton_euler"]["engine_tolerance"],
    script:
        "../scripts/validation_error_sources.py"


rule measured_error_sources:
    """The load error of every case with a measured force by part: the estimate with the
    plate's COP or the plate's force swapped in, against the plate's loads through the same
    inverse dynamics (part of the default target)."""
    input:
        kinematics=per_case("results/{case}/kinematics.parquet", MEASURED_CASES),
        grf=per_case("results/{case}/grf.parquet", MEASURED_CASES),
        grf_estimated=per_case("results/{case}/grf_estimated.parquet", MEASURED_CASES),
        model=per_case("results/{case}/model.xml", MEASURED_CASES),
        newton_euler=per_case("results/{case}/newton_euler.parquet", MEASURED_CASES),
        com=per_case("results/{case}/com.parquet", MEASURED_CASES),
    output:
        table="results/tables/measured_error_sources.parquet",
        csv=report(
            "results/tables/measured_error_sources.csv",
            caption="../report/measured_error_sources.rst",
            category="Ground reaction force",
            labels={"table": "error sources on force plates"},
        ),
        md="results/tables/measured_error_sources.md",
    log:
        "logs/measured_error_sources/all.log",
    benchmark:
        "benchmarks/measured_error_sources/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("measured_error_sources.py"),
        cases=all_case_fields(
            MEASURED_CASES, "injured_side", "height_m", "contact_end_s", "cop_method"
        ),
        grf=all_grf_params(MEASURED_CASES),
        engine_tolerance=config["newton_euler"]["engine_tolerance"],
    script:
        "../scripts/measured_error_sources.py"
