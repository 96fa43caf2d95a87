rule uncertainty_draws:
    """One batch of perturbed re-runs of a case's load and inverse-dynamics chain (pose
    error of the case's quality, body mass and segment parameters, IC, COP, smoothing
    cutoff): batches 000, 001, ... with every source, and the one-source batches of the
    variance shares (batch "shares"). Batches are separate jobs, so a cluster runs them in
    parallel."""
    input:
        unpack(uncertainty_inputs),
    output:
        draws="results/{case}/uncertainty/draws_{batch}.parquet",
        summary="results/{case}/uncertainty/summary_{batch}.parquet",
    log:
        "logs/uncertainty_draws/{case}_{batch}.log",
    benchmark:
        "benchmarks/uncertainty_draws/{case}_{batch}.tsv"
    wildcard_constraints:
        batch="[0-9]{3}|shares",
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("uncertainty_draws.py"),
        case=case_params(
            "body_mass_kg",
            "height_m",
            "sex",
            "injured_side",
            "ic_time_s",
            "contact_end_s",
            "cop_method",
            "smoothing_cutoff_hz",
        ),
        analysis_rate_hz=config["kinematics"]["analysis_rate_hz"],
        smoothing=smoothing_params,
        body_model=config["body_model"],
        grf=grf_params,
        conventions=config["conventions"],
        uncertainty=uncertainty_params,
        quality=quality_params,
        body_mismatch=body_mismatch_params,
    script:
        "../scripts/uncertainty_draws.py"


rule uncertainty:
    """The uncertainty bands of a case: percentiles of the draws of every knee and ankle
    moment and GRF component against time after IC, the peaks with 90 % intervals and the
    variance share of each error source, and Table 1 with intervals."""
    input:
        **calibration_input(),
        draws=uncertainty_batch_files("draws"),
        summary=uncertainty_batch_files("summary"),
        shares="results/{case}/uncertainty/draws_shares.parquet",
    output:
        bands="results/{case}/uncertainty.parquet",
        peaks="results/{case}/uncertainty_peaks.parquet",
        table1="results/{case}/uncertainty_table1.parquet",
    log:
        "logs/uncertainty/{case}.log",
    benchmark:
        "benchmarks/uncertainty/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("uncertainty.py"),
        case=case_params("injured_side", "height_m"),
        quality=lambda w: case_quality(w.case),
        design=lambda w: case_design(w.case),
        measured_loads=lambda w: w.case in MEASURED_CASES,
        calibration={
            k: UNCERTAINTY[k]
            for k in (
                "calibration_pool_s",
                "calibration_widening",
                "coverage_window_s",
                "coverage_target",
            )
        },
    script:
        "../scripts/uncertainty.py"


rule calibration_check:
    """How the calibrated bands transfer to a design they have not seen: leave-one-design-out
    coverage on every validation draw of the calibration file."""
    input:
        **calibration_input(),
    output:
        **table_set(
            "calibration_check",
            "calibration_check",
            "Uncertainty",
            "calibrated bands, leave-one-design-out",
        ),
    log:
        "logs/calibration_check/all.log",
    benchmark:
        "benchmarks/calibration_check/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("calibration_check.py"),
        pool_s=UNCERTAINTY["calibration_pool_s"],
        coverage_window_s=UNCERTAINTY["coverage_window_s"],
        coverage_target=UNCERTAINTY["coverage_target"],
        widening=UNCERTAINTY["calibration_widening"],
    script:
        "../scripts/calibration_check.py"


rule calibration_on_plates:
    """The calibrated bands of the Newton's-law estimate of every case with a measured force
    against the moments of the plate's loads: the bands' check on real data."""
    input:
        **calibration_input(),
        newton_euler=per_case("results/{case}/newton_euler.parquet", MEASURED_CASES),
        newton_euler_estimated=per_case(
            "results/{case}/newton_euler_estimated.parquet", MEASURED_CASES
        ),
        grf=per_case("results/{case}/grf.parquet", MEASURED_CASES),
        grf_estimated=per_case("results/{case}/grf_estimated.parquet", MEASURED_CASES),
        model=per_case("results/{case}/model.xml", MEASURED_CASES),
        kinematics=per_case("results/{case}/kinematics.parquet", MEASURED_CASES),
    output:
        **table_set(
            "calibration_on_plates",
            "calibration_on_plates",
            "Uncertainty",
            "calibrated bands on force plates",
        ),
    log:
        "logs/calibration_on_plates/all.log",
    benchmark:
        "benchmarks/calibration_on_plates/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("calibration_on_plates.py"),
        cases=all_case_fields(MEASURED_CASES, "injured_side", "height_m"),
        qualities=[case_quality(c) for c in MEASURED_CASES],
        conventions=config["conventions"],
        calibration={
            k: UNCERTAINTY[k]
            for k in (
                "calibration_pool_s",
                "calibration_widening",
                "coverage_window_s",
                "coverage_target",
            )
        },
    script:
        "../scripts/calibration_on_plates.py"


rule uncertainty_tables:
    """Table 1 and the peak moments with 90 % intervals and variance shares across cases,
    and the coverage of the truth by the bands of the truth cases."""
    input:
        peaks=per_case("results/{case}/uncertainty_peaks.parquet"),
        table1=per_case("results/{case}/uncertainty_table1.parquet"),
        bands=per_case("results/{case}/uncertainty.parquet", TRUTH_CASES),
        truth=[CASES.loc[c, "truth_file"] for c in TRUTH_CASES],
    output:
        **table_set(
            "peaks_with_intervals",
            "peaks_with_intervals",
            "Uncertainty",
            "Table 1 and peaks with 90 % intervals",
        ),
        **table_set(
            "uncertainty_coverage",
            "uncertainty_coverage",
            "Uncertainty",
            "coverage of the truth",
        ),
    log:
        "logs/uncertainty_tables/all.log",
    benchmark:
        "benchmarks/uncertainty_tables/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("uncertainty_tables.py"),
        truth_cases=all_case_fields(
            TRUTH_CASES, "injured_side", "body_mass_kg", "height_m"
        ),
        conventions=config["conventions"],
        coverage_window_s=config["uncertainty"]["coverage_window_s"],
        coverage_target=config["uncertainty"]["coverage_target"],
    script:
        "../scripts/uncertainty_tables.py"


rule uncertainty_fig3:
    """The paper's Fig. 3 with the uncertainty bands of every case (inverse dynamics)."""
    input:
        bands=per_case("results/{case}/uncertainty.parquet"),
    output:
        **svg_outputs(nm_svg="results/figures/fig3_moments_bands.svg"),
        nm=report(
            "results/figures/fig3_moments_bands.png",
            caption="../report/fig3_bands.rst",
            category="Uncertainty",
            labels={"figure": "Fig. 3 with bands (N m)"},
        ),
        per_kg=report(
            "results/figures/fig3_moments_bands_per_kg.png",
            caption="../report/fig3_bands.rst",
            category="Uncertainty",
            labels={"figure": "Fig. 3 with bands (N m/kg)"},
        ),
    log:
        "logs/uncertainty_fig3/all.log",
    benchmark:
        "benchmarks/uncertainty_fig3/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("uncertainty_figures.py"),
        cases=all_case_fields(CASES.index, "injured_side"),
    script:
        "../scripts/uncertainty_figures.py"
