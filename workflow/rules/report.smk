rule case_figures:
    """Every figure of one case: knee and ankle angles, stick figures and COM, GRF and COP,
    the model rendered at three instants, the paper's Fig. 2, all six knee and ankle axes, the
    overview and the overview with uncertainty bands (one job: a figure job costs mostly its
    start-up)."""
    input:
        pose="results/{case}/pose.parquet",
        kinematics="results/{case}/kinematics.parquet",
        model="results/{case}/model.xml",
        com="results/{case}/com.parquet",
        grf="results/{case}/grf.parquet",
        simulation="results/{case}/simulation.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
        qc="results/{case}/qc.parquet",
        bands="results/{case}/uncertainty.parquet",
    output:
        **svg_outputs(
            angles_svg="results/figures/{case}/knee_ankle_angles.svg",
            stick_svg="results/figures/{case}/stick_figure.svg",
            grf_svg="results/figures/{case}/grf.svg",
            cop_svg="results/figures/{case}/cop.svg",
            fig2_svg="results/figures/{case}/fig2_knee_sim_vs_id.svg",
            six_svg="results/figures/{case}/sim_vs_id_knee_ankle.svg",
            overview_svg="results/figures/{case}/overview.svg",
            bands_svg="results/figures/{case}/overview_bands.svg",
        ),
        angles_png=case_figure(
            "knee_ankle_angles",
            "knee_ankle_angles",
            "Kinematics",
            "knee and ankle angles",
        ),
        stick_png=case_figure(
            "stick_figure", "stick_figure", "Body model", "stick figure and COM"
        ),
        grf_png=case_figure("grf", "grf", "Ground reaction force", "GRF"),
        cop_png=case_figure("cop", "cop", "Ground reaction force", "COP on the foot"),
        frames_png=case_figure(
            "model_frames", "model_frames", "Kinematics", "model frames"
        ),
        fig2_png=case_figure(
            "fig2_knee_sim_vs_id",
            "fig2",
            "Cross-check",
            "Fig. 2: knee valgus and rotation",
        ),
        six_png=case_figure(
            "sim_vs_id_knee_ankle",
            "sim_vs_id_six",
            "Cross-check",
            "knee and ankle, all axes",
        ),
        overview_png=case_figure("overview", "overview", "Simulation", "overview"),
        bands_png=case_figure(
            "overview_bands", "overview_bands", "Uncertainty", "overview with bands"
        ),
    log:
        "logs/case_figures/{case}.log",
    benchmark:
        "benchmarks/case_figures/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("case_figures.py"),
        case=case_params("injured_side", "ic_time_s", "source"),
    script:
        "../scripts/case_figures.py"


rule tables:
    """The tables across cases: the paper's Table 1, GRF quality, residuals, inertia of de
    Leva against the solids, tracking RMS, and simulation against inverse dynamics."""
    input:
        pose=per_case("results/{case}/pose.parquet"),
        kinematics=per_case("results/{case}/kinematics.parquet"),
        grf=per_case("results/{case}/grf.parquet"),
        newton_euler=per_case("results/{case}/newton_euler.parquet"),
        anthropometry=per_case("results/{case}/anthropometry.parquet"),
        simulation=per_case("results/{case}/simulation.parquet"),
        sim_vs_id=per_case("results/{case}/sim_vs_id.parquet"),
        truth=sorted({CASES.loc[c, "truth_file"] for c in TRUTH_CASES}),
    output:
        **table_set(
            "kinematics_summary",
            "kinematics_summary",
            "Ground reaction force",
            "Table 1: kinematics summary",
        ),
        **table_set(
            "grf_quality", "grf_quality", "Ground reaction force", "GRF quality"
        ),
        **table_set("residuals", "residuals", "Cross-check", "residuals"),
        **table_set(
            "inertia_comparison",
            "inertia_comparison",
            "Body model",
            "inertia: de Leva vs solids",
        ),
        **table_set("tracking_rms", "tracking_rms", "Simulation", "tracking RMS"),
        **table_set(
            "sim_vs_id", "sim_vs_id", "Cross-check", "simulation vs inverse dynamics"
        ),
    log:
        "logs/tables/all.log",
    benchmark:
        "benchmarks/tables/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("tables.py"),
        cases=all_case_fields(
            CASES.index,
            "injured_side",
            "body_mass_kg",
            "height_m",
            "sex",
            "paper_reference",
            "truth_file",
        ),
        ic_peak_window_s=config["grf"]["ic_peak_window_s"],
    script:
        "../scripts/tables.py"


