"""Snakemake script of rule benchmark: how long the workflow takes, in temporary copies of the
repository, and how fast its two dynamics stages run against their engines' bare calls
(aclmoments.studies.benchmark.run_benchmark); prints the report, writes
results/tables/benchmark.md."""

from pathlib import Path

from aclmoments import runlog
from aclmoments.formats import io
from aclmoments.studies import benchmark

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
p = sm.params
timings = benchmark.run_benchmark(
    Path(p.repo), cores=p.cores, sample=p.sample_case, scale=p.scale, repeats=p.repeats,
    trials=p.trials,
)  # fmt: skip
report = benchmark.report(timings, p.targets, cores=p.cores, sample=p.sample_case,
                          repeats=p.repeats)  # fmt: skip
print(report)
io.write_text_atomic(report, sm.output.md)
