#!/usr/bin/env bash
# Run by Snakemake once, right after it creates the rules' conda environment (--sdm conda),
# inside that environment and in the working directory of the run (the repository root):
# the rules import the aclmoments package, so install it there as the README's install step
# does in a virtual environment. The pins are already in aclmoments.yaml.
set -euo pipefail
python -m pip install --no-deps -e .
