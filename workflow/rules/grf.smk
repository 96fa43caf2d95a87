rule grf:
    """Ground reaction force from the whole-body COM acceleration, contact phases, COP."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        com="results/{case}/com.parquet",
    output:
        grf="results/{case}/grf.parquet",
    log:
        "logs/grf/{case}.log",
    benchmark:
        "benchmarks/grf/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("grf.py"),
        case=case_params("injured_side", "ic_time_s", "contact_end_s", "cop_method"),
        grf=grf_params,
    script:
        "../scripts/grf.py"
