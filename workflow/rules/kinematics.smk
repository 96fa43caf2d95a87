rule kinematics:
    """Smooth the pose track and differentiate it on the analysis grid."""
    input:
        pose="results/{case}/pose.parquet",
    output:
        kinematics="results/{case}/kinematics.parquet",
    log:
        "logs/kinematics/{case}.log",
    benchmark:
        "benchmarks/kinematics/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("kinematics.py"),
        case=case_params("smoothing_cutoff_hz", "window_start_s", "window_end_s"),
        analysis_rate_hz=config["kinematics"]["analysis_rate_hz"],
        smoothing=smoothing_params,
    script:
        "../scripts/kinematics.py"