rule fig3:
    """The paper's Fig. 3: knee and ankle moments of all cases, N m and N m/kg."""
    input:
        simulation=per_case("results/{case}/simulation.parquet"),
        grf=per_case("results/{case}/grf.parquet"),
    output:
        **svg_outputs(
            nm_svg="results/figures/fig3_moments.svg",
            per_kg_svg="results/figures/fig3_moments_per_kg.svg",
        ),
        nm=report(
            "results/figures/fig3_moments.png",
            caption="../report/fig3.rst",
            category="Simulation",
            labels={"figure": "Fig. 3 (N m)"},
        ),
        per_kg=report(
            "results/figures/fig3_moments_per_kg.png",
            caption="../report/fig3.rst",
            category="Simulation",
            labels={"figure": "Fig. 3 (N m/kg)"},
        ),
    log:
        "logs/fig3/all.log",
    benchmark:
        "benchmarks/fig3/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("fig3.py"),
        cases=all_case_fields(CASES.index, "injured_side", "body_mass_kg", "source"),
    script:
        "../scripts/fig3.py"


rule docs:
    """Copy the main figure and tables into docs/ for the README (snakemake --cores 2 docs)."""
    input:
        fig3="results/figures/fig3_moments.png",
        fig3_bands="results/figures/fig3_moments_bands.png",
        quality="results/figures/input_quality_lab_cut.png",
        tables=expand(
            "results/tables/{table}.md",
            table=[
                "kinematics_summary",
                "accuracy_shipped",
                "input_quality_lab_cut",
                "tracking_rms",
                "sim_vs_id",
                "residuals",
                "grf_quality",
                "peaks_with_intervals",
                "uncertainty_coverage",
            ],
        ),
    output:
        fig3="docs/figures/fig3_moments.png",
        fig3_bands="docs/figures/fig3_moments_bands.png",
        quality="docs/figures/input_quality_lab_cut.png",
        results="docs/results.md",
    log:
        "logs/docs/all.log",
    benchmark:
        "benchmarks/docs/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("docs.py"),
    script:
        "../scripts/docs.py"


rule grf_vs_measured:
    """The Newton's-law GRF and the moments computed with it, scored against the measured
    force of every case that has one (and against OpenSim's inverse dynamics where given).
    """
    input:
        **measured_inputs(MEASURED_CASES),
        reference=reference_files(MEASURED_CASES),
    output:
        **table_set(
            "grf_vs_measured",
            "grf_vs_measured_table",
            "Ground reaction force",
            "estimated against measured GRF",
        ),
    log:
        "logs/grf_vs_measured/all.log",
    benchmark:
        "benchmarks/grf_vs_measured/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("grf_vs_measured.py"),
        cases=all_case_fields(
            MEASURED_CASES,
            "injured_side",
            "body_mass_kg",
            "height_m",
            "reference_moments_file",
        ),
    script:
        "../scripts/grf_vs_measured.py"


rule grf_vs_measured_figure:
    """Estimated against measured GRF of one case, and the knee and ankle moments of each."""
    input:
        pose="results/{case}/pose.parquet",
        grf="results/{case}/grf.parquet",
        grf_estimated="results/{case}/grf_estimated.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
        newton_euler_estimated="results/{case}/newton_euler_estimated.parquet",
        reference=lambda wildcards: reference_files([wildcards.case]),
    output:
        **svg_outputs(svg="results/figures/{case}/grf_vs_measured.svg"),
        png=case_figure(
            "grf_vs_measured",
            "grf_vs_measured",
            "Ground reaction force",
            "estimated against measured GRF",
        ),
    log:
        "logs/grf_vs_measured_figure/{case}.log",
    benchmark:
        "benchmarks/grf_vs_measured_figure/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("grf_vs_measured_figure.py"),
        case=case_params("injured_side", "body_mass_kg", "height_m", "source"),
    script:
        "../scripts/grf_vs_measured_figure.py"
