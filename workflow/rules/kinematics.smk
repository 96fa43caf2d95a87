rule kinematics:
    """Read the case's pose file (BVH through a skeleton preset, CSV, or an OpenSim model's
    inverse-kinematics motion) into model coordinates, then smooth it and differentiate it on
    the analysis grid."""
    input:
        pose=pose_file,
        preset=preset_file,
        opensim=opensim_files,
    output:
        pose="results/{case}/pose.parquet",
        kinematics="results/{case}/kinematics.parquet",
    log:
        "logs/kinematics/{case}.log",
    benchmark:
        "benchmarks/kinematics/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("kinematics.py"),
        case=import_params,
        preset_dirs=config["preset_dirs"],
        fold_warn_m=config["import"]["fold_warn_m"],
        analysis_rate_hz=config["kinematics"]["analysis_rate_hz"],
        smoothing=smoothing_params,
    script:
        "../scripts/kinematics.py"
