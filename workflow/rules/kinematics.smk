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
        code=CODE,
        case=case_param,
        analysis_rate_hz=config["kinematics"]["analysis_rate_hz"],
        smoothing=config["kinematics"]["smoothing"],
    script:
        "../scripts/kinematics.py"


rule plot_kinematics:
    """Injured-side knee and ankle angles, imported and smoothed, initial contact marked."""
    input:
        pose="results/{case}/pose.parquet",
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
    output:
        png=report(
            "results/figures/{case}/knee_ankle_angles.png",
            caption="../report/knee_ankle_angles.rst",
            category="Kinematics",
            labels={"case": "{case}", "figure": "knee and ankle angles"},
        ),
        svg="results/figures/{case}/knee_ankle_angles.svg",
    log:
        "logs/plot_kinematics/{case}.log",
    benchmark:
        "benchmarks/plot_kinematics/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/plot_kinematics.py"
