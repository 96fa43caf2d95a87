# Smoke configuration: the test suite's build (tests/conftest.py) and a quick check of a
# change. It is merged over config/config.yaml:
#   snakemake --cores 2 --configfile config/test/config.yaml
# Three cases (config/test/cases.tsv: the sample case, one ground-truth case and the case with
# a measured force) and fewer uncertainty draws; see config/README.md.
cases: config/test/cases.tsv

uncertainty:
  draws: 4
  batch_size: 4
  share_draws: 2
  body_variants: 2
