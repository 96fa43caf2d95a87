rule body_model:
    """de Leva segment parameters on the case's skeleton (or body height) and the MJCF of the
    16-segment model (and its foot-contact variant); both engines checked."""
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
        model="results/{case}/model.xml",
        contact_model="results/{case}/model_contact.xml",
    log:
        "logs/body_model/{case}.log",
    benchmark:
        "benchmarks/body_model/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("body_model.py"),
        case=case_params("body_mass_kg", "height_m", "sex"),
        body_model=config["body_model"],
        engine_tolerance=1e-9,
    script:
        "../scripts/body_model.py"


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
        code=code("com.py"),
        case=case_params(),
    script:
        "../scripts/com.py"
