"""Built copies of the repository, one per session, shared by the workflow tests.

``built`` is the smoke run (config/test/: the sample case, one ground-truth case and the case
with a measured force, fewer uncertainty draws), part of every ``python -m pytest``.
``built_full`` is the default run of every shipped case (with the same fewer draws), only for
the tests marked ``full`` (``python -m pytest -m full``). A test that changes a copy restores
it (``repo_copy.edited_config``, ``repo_copy.edited_sheet``).

The runs that the selected tests need start in the background as soon as the tests are
collected, one after another and at a lower CPU priority, so that they use the core the other
tests leave idle; the tests that need a run come after all others, and its fixture waits for
it."""

import os
import signal
import subprocess
import threading
from pathlib import Path

# One BLAS thread in the test process, as Snakemake gives each job (threads: 1): the builds run
# beside the tests on the same cores, and OpenBLAS threads that outnumber the cores wait on
# each other (with two, the GRF, loads and ground-truth tests took 15-30 % longer on a busy
# 2-core machine). Set before NumPy loads OpenBLAS.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest  # noqa: E402
from repo_copy import (  # noqa: E402
    SNAKEMAKE,
    copy_repo,
    setup_doubled_frame_time,
    setup_full,
    setup_smoke,
)

#: Fixture -> setup of its copy. The runs go one after another in this order, and so do the
#: tests that need them (after all others).
SETUPS = {
    "built": setup_smoke,
    "built_full": setup_full,
    "doubled_frame_time": setup_doubled_frame_time,
}
#: Niceness of the background runs (the tests beside them come first).
NICENESS = 10


class BackgroundRun:
    """Snakemake on a fresh copy of the repository (set up by ``setup``), in the background."""

    def __init__(self, dest: Path, setup):
        self.repo = dest / "repo"
        self.log = dest / "snakemake.log"
        self.setup = setup
        self.proc = None
        self.error = None
        self.started = threading.Event()

    def start(self) -> None:
        try:
            self.args = self.setup(copy_repo(self.repo))
            env = {**os.environ, "PYTHONPATH": str(self.repo / "src")}
            with open(self.log, "w") as log:
                self.proc = subprocess.Popen(
                    ["nice", "-n", str(NICENESS), *SNAKEMAKE, *self.args],
                    cwd=self.repo,
                    env=env,
                    stdout=log,
                    stderr=subprocess.STDOUT,
                    # Its own process group (to stop it), in the session of the tests: the
                    # kernel weighs niceness within a session's group.
                    process_group=0,
                )
        except Exception as exc:  # raised by the fixture, in the tests that need the copy
            self.error = exc
        finally:
            self.started.set()

    def result(self) -> Path:
        """The copy, once its run has finished (it must succeed)."""
        self.started.wait()
        if self.error is not None:
            raise self.error
        try:
            status = self.proc.wait(timeout=1800)
        except subprocess.TimeoutExpired:
            self.stop()
            raise
        if status != 0:
            raise AssertionError(
                f"snakemake {' '.join(self.args)} in {self.repo} failed:\n{self.log.read_text()}"
            )
        return self.repo

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            self.proc.wait(timeout=60)


RUNS: dict[str, BackgroundRun] = {}
STOPPING = threading.Event()
STARTING = threading.Lock()


def _in_turn(runs: list[BackgroundRun]) -> None:
    """Start each run when the one before has finished (the two cores go to one run)."""
    for run in runs:
        with STARTING:
            if STOPPING.is_set():
                run.error = RuntimeError("the session ended before this run started")
                run.started.set()
                continue
            run.start()
        if run.proc is not None:
            run.proc.wait()


def _needed(item) -> set[str]:
    """The fixtures of SETUPS that a test uses (through ``each_build`` too)."""
    names = set(item.fixturenames)
    callspec = getattr(item, "callspec", None)
    if callspec is not None and "each_build" in callspec.params:
        names.add(callspec.params["each_build"])
    return names & set(SETUPS)


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(session, config, items):
    """After the marker selection: start the runs the selected tests need, and move those
    tests to the end."""
    order = list(SETUPS)
    last = {item: [order.index(n) for n in _needed(item)] for item in items}
    items.sort(key=lambda item: max(last[item], default=-1))
    if config.option.collectonly:
        return
    factory = config._tmp_path_factory  # the tmp_path_factory fixture's (pytest_configure)
    for name in order:
        if any(order.index(name) in needs for needs in last.values()):
            RUNS[name] = BackgroundRun(factory.mktemp(name), SETUPS[name])
    if RUNS:
        threading.Thread(target=_in_turn, args=(list(RUNS.values()),), daemon=True).start()


def pytest_sessionfinish(session):
    with STARTING:
        STOPPING.set()
    for run in RUNS.values():
        run.stop()


def _run(request, name: str) -> Path:
    if name not in RUNS:  # requested dynamically by a test the collection did not see
        RUNS[name] = BackgroundRun(request.config._tmp_path_factory.mktemp(name), SETUPS[name])
        RUNS[name].start()
    return RUNS[name].result()


@pytest.fixture(scope="session")
def built(request) -> Path:
    """The smoke configuration's run: ``results/<case>/*.parquet`` of the cases of
    config/test/cases.tsv, and the tables, figures and bands of the default target."""
    return _run(request, "built")


@pytest.fixture(scope="session")
def built_full(request) -> Path:
    """The default run of every case of config/cases.tsv, with the smoke configuration's
    uncertainty draws."""
    return _run(request, "built_full")


@pytest.fixture(scope="session")
def doubled_frame_time(request) -> Path:
    """The sample case alone with its Frame Time doubled, built to its quality gates and
    figures (``repo_copy.setup_doubled_frame_time``)."""
    return _run(request, "doubled_frame_time")


@pytest.fixture(
    params=["built", pytest.param("built_full", marks=pytest.mark.full)], ids=["smoke", "full"]
)
def each_build(request) -> Path:
    """The smoke run, and (marked ``full``) the default run of every shipped case: a test of
    a built workflow takes this to run on both."""
    return request.getfixturevalue(request.param)
