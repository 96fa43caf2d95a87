rule kinematics:
    """Read the case's pose file (BVH through a skeleton preset, CSV, an OpenSim model's
    inverse-kinematics motion, or 3-D keypoints and markers fitted by inverse kinematics) into
    model coordinates, then smooth it and differentiate it on the analysis grid."""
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
        case=stage_params("kinematics", "case"),
        preset_dirs=stage_params("kinematics", "preset_dirs"),
        fold_warn_m=stage_params("kinematics", "fold_warn_m"),
        gates=stage_params("kinematics", "gates"),
        keypoints=stage_params("kinematics", "keypoints"),
        analysis_rate_hz=stage_params("kinematics", "analysis_rate_hz"),
        smoothing=stage_params("kinematics", "smoothing"),
    script:
        "../scripts/kinematics.py"
