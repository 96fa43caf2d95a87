# A SLURM cluster through snakemake-executor-plugin-slurm (pinned in requirements-slurm.txt):
#   snakemake --profile profiles/slurm
# Cluster settings and resources only; the workflow's configuration stays in config/.
# Set your account and partition below, or per run with --default-resources.

# Submit jobs with sbatch and follow them with squeue/sacct.
executor: slurm
# At most this many cluster jobs queued or running at once.
jobs: 100
# Outputs may show up late on a shared file system: wait this long (s) before failing a job.
latency-wait: 60
# Resubmit a failed job once (a node failure should not stop a large run).
retries: 1
# Rerun jobs whose output a killed run left incomplete.
rerun-incomplete: true
# Print the shell command of a job when it runs.
printshellcmds: true
# When a job fails, print its log file.
show-failed-logs: true

# Resources of every job unless set below: memory (MB), wall time (min), one thread.
default-resources:
  mem_mb: 1000
  runtime: 10
  cpus_per_task: 1
  # slurm_account: my_account
  # slurm_partition: my_partition

# Per rule: the measured peak memory per job is 0.2-0.5 GB (benchmarks/*/*.tsv, column
# max_rss) and the run time a few seconds; these leave ample headroom.
# dynamics grows linearly with the trial's length (the consistent GRF fit is banded): a
# looped 60 s copy of the sample case (120 Hz) peaked at 973 MB in 17 CPU s (478 MB for 20 s,
# where the dense fit took 2103 MB; 0.28 GB for the shipped 1-2 s cases); the GRF estimate
# alone of a synthetic 60 s run takes 0.22-0.34 GB and 0.8-19 s
# (python -m aclmoments.studies.long_trials 5 20 60 [--search]).
# 1500 MB holds trials to about 100 s.
set-resources:
  kinematics:
    mem_mb: 1000
    runtime: 10
  dynamics:
    mem_mb: 1500
    runtime: 15
  dynamics_measured:
    mem_mb: 1500
    runtime: 15
  simulate:
    mem_mb: 1500
    runtime: 15
  qc_case:
    mem_mb: 1000
    runtime: 10
  qc_table:
    mem_mb: 1000
    runtime: 10
  case_figures:
    mem_mb: 2000
    runtime: 15
  tables:
    mem_mb: 2000
    runtime: 20
  fig3:
    mem_mb: 2000
    runtime: 20
  grf_vs_measured:
    mem_mb: 1000
    runtime: 10
  grf_vs_measured_figure:
    mem_mb: 2000
    runtime: 10
  accuracy_table:
    mem_mb: 1000
    runtime: 10
  input_quality:
    mem_mb: 1000
    runtime: 10
  gain_study:
    mem_mb: 2000
    runtime: 120
  groundtruth:
    mem_mb: 4000
    runtime: 240
  # One batch of uncertainty draws (uncertainty.batch_size of them, about 0.1-0.2 s each on
  # the shipped cases). Their kinematics are smoothed a few draws at a time, so memory stays
  # bounded on long trials: a batch of 20 draws of the 60 s looped sample case (120 Hz)
  # peaked at 1114 MB in 44 CPU s (snakemake --cores 2 benchmark, "Whole build of a long
  # trial"), where smoothing all 20 at once took 2230 MB.
  uncertainty_draws:
    mem_mb: 1500
    runtime: 20
  uncertainty:
    mem_mb: 1000
    runtime: 10
  uncertainty_tables:
    mem_mb: 1000
    runtime: 10
  uncertainty_fig3:
    mem_mb: 2000
    runtime: 10

# Every job is single-threaded (NumPy's BLAS is not worth threading at these sizes).
set-threads:
  kinematics: 1
  dynamics: 1
  dynamics_measured: 1
  simulate: 1
  case_figures: 1
  uncertainty_draws: 1

# One case's chain (kinematics -> dynamics -> simulate -> quality gates) runs as one cluster
# job: four short jobs cost one queue wait instead of four (a case with a measured force: its
# dynamics_measured job and the figure of its estimate against the force plate, too). The
# case's figures wait for its uncertainty bands, whose batches of draws run as jobs of their
# own (in parallel), so the figure job is a job of its own too.
groups:
  kinematics: case
  dynamics: case
  dynamics_measured: case
  grf_vs_measured_figure: case
  simulate: case
  qc_case: case
# Cases per cluster job: raise it to pack several cases into one job (e.g. 10 for 1,000 cases).
group-components:
  case: 1
