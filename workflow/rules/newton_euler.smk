rule newton_euler:
    """Inverse-dynamics joint moments (Pinocchio, checked against MuJoCo) and root residuals."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
        com="results/{case}/com.parquet",
    output:
        newton_euler="results/{case}/newton_euler.parquet",
    log:
        "logs/newton_euler/{case}.log",
    benchmark:
        "benchmarks/newton_euler/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
        tolerance=config["newton_euler"]["engine_tolerance"],
    script:
        "../scripts/newton_euler.py"


rule residual_table:
    """Root residuals over contact and the engine agreement, one row per case."""
    input:
        expand("results/{case}/newton_euler.parquet", case=CASES.index),
    output:
        table="results/tables/residuals.parquet",
        csv=report(
            "results/tables/residuals.csv",
            caption="../report/residuals.rst",
            category="Cross-check",
            labels={"table": "residuals"},
        ),
        md="results/tables/residuals.md",
    log:
        "logs/residual_table/all.log",
    benchmark:
        "benchmarks/residual_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
    script:
        "../scripts/residual_table.py"
