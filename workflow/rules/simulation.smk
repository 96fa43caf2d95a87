rule simulate:
    """MuJoCo tracking simulation: knees and ankles driven by net-muscle-torque motors."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
    output:
        simulation="results/{case}/simulation.parquet",
    log:
        "logs/simulate/{case}.log",
    benchmark:
        "benchmarks/simulate/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
        simulation=SIMULATION,
    script:
        "../scripts/simulate.py"


rule tracking_table:
    """Tracking RMS (desired minus actual) per case, joint and axis, with the paper's values."""
    input:
        expand("results/{case}/simulation.parquet", case=CASES.index),
    output:
        table="results/tables/tracking_rms.parquet",
        csv=report(
            "results/tables/tracking_rms.csv",
            caption="../report/tracking_rms.rst",
            category="Simulation",
            labels={"table": "tracking RMS"},
        ),
        md="results/tables/tracking_rms.md",
    log:
        "logs/tracking_table/all.log",
    benchmark:
        "benchmarks/tracking_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
    script:
        "../scripts/tracking_table.py"


rule sim_vs_id:
    """Simulation against inverse dynamics: the paper's Fig. 2 and the comparison table."""
    input:
        simulation="results/{case}/simulation.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
        grf="results/{case}/grf.parquet",
    output:
        table="results/{case}/sim_vs_id.parquet",
        fig2=report(
            "results/figures/{case}/fig2_knee_sim_vs_id.png",
            caption="../report/fig2.rst",
            category="Cross-check",
            labels={"case": "{case}", "figure": "Fig. 2: knee valgus and rotation"},
        ),
        fig2_svg="results/figures/{case}/fig2_knee_sim_vs_id.svg",
        six=report(
            "results/figures/{case}/sim_vs_id_knee_ankle.png",
            caption="../report/sim_vs_id_six.rst",
            category="Cross-check",
            labels={"case": "{case}", "figure": "knee and ankle, all axes"},
        ),
        six_svg="results/figures/{case}/sim_vs_id_knee_ankle.svg",
    log:
        "logs/sim_vs_id/{case}.log",
    benchmark:
        "benchmarks/sim_vs_id/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/sim_vs_id.py"


rule sim_vs_id_table:
    """Peaks in 0-100 ms, RMS difference and correlation in 0-150 ms after IC, every case."""
    input:
        expand("results/{case}/sim_vs_id.parquet", case=CASES.index),
    output:
        table="results/tables/sim_vs_id.parquet",
        csv=report(
            "results/tables/sim_vs_id.csv",
            caption="../report/sim_vs_id.rst",
            category="Cross-check",
            labels={"table": "simulation vs inverse dynamics"},
        ),
        md="results/tables/sim_vs_id.md",
    log:
        "logs/sim_vs_id_table/all.log",
    benchmark:
        "benchmarks/sim_vs_id_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
    script:
        "../scripts/concat_tables.py"


rule gain_study:
    """Sweep of Kp and Kv: tracking RMS (and moment error against truth where a case has one).

    Not part of the default target: snakemake --cores 2 gain_study
    """
    input:
        model=expand("results/{case}/model.xml", case=CASES.index),
        kinematics=expand("results/{case}/kinematics.parquet", case=CASES.index),
        grf=expand("results/{case}/grf.parquet", case=CASES.index),
    output:
        table="results/tables/gain_study.parquet",
        csv="results/tables/gain_study.csv",
        md="results/tables/gain_study.md",
        heatmap=report(
            "results/figures/gain_study.png",
            caption="../report/gain_study.rst",
            category="Simulation",
            labels={"figure": "gain study"},
        ),
    log:
        "logs/gain_study/all.log",
    benchmark:
        "benchmarks/gain_study/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        cases=[case_record(c) for c in CASES.index],
        simulation=SIMULATION,
    script:
        "../scripts/gain_study.py"
