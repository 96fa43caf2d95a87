from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/kinematics.smk"
include: "workflow/rules/dynamics.smk"
include: "workflow/rules/simulation.smk"
include: "workflow/rules/qc.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/groundtruth.smk"
include: "workflow/rules/benchmark.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/error_sources.smk"
include: "workflow/rules/uncertainty.smk"


rule all:
    default_target: True
    input:
        all_outputs,
