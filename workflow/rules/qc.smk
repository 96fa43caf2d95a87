rule qc_case:
    """Quality gates of one case: the import gates kept in pose.parquet, and the physics gates
    from the GRF (flight check, peak force, COP), the inverse dynamics (root residuals) and the
    simulation (tracking RMS). With qc.strict a failed gate stops the run here."""
    input:
        pose="results/{case}/pose.parquet",
        grf="results/{case}/grf.parquet",
        newton_euler="results/{case}/newton_euler.parquet",
        simulation="results/{case}/simulation.parquet",
    output:
        qc="results/{case}/qc.parquet",
    log:
        "logs/qc_case/{case}.log",
    benchmark:
        "benchmarks/qc_case/{case}.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("qc_case.py"),
        strict=config["qc"]["strict"],
    script:
        "../scripts/qc_case.py"


rule qc_table:
    """The quality gates of every case in one table: one row per case and gate."""
    input:
        qc=per_case("results/{case}/qc.parquet"),
    output:
        **table_set("qc", "qc", "Quality gates", "quality gates"),
    log:
        "logs/qc_table/all.log",
    benchmark:
        "benchmarks/qc_table/all.tsv"
    conda:
        "../envs/aclmoments.yaml"
    params:
        code=code("qc_table.py"),
    script:
        "../scripts/qc_table.py"
