rule accuracy_table:
    """Errors against ground truth of every case that has one (GRF, COP, moments)."""
    input:
        grf=per_case("results/{case}/grf.parquet", TRUTH_CASES),
        simulation=per_case("results/{case}/simulation.parquet", TRUTH_CASES),
        newton_euler=per_case("results/{case}/newton_euler.parquet", TRUTH_CASES),
        truth=[CASES.loc[c, "truth_file"] for c in TRUTH_CASES],
    output:
        table="results/tables/accuracy_cases.parquet",
        csv=report(
            "results/tables/accuracy_cases.csv",
            caption="../report/accuracy.rst",
            category="Validation",
            labels={"table": "accuracy against truth"},
        ),
        md="results/tables/accuracy_cases.md",
        moments="results/tables/accuracy_cases_moments.parquet",
        moments_csv="results/tables/accuracy_cases_moments.csv",
        moments_md="results/tables/accuracy_cases_moments.md",
    log:
        "logs/accuracy_table/all.log",
    benchmark:
        "benchmarks/accuracy_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("accuracy_table.py"),
        cases=all_case_fields(TRUTH_CASES, "injured_side", "body_mass_kg", "height_m"),
    script:
        "../scripts/accuracy_table.py"


rule input_quality:
    """The same movement at several input qualities: moments against the truth."""
    input:
        simulation=lambda w: per_case(
            "results/{case}/simulation.parquet", TRUTH_GROUPS[w.group]
        ),
        truth=lambda w: CASES.loc[TRUTH_GROUPS[w.group][0], "truth_file"],
    output:
        **svg_outputs(svg="results/figures/input_quality_{group}.svg"),
        png=report(
            "results/figures/input_quality_{group}.png",
            caption="../report/input_quality.rst",
            category="Validation",
            labels={"figure": "input quality", "movement": "{group}"},
        ),
        table="results/tables/input_quality_{group}.parquet",
        csv="results/tables/input_quality_{group}.csv",
        md="results/tables/input_quality_{group}.md",
    log:
        "logs/input_quality/{group}.log",
    benchmark:
        "benchmarks/input_quality/{group}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("input_quality.py"),
        cases=lambda w: all_case_fields(
            TRUTH_GROUPS[w.group], "injured_side", "body_mass_kg", "height_m"
        ),
    script:
        "../scripts/input_quality.py"
