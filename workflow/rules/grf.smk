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
        code=CODE,
        case=case_param,
        grf=config["grf"],
    script:
        "../scripts/grf.py"


rule plot_grf:
    """GRF against time after initial contact (N and BW), and the COP path on the foot."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
    output:
        grf_png=report(
            "results/figures/{case}/grf.png",
            caption="../report/grf.rst",
            category="Ground reaction force",
            labels={"case": "{case}", "figure": "GRF"},
        ),
        grf_svg="results/figures/{case}/grf.svg",
        cop_png=report(
            "results/figures/{case}/cop.png",
            caption="../report/cop.rst",
            category="Ground reaction force",
            labels={"case": "{case}", "figure": "COP on the foot"},
        ),
        cop_svg="results/figures/{case}/cop.svg",
    log:
        "logs/plot_grf/{case}.log",
    benchmark:
        "benchmarks/plot_grf/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/plot_grf.py"


rule grf_tables:
    """The paper's Table 1 for every case, and the GRF quality (flight check) table."""
    input:
        kinematics=expand("results/{case}/kinematics.parquet", case=CASES.index),
        grf=expand("results/{case}/grf.parquet", case=CASES.index),
        truth=[CASES.loc[c, "truth_file"] for c in TRUTH_CASES],
    output:
        summary="results/tables/kinematics_summary.parquet",
        summary_csv=report(
            "results/tables/kinematics_summary.csv",
            caption="../report/kinematics_summary.rst",
            category="Ground reaction force",
            labels={"table": "Table 1: kinematics summary"},
        ),
        summary_md="results/tables/kinematics_summary.md",
        quality="results/tables/grf_quality.parquet",
        quality_csv=report(
            "results/tables/grf_quality.csv",
            caption="../report/grf_quality.rst",
            category="Ground reaction force",
            labels={"table": "GRF quality"},
        ),
        quality_md="results/tables/grf_quality.md",
    log:
        "logs/grf_tables/all.log",
    benchmark:
        "benchmarks/grf_tables/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        cases=[case_record(c) for c in CASES.index],
    script:
        "../scripts/grf_tables.py"
