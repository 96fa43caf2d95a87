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
        code=code("newton_euler.py"),
        case=case_params(),
        tolerance=config["newton_euler"]["engine_tolerance"],
    script:
        "../scripts/newton_euler.py"
