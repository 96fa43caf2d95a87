rule export_opensim:
    """Coordinates, GRF and joint moments of a case as OpenSim .mot/.sto files."""
    input:
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
        simulation="results/{case}/simulation.parquet",
    output:
        coordinates="results/{case}/opensim/coordinates.mot",
        grf="results/{case}/opensim/grf.mot",
        moments="results/{case}/opensim/moments_inverse_dynamics.sto",
        sim_moments="results/{case}/opensim/moments_simulation.sto",
    log:
        "logs/export_opensim/{case}.log",
    benchmark:
        "benchmarks/export_opensim/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/export_opensim.py"


rule render_frames:
    """The model at IC, peak vertical GRF and IC + 100 ms with the GRF vector."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
    output:
        png=report(
            "results/figures/{case}/model_frames.png",
            caption="../report/model_frames.rst",
            category="Kinematics",
            labels={"case": "{case}", "figure": "model frames"},
        ),
    log:
        "logs/render_frames/{case}.log",
    benchmark:
        "benchmarks/render_frames/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=CODE,
        case=case_param,
    script:
        "../scripts/render_frames.py"
