rule simulate:
    """MuJoCo tracking simulation (knees and ankles driven by net-muscle-torque motors, every
    other joint prescribed), its comparison with the inverse dynamics, and the OpenSim
    exports of the coordinates, the GRF and both sets of joint moments."""
    input:
        model="results/{case}/model.xml",
        kinematics="results/{case}/kinematics.parquet",
        grf="results/{case}/grf.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
    output:
        simulation="results/{case}/simulation.parquet",
        sim_vs_id="results/{case}/sim_vs_id.parquet",
        opensim_coordinates="results/{case}/opensim/coordinates.mot",
        opensim_grf="results/{case}/opensim/grf.mot",
        opensim_external_loads="results/{case}/opensim/grf_external_loads.xml",
        opensim_moments="results/{case}/opensim/moments_inverse_dynamics.sto",
        opensim_sim_moments="results/{case}/opensim/moments_simulation.sto",
    log:
        "logs/simulate/{case}.log",
    benchmark:
        "benchmarks/simulate/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("simulate.py"),
        case=stage_params("simulate", "case"),
        simulation=stage_params("simulate", "simulation"),
        conventions=stage_params("simulate", "conventions"),
    script:
        "../scripts/simulate.py"


rule gain_study:
    """Sweep of Kp and Kv: tracking RMS (and moment error against truth where a case has one).

    Not part of the default target: snakemake --cores 2 gain_study
    """
    input:
        model=per_case("results/{case}/model.xml"),
        kinematics=per_case("results/{case}/kinematics.parquet"),
        grf=per_case("results/{case}/grf.parquet"),
        truth=[CASES.loc[c, "truth_file"] for c in TRUTH_CASES],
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
        code=code("gain_study.py"),
        cases=all_case_fields(CASES.index, "injured_side"),
        truth_cases=TRUTH_CASES,
        simulation={
            k: SIMULATION[k]
            for k in (
                "sweep_kp_per_s",
                "sweep_kv_Nm_s_per_rad",
                "damping_Nm_s_per_rad",
                "timestep_s",
            )
        },
    script:
        "../scripts/gain_study.py"
