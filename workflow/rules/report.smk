rule overview:
    """Kinematics, GRF and moments of one case on one time axis."""
    input:
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
        simulation="results/{case}/simulation.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
    output:
        png=report(
            "results/figures/{case}/overview.png",
            caption="../report/overview.rst",
            category="Simulation",
            labels={"case": "{case}", "figure": "overview"},
        ),
        svg="results/figures/{case}/overview.svg",
    log:
        "logs/overview/{case}.log",
    benchmark:
        "benchmarks/overview/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/overview.py"


rule fig3:
    """The paper's Fig. 3: knee and ankle moments of all cases, N m and N m/kg."""
    input:
        simulation=expand("results/{case}/simulation.parquet", case=CASES.index),
        grf=expand("results/{case}/grf.parquet", case=CASES.index),
    output:
        nm=report(
            "results/figures/fig3_moments.png",
            caption="../report/fig3.rst",
            category="Simulation",
            labels={"figure": "Fig. 3 (N m)"},
        ),
        nm_svg="results/figures/fig3_moments.svg",
        per_kg=report(
            "results/figures/fig3_moments_per_kg.png",
            caption="../report/fig3.rst",
            category="Simulation",
            labels={"figure": "Fig. 3 (N m/kg)"},
        ),
        per_kg_svg="results/figures/fig3_moments_per_kg.svg",
    log:
        "logs/fig3/all.log",
    benchmark:
        "benchmarks/fig3/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        cases=[case_record(c) for c in CASES.index],
    script:
        "../scripts/fig3.py"


rule docs:
    """Copy the main figure and tables into docs/ for the README (snakemake --cores 2 docs)."""
    input:
        fig3="results/figures/fig3_moments.png",
        quality="results/figures/input_quality_lab_cut.png",
        tables=expand(
            "results/tables/{table}.md",
            table=[
                "kinematics_summary",
                "accuracy",
                "input_quality_lab_cut",
                "tracking_rms",
                "sim_vs_id",
                "residuals",
                "grf_quality",
            ],
        ),
    output:
        fig3="docs/figures/fig3_moments.png",
        quality="docs/figures/input_quality_lab_cut.png",
        results="docs/results.md",
    log:
        "logs/docs/all.log",
    benchmark:
        "benchmarks/docs/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
    script:
        "../scripts/docs.py"
