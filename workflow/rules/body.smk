rule anthropometry:
    """de Leva segment parameters on the case's skeleton (or body height)."""
    input:
        pose="results/{case}/pose.parquet",
    output:
        table="results/{case}/anthropometry.parquet",
        csv=report(
            "results/{case}/anthropometry.csv",
            caption="../report/anthropometry.rst",
            category="Body model",
            labels={"case": "{case}", "table": "anthropometry"},
        ),
    log:
        "logs/anthropometry/{case}.log",
    benchmark:
        "benchmarks/anthropometry/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
        inertia_source=config["body_model"]["inertia_source"],
    script:
        "../scripts/anthropometry.py"


rule inertia_table:
    """de Leva's moments of inertia beside those of the Hanavan-style solids, every case."""
    input:
        expand("results/{case}/anthropometry.parquet", case=CASES.index),
    output:
        table="results/tables/inertia_comparison.parquet",
        csv=report(
            "results/tables/inertia_comparison.csv",
            caption="../report/inertia_comparison.rst",
            category="Body model",
            labels={"table": "inertia: de Leva vs solids"},
        ),
        md="results/tables/inertia_comparison.md",
    log:
        "logs/inertia_table/all.log",
    benchmark:
        "benchmarks/inertia_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
    script:
        "../scripts/inertia_table.py"


rule model:
    """MJCF of the 16-segment model (and its foot-contact variant); both engines checked."""
    input:
        table="results/{case}/anthropometry.parquet",
    output:
        model="results/{case}/model.xml",
        contact_model="results/{case}/model_contact.xml",
    log:
        "logs/model/{case}.log",
    benchmark:
        "benchmarks/model/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
        timestep_s=config["body_model"]["timestep_s"],
        contact_friction=config["body_model"]["contact_friction"],
        contact_radius_m=config["body_model"]["contact_radius_m"],
    script:
        "../scripts/model.py"


rule com:
    """Whole-body and segment COM kinematics and angular momentum through the model."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
    output:
        com="results/{case}/com.parquet",
    log:
        "logs/com/{case}.log",
    benchmark:
        "benchmarks/com/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/com.py"


rule plot_body:
    """The model as a stick figure at three instants, with the COM path."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        com="results/{case}/com.parquet",
    output:
        png=report(
            "results/figures/{case}/stick_figure.png",
            caption="../report/stick_figure.rst",
            category="Body model",
            labels={"case": "{case}", "figure": "stick figure and COM"},
        ),
        svg="results/figures/{case}/stick_figure.svg",
    log:
        "logs/plot_body/{case}.log",
    benchmark:
        "benchmarks/plot_body/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/plot_body.py"
