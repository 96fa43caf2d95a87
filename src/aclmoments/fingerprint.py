"""Fingerprints of the package code that a workflow rule runs, for precise rerun triggers.

Snakemake reruns a job when its parameters change, but it does not follow the Python modules a
rule's script imports. Each rule therefore takes as a parameter the fingerprint of exactly the
modules its script imports, followed transitively within the ``aclmoments`` package (module
and function-level imports alike), and of the package data files those modules name. A change
of ``figures.py`` then reruns the figure rules and nothing else.

Modules are found by parsing their source (:mod:`ast`), without importing them, so computing a
fingerprint costs milliseconds and never pulls in the numerical libraries.
"""

from __future__ import annotations

import ast
import hashlib
import re
from functools import cache
from pathlib import Path

PACKAGE = "aclmoments"
PACKAGE_DIR = Path(__file__).resolve().parent


def _module_path(name: str) -> Path | None:
    """Source file of a module of the package (``aclmoments.x.y``), or None."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = PACKAGE_DIR.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _statements(body: list):
    """Every statement of a module, also inside functions, classes and blocks (imports are
    statements; expressions need not be visited)."""
    todo = list(body)
    while todo:
        node = todo.pop()
        yield node
        for field in ("body", "orelse", "finalbody", "handlers", "cases"):
            todo += [n for n in getattr(node, field, ()) if isinstance(n, ast.AST)]


#: Short string literals (candidate file and directory names) in a module's source.
_LITERAL = re.compile(r"""["']([A-Za-z0-9_.\-]{1,63})["']""")


def imported_modules(source: str, module: str | None = None, is_package: bool = False) -> set:
    """Names of the package modules that ``source`` imports anywhere (also inside functions).

    ``module``: the dotted name of the source's own module (for relative imports);
    ``is_package``: the source is that package's ``__init__``.
    """
    found = set()
    for node in _statements(ast.parse(source).body):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if module is None:
                    continue
                parts = module.split(".")
                keep = len(parts) - node.level + (1 if is_package else 0)
                base = ".".join(parts[:keep])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            names = [base] + [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        for name in names:
            parts = name.split(".")
            # The module itself and every parent package (whose __init__ runs on import).
            for k in range(1, len(parts) + 1):
                prefix = ".".join(parts[:k])
                if _module_path(prefix) is not None:
                    found.add(prefix)
    return found


def _data_files(source: str, module_file: Path) -> set[Path]:
    """Package data files that a module names in string literals: a file name, or a data
    directory (every file in it, unless the module names files of that directory)."""
    literals = set(_LITERAL.findall(source))
    out = set()
    for directory in sorted(p for p in PACKAGE_DIR.iterdir() if p.is_dir()):
        if (directory / "__init__.py").exists() or directory.name.startswith((".", "_")):
            continue
        files = sorted(p for p in directory.rglob("*") if p.is_file())
        named = {p for p in files if p.name in literals}
        if named:
            out |= named
        elif directory.name in literals:
            out |= set(files)
    return out


@cache
def _module_facts(name: str) -> tuple[frozenset, frozenset]:
    """(package modules imported, files whose content counts) of one module, parsed once."""
    path = _module_path(name)
    if path is None:
        raise ModuleNotFoundError(f"{name!r} is not a module of the {PACKAGE} package")
    source = path.read_text()
    imports = imported_modules(source, name, path.name == "__init__.py")
    return frozenset(imports), frozenset({path} | _data_files(source, path))


@cache
def module_closure(*modules: str) -> tuple[str, ...]:
    """The given package modules and every package module they import, transitively."""
    todo, seen = list(modules), set()
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo += _module_facts(name)[0] - seen
    return tuple(sorted(seen))


@cache
def _file_digest(path: Path) -> bytes:
    return hashlib.sha256(path.read_bytes()).digest()


@cache
def code_fingerprint(*modules: str) -> str:
    """SHA-256 (first 16 hex digits) of the source of ``modules`` and of everything of the
    package they import, with the package data files those modules name."""
    files = set()
    for name in module_closure(*modules):
        files |= _module_facts(name)[1]
    digest = hashlib.sha256()
    for path in sorted(files):
        digest.update(path.relative_to(PACKAGE_DIR).as_posix().encode() + b"\0")
        digest.update(_file_digest(path))
    return digest.hexdigest()[:16]


def script_modules(script: str | Path) -> tuple[str, ...]:
    """The package modules a (workflow) script imports directly."""
    return tuple(sorted(imported_modules(Path(script).read_text())))


def script_fingerprint(script: str | Path) -> str:
    """:func:`code_fingerprint` of the package modules a script imports."""
    modules = script_modules(script)
    return code_fingerprint(*modules) if modules else code_fingerprint(PACKAGE)
