"""Copies of the repository for the workflow tests: copy, configure (through YAML), run
Snakemake, read the plan, and edit the configuration or the cases sheet with a restore.

The fixtures that build such copies (``built``, the smoke configuration's run, and
``built_full``, the default run of every shipped case) are in ``conftest.py``; the setups of
their copies (``setup_*``) are here."""

import atexit
import json
import os
import queue
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
from collections.abc import Iterator, Mapping
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import yaml
from snakemake.utils import update_config

REPO = Path(__file__).resolve().parents[1]
#: The smoke configuration (merged over config/config.yaml, as ``--configfile`` is).
SMOKE_CONFIG = REPO / "config" / "test" / "config.yaml"
IGNORE = shutil.ignore_patterns(
    ".git",
    ".snakemake",
    "results",
    "logs",
    "benchmarks",
    ".pytest_cache",
    ".ruff_cache",
    ".venv",
)
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def copy_repo(dest: Path) -> Path:
    shutil.copytree(REPO, dest, ignore=IGNORE)
    return dest


class SnakemakeServer:
    """A process of ``snakemake_server.py``: ``python -m snakemake`` with Snakemake already
    imported, forked for each invocation (one at a time)."""

    def __init__(self):
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        self.proc = subprocess.Popen(
            [sys.executable, str(Path(__file__).with_name("snakemake_server.py"))],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            process_group=0,  # with its children, to stop them on a timeout
        )
        assert json.loads(self.proc.stdout.readline()) == {"ready": True}

    def run(self, args, cwd, env, timeout) -> subprocess.CompletedProcess:
        with tempfile.TemporaryDirectory() as tmp:
            out, err = Path(tmp) / "stdout", Path(tmp) / "stderr"
            request = {"args": [str(a) for a in args], "cwd": str(cwd), "env": env,
                       "stdout": str(out), "stderr": str(err)}  # fmt: skip
            self.proc.stdin.write(json.dumps(request) + "\n")
            self.proc.stdin.flush()
            ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
            if not ready:
                self.stop()
                raise subprocess.TimeoutExpired(args, timeout)
            answer = json.loads(self.proc.stdout.readline())
            return subprocess.CompletedProcess(
                args, answer["returncode"], out.read_text(errors="replace"),
                err.read_text(errors="replace"),
            )  # fmt: skip

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()


#: Idle servers; at most MAX_SERVERS at once (they run beside each other in run_all).
_IDLE: queue.LifoQueue = queue.LifoQueue()
_SERVERS: list[SnakemakeServer] = []
_SERVERS_LOCK = threading.Lock()
MAX_SERVERS = 2


def _snakemake(args, cwd, env, timeout) -> subprocess.CompletedProcess:
    """``python -m snakemake *args`` in ``cwd`` with ``env``, by a server."""
    with _SERVERS_LOCK:
        if _IDLE.empty() and len(_SERVERS) < MAX_SERVERS:
            _SERVERS.append(SnakemakeServer())
            _IDLE.put(_SERVERS[-1])
    server = _IDLE.get()
    try:
        proc = server.run(args[len(SNAKEMAKE) :], cwd, env, timeout)
    except BaseException:
        with _SERVERS_LOCK:
            _SERVERS.remove(server)
        server.stop()
        raise
    _IDLE.put(server)
    return subprocess.CompletedProcess(args, proc.returncode, proc.stdout, proc.stderr)


@atexit.register
def _stop_servers() -> None:
    for server in _SERVERS:
        server.proc.stdin.close()
        server.proc.wait(timeout=60)


def run(args, cwd, check=True):
    """Run a command in ``cwd``; a copy of the repository runs its own copy of the package.
    Snakemake (``SNAKEMAKE``) runs as a fork of a server that has imported it."""
    env = {**os.environ, "PYTHONPATH": str(Path(cwd) / "src")}
    if list(args[: len(SNAKEMAKE)]) == SNAKEMAKE:
        proc = _snakemake(list(args), cwd, env, timeout=900)
    else:
        proc = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, args))} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def run_all(commands, check=True):
    """Run the commands ``(args, cwd)`` at the same time (each as :func:`run` does); their
    results in order."""
    with ThreadPoolExecutor(max_workers=len(commands)) as pool:
        return list(pool.map(lambda command: run(*command, check=check), commands))


