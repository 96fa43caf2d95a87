# Snakemake reads this profile on every run from the repository root (a workflow profile):
# settings for running on this machine. Command-line options override it; so does
# --workflow-profile none. For a cluster add --profile profiles/slurm (see the README).

# Use two cores, as the README and the test suite do.
cores: 2
# Rerun jobs whose output a killed run left incomplete instead of stopping.
rerun-incomplete: true
# Print the shell command of a job when it runs (the few rules with one).
printshellcmds: true
# When a job fails, print its log file.
show-failed-logs: true
