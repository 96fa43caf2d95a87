rule dynamics:
    """The body model (de Leva anthropometry on the case's skeleton or body height, the MJCF of
    the 16-segment model and its foot-contact variant, both engines checked), its COM
    kinematics, the ground reaction force with contact phases and COP, and the Newton-Euler
    inverse dynamics (Pinocchio, checked against MuJoCo) with the root residuals."""
    input:
        pose="results/{case}/pose.parquet",
        kinematics="results/{case}/kinematics.parquet",
    output:
        anthropometry="results/{case}/anthropometry.parquet",
        anthropometry_csv=report(
            "results/{case}/anthropometry.csv",
            caption="../report/anthropometry.rst",
            category="Body model",
            labels={"case": "{case}", "table": "anthropometry"},
        ),
        model="results/{case}/model.xml",
        contact_model="results/{case}/model_contact.xml",
        com="results/{case}/com.parquet",
        grf="results/{case}/grf.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
        applied_loads="results/{case}/applied_loads.parquet",
    log:
        "logs/dynamics/{case}.log",
    benchmark:
        "benchmarks/dynamics/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("dynamics.py"),
        case=stage_params("dynamics", "case"),
        body_model=stage_params("dynamics", "body_model"),
        model_tolerance=stage_params("dynamics", "model_tolerance"),
        grf=stage_params("dynamics", "grf"),
        engine_tolerance=stage_params("dynamics", "engine_tolerance"),
        gates=stage_params("dynamics", "gates"),
        cop_shift_m=stage_params("dynamics", "cop_shift_m"),
        conventions=stage_params("dynamics", "conventions"),
    script:
        "../scripts/dynamics.py"


if MEASURED_CASES:

    ruleorder: dynamics_measured > dynamics

    use rule dynamics as dynamics_measured with:
        input:
            unpack(force_files),
            pose="results/{case}/pose.parquet",
            kinematics="results/{case}/kinematics.parquet",
        output:
            anthropometry="results/{case}/anthropometry.parquet",
            anthropometry_csv=report(
                "results/{case}/anthropometry.csv",
                caption="../report/anthropometry.rst",
                category="Body model",
                labels={"case": "{case}", "table": "anthropometry"},
            ),
            model="results/{case}/model.xml",
            contact_model="results/{case}/model_contact.xml",
            com="results/{case}/com.parquet",
            grf="results/{case}/grf.parquet",
            newton_euler="results/{case}/newton_euler.parquet",
            applied_loads="results/{case}/applied_loads.parquet",
            grf_estimated="results/{case}/grf_estimated.parquet",
            newton_euler_estimated="results/{case}/newton_euler_estimated.parquet",
        wildcard_constraints:
            case="|".join(MEASURED_CASES),
        params:
            code=code("dynamics.py"),
            case=stage_params("dynamics", "case"),
            body_model=stage_params("dynamics", "body_model"),
            model_tolerance=stage_params("dynamics", "model_tolerance"),
            grf=stage_params("dynamics", "grf"),
            measured=stage_params("dynamics", "measured"),
            engine_tolerance=stage_params("dynamics", "engine_tolerance"),
            gates=stage_params("dynamics", "gates"),
