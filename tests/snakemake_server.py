"""A ``python -m snakemake`` that has already imported Snakemake: each request forks it.

Every Snakemake invocation of the tests pays the import of Snakemake, its plugins and pandas
(about 3 of the 5 s of a dry run on the built copy) before it reads the Snakefile. This
server imports them once and forks for every request; the forked child sets up the request's
working directory, environment, ``sys.path`` (the copy's ``src/`` of its PYTHONPATH, as a new
interpreter would have it), ``sys.argv`` and output files, and runs the ``snakemake`` module as
``python -m snakemake`` does. No module of the project is imported before the fork, so the
child reads the copy's sources as a fresh process does.

Protocol (stdin and stdout, one JSON object a line): the request ``{"args", "cwd", "env",
"stdout", "stderr"}`` (the two output file paths), the answer ``{"returncode"}``.
"""

import json
import os
import runpy
import sys

#: sys.path of a new interpreter without PYTHONPATH (the server is started without it).
BASE_PATH = sys.path[1:]


def preload() -> None:
    """What every invocation imports before it reads the Snakefile (not the project)."""
    import jsonschema  # noqa: F401  (the Snakefile's validation of the config)
    import pandas  # noqa: F401  (the Snakefile's common.smk)
    import smart_open  # noqa: F401  (Snakemake's source cache, imported as it reads the Snakefile)
    import snakemake.api  # noqa: F401
    import snakemake.cli
    import snakemake.workflow  # noqa: F401
    import yaml  # noqa: F401

    snakemake.cli.get_argument_parser()  # collects every plugin registry


def child(request: dict) -> None:
    """Become ``python -m snakemake *args`` of the request (this process only)."""
    import snakemake.workflow

    os.chdir(request["cwd"])
    # The one value Snakemake takes at its import (the directory it reports as the run's).
    snakemake.workflow.Workflow._rundir = os.getcwd()
    os.environ.clear()
    os.environ.update(request["env"])
    extra = [p for p in request["env"].get("PYTHONPATH", "").split(os.pathsep) if p]
    sys.path[:] = [os.getcwd(), *map(os.path.abspath, extra), *BASE_PATH]
    for fd, path in ((1, request["stdout"]), (2, request["stderr"])):
        out = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(out, fd)
        os.close(out)
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)
    sys.argv = ["snakemake", *request["args"]]
    runpy.run_module("snakemake", run_name="__main__", alter_sys=True)


def serve() -> dict | None:
    """Answer requests until stdin closes; in a forked child, return its request."""
    channel = os.fdopen(os.dup(1), "w", buffering=1)
    for line in sys.stdin:
        request = json.loads(line)
        pid = os.fork()
        if pid == 0:
            channel.close()
            return request
        _, status = os.waitpid(pid, 0)
        channel.write(json.dumps({"returncode": os.waitstatus_to_exitcode(status)}) + "\n")
    return None


if __name__ == "__main__":
    preload()
    print(json.dumps({"ready": True}), flush=True)
    request = serve()
    if request is not None:
        child(request)
