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
        code=code("export_opensim.py"),
        case=case_params(),
    script:
        "../scripts/export_opensim.py"
