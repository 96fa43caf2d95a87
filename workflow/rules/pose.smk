rule import_pose:
    """Read the case's pose file (BVH through a skeleton preset, or CSV) into model coordinates."""
    input:
        pose=pose_file,
        preset=preset_file,
    output:
        pose="results/{case}/pose.parquet",
    log:
        "logs/import_pose/{case}.log",
    benchmark:
        "benchmarks/import_pose/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("import_pose.py"),
        case=case_params(
            "format",
            "skeleton_preset",
            "metres_per_unit",
            "up_axis",
            "frame_rate_hz",
            "drop_first_frame",
        ),
        preset_dirs=config["preset_dirs"],
        fold_warn_m=config["import"]["fold_warn_m"],
    script:
        "../scripts/import_pose.py"
