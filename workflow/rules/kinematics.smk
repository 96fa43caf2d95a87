rule kinematics:
    """Read the case's pose file (BVH through a skeleton preset, or CSV) into model
    coordinates, then smooth it and differentiate it on the analysis grid."""
    input:
        pose=pose_file,
        preset=preset_file,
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
        case=case_params(
            "format",
            "skeleton_preset",
            "metres_per_unit",
            "up_axis",
            "frame_rate_hz",
            "drop_first_frame",
            "smoothing_cutoff_hz",
            "window_start_s",
            "window_end_s",
            "height_m",
            "ic_time_s",
            "contact_end_s",
        ),
        preset_dirs=config["preset_dirs"],
        fold_warn_m=config["import"]["fold_warn_m"],
        analysis_rate_hz=config["kinematics"]["analysis_rate_hz"],
        smoothing=smoothing_params,
    script:
        "../scripts/kinematics.py"