def job_stats(out: str) -> dict[str, int]:
    """Rule -> number of jobs in the "Job stats" of Snakemake's output (none: {})."""
    if "Job stats:" not in out:
        assert "Nothing to be done" in out, out
        return {}
    jobs = {}
    for line in out.split("Job stats:", 1)[1].splitlines()[3:]:
        parts = line.split()
        if len(parts) != 2 or parts[0] == "total":
            break
        jobs[parts[0]] = int(parts[1])
    return jobs


def planned_jobs(repo, *args) -> dict[str, int]:
    """Rule -> number of jobs that ``snakemake -n`` plans in ``repo`` (none: {})."""
    return job_stats(run([*SNAKEMAKE, "-n", *(args or ("--cores", "2"))], repo).stdout)


# --------------------------------------------------------------------------------------------
# The configuration (config/config.yaml of a copy), through YAML
# --------------------------------------------------------------------------------------------


def config_path(repo: Path) -> Path:
    return repo / "config" / "config.yaml"


def load_config(repo: Path) -> dict[str, Any]:
    return yaml.safe_load(config_path(repo).read_text())


def smoke_config() -> dict[str, Any]:
    return yaml.safe_load(SMOKE_CONFIG.read_text())


def write_config(repo: Path, config: Mapping[str, Any]) -> None:
    config_path(repo).write_text(yaml.safe_dump(dict(config), sort_keys=False))


def merge_config(repo: Path, overrides: Mapping[str, Any]) -> None:
    """Merge ``overrides`` into the copy's config/config.yaml as ``--configfile`` merges a
    file over the Snakefile's ``configfile:`` (Snakemake's own recursive update)."""
    config = load_config(repo)
    update_config(config, overrides)
    write_config(repo, config)


def _set(config: dict[str, Any], key: str, value: Any) -> None:
    """Set the dotted ``key`` (list items by index, e.g. ``simulation.sweep_kp_per_s.0``).
    Every part but the last must exist; the last may be new (a key that takes the schema's
    default), but the value must change."""
    *parents, last = key.split(".")
    node: Any = config
    for part in parents:
        node = node[int(part)] if isinstance(node, list) else node[part]
    if isinstance(node, list):
        index = int(last)
        assert node[index] != value, f"{key} is already {value!r}"
        node[index] = value
    else:
        assert node.get(last, object()) != value, f"{key} is already {value!r}"
        node[last] = value


@contextmanager
def edited_config(repo: Path, changes: Mapping[str, Any]) -> Iterator[dict[str, Any]]:
    """The copy's config/config.yaml with each dotted key of ``changes`` set to its value
    (loaded, changed and dumped as YAML), restored afterwards; yields the changed config."""
    path = config_path(repo)
    original = path.read_text()
    config = yaml.safe_load(original)
    for key, value in changes.items():
        _set(config, key, value)
    write_config(repo, config)
    try:
        yield config
    finally:
        path.write_text(original)


# --------------------------------------------------------------------------------------------
# The cases sheet of a copy (the config's ``cases``)
# --------------------------------------------------------------------------------------------


def sheet_path(repo: Path) -> Path:
    return repo / load_config(repo)["cases"]


def read_sheet(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    """Header and rows (column -> cell; missing trailing cells empty) of a cases sheet."""
    lines = path.read_text().splitlines()
    header = lines[0].split("\t")
    rows = []
    for line in lines[1:]:
        if not line.strip() or line.startswith("#"):
            continue
        cells = line.split("\t")
        rows.append({h: cells[i] if i < len(cells) else "" for i, h in enumerate(header)})
    return header, rows


def write_sheet(path: Path, header: list[str], rows: list[dict[str, str]]) -> None:
    lines = ["\t".join(header)] + ["\t".join(row.get(h, "") for h in header) for row in rows]
    path.write_text("\n".join(lines) + "\n")


def sheet_rows(repo: Path) -> list[dict[str, str]]:
    return read_sheet(sheet_path(repo))[1]


def case_ids(repo: Path) -> list[str]:
    return [row["case_id"] for row in sheet_rows(repo)]


def measured_case_ids(repo: Path) -> list[str]:
    """Cases with a measured force (grf.method is "measured" in the shipped config)."""
    return [row["case_id"] for row in sheet_rows(repo) if row["force_file"]]


def truth_case_ids(repo: Path) -> list[str]:
    return [row["case_id"] for row in sheet_rows(repo) if row["truth_file"]]


@contextmanager
def edited_sheet(
    repo: Path,
    cells: Mapping[tuple[str, str], str] | None = None,
    add: list[Mapping[str, str]] = (),
) -> Iterator[Path]:
    """The copy's cases sheet with ``cells`` ((case_id, column) -> new text) changed and the
    rows ``add`` appended, restored afterwards; yields the sheet's path."""
    path = sheet_path(repo)
    original = path.read_text()
    header, rows = read_sheet(path)
    by_id = {row["case_id"]: row for row in rows}
    for (case, column), text in (cells or {}).items():
        assert column in header, column
        assert by_id[case][column] != text, f"{case} {column} is already {text!r}"
        by_id[case][column] = text
    for row in add:
        assert set(row) <= set(header), set(row) - set(header)
        rows.append(dict(row))
    write_sheet(path, header, rows)
    try:
        yield path
    finally:
        path.write_text(original)


#: The sample case (the first row of every sheet).
SAMPLE = "cmu_127_13"
SAMPLE_BVH = Path("data/raw/cmu_127_13/cmu_127_13_run_sidestep_left.bvh")


def sample_sheet(repo: Path, **cells: str) -> None:
    """The copy's config/cases.tsv with the sample case's row only, ``cells`` changed."""
    header, rows = read_sheet(repo / "config" / "cases.tsv")
    row = next(r for r in rows if r["case_id"] == SAMPLE)
    assert set(cells) <= set(header), set(cells) - set(header)
    write_sheet(repo / "config" / "cases.tsv", header, [{**row, **cells}])


# --------------------------------------------------------------------------------------------
# The copies that the fixtures of conftest.py build: setup(copy) -> Snakemake's arguments
# --------------------------------------------------------------------------------------------


def setup_smoke(repo: Path) -> list[str]:
    """The smoke configuration (config/test/) merged into the copy's config; the default
    target."""
    merge_config(repo, smoke_config())
    return ["--cores", "2"]


def setup_full(repo: Path) -> list[str]:
    """Every shipped case with the smoke configuration's uncertainty draws; the default
    target."""
    merge_config(repo, {k: v for k, v in smoke_config().items() if k != "cases"})
    return ["--cores", "2"]


#: What the copy with the doubled frame time builds: the quality gates and the case's figures.
FRAME_TIME_TARGETS = ["results/tables/qc.md", f"results/figures/{SAMPLE}/overview.png"]


def setup_doubled_frame_time(repo: Path) -> list[str]:
    """The sample case alone, its file's Frame Time doubled (60 Hz read for 120 Hz data) and
    no frame rate in the sheet, with the smoke configuration's uncertainty draws (its
    overview figure has the bands); the quality gates and the case's figures."""
    sample_sheet(repo, frame_rate_hz="")
    merge_config(repo, {"uncertainty": smoke_config()["uncertainty"]})
    bvh = repo / SAMPLE_BVH
    lines = bvh.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("Frame Time:"))
    assert abs(float(lines[k].split(":")[1]) * 120 - 1) < 1e-4, lines[k]
    lines[k] = "Frame Time: 0.0166667"
    bvh.write_text("\n".join(lines) + "\n")
    return ["--cores", "2", *FRAME_TIME_TARGETS]
