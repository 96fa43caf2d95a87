"""Fingerprints of the package code that a workflow rule runs, for precise rerun triggers.

Snakemake reruns a job when its parameters change, but it does not follow the Python modules a
rule's script imports. Each rule therefore takes as a parameter the fingerprint of exactly the
modules its script imports, followed transitively within the ``aclmoments`` package (module
and function-level imports alike), and of the package data files those modules name. A change
of ``figures.py`` then reruns the figure rules and nothing else.

Modules are found by parsing their source (:mod:`ast`), without importing them, so computing a
fingerprint never pulls in the numerical libraries. Parsing every module of the package is
still most of what planning the workflow costs (about 0.2 s on every Snakemake invocation),
so the result of a parse can be kept on disk (:class:`ParseCache`, under ``.snakemake/``),
keyed by the SHA-256 of the source it was parsed from: a source whose content changed is
parsed again, and every fingerprint is computed from the files' current content.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import re
import tempfile
from functools import cache
from pathlib import Path

PACKAGE = "aclmoments"
PACKAGE_DIR = Path(__file__).resolve().parent


@cache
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


def import_names(source: str, module: str | None = None, is_package: bool = False) -> list:
    """Every dotted name that ``source`` imports anywhere (also inside functions), with every
    parent package of each (whose ``__init__`` runs on import), sorted: the result of parsing
    the source, whichever of the names are modules of the package.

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
            found.update(".".join(parts[:k]) for k in range(1, len(parts) + 1))
    return sorted(found)


class ParseCache:
    """The import names of parsed sources (:func:`import_names`), kept in a JSON file.

    An entry is keyed by the SHA-256 of the source and the module it is parsed as, so it can
    never stand for other content: an edited module misses and is parsed again. The file is
    also dropped whole when this module's own source changes (the parsing may have changed).
    Writes are atomic (temporary file and rename), so concurrent Snakemake processes in one
    working directory at worst parse a module twice; an unreadable or unwritable file only
    costs the parse.
    """

    def __init__(self, path: str | Path | None = None):
        self.path = None if path is None else Path(path)
        self.version = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:16]
        self.entries: dict[str, list] = {}
        self.dirty = False
        self.misses = 0
        if self.path is not None:
            try:
                stored = json.loads(self.path.read_text())
                if stored.get("version") == self.version:
                    self.entries = dict(stored["imports"])
            except (OSError, ValueError, KeyError, TypeError, AttributeError):
                self.entries = {}

    def names(self, digest: str, source: str, module: str | None, is_package: bool) -> list:
        """:func:`import_names` of ``source`` (whose SHA-256 is ``digest``), parsed only on
        a miss."""
        key = f"{digest}:{module or ''}:{int(is_package)}"
        if key not in self.entries:
            self.entries[key] = import_names(source, module, is_package)
            self.dirty = True
            self.misses += 1
        return self.entries[key]

    def save(self) -> None:
        """Write the entries if a parse added any (atomically; a failed write is ignored:
        the next run parses again)."""
        if self.path is None or not self.dirty:
            return
        text = json.dumps({"version": self.version, "imports": self.entries})
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.")
        except OSError:
            return
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(text)
            os.replace(tmp, self.path)
            self.dirty = False
        except OSError:
            Path(tmp).unlink(missing_ok=True)


#: The parse cache of this process (in memory only, unless :func:`use_parse_cache` is called).
_PARSES = ParseCache()


def use_parse_cache(path: str | Path | None) -> ParseCache:
    """Keep the parses of this process in ``path`` (read now; :func:`script_fingerprint`
    writes it after a parse); None: in memory only."""
    global _PARSES
    _PARSES = ParseCache(path)
    _module_facts.cache_clear()
    module_closure.cache_clear()
    code_fingerprint.cache_clear()
    return _PARSES


def _packaged(names) -> set:
    return {name for name in names if _module_path(name) is not None}


def imported_modules(source: str, module: str | None = None, is_package: bool = False) -> set:
    """Names of the package modules that ``source`` imports anywhere (also inside functions).

    ``module``: the dotted name of the source's own module (for relative imports);
    ``is_package``: the source is that package's ``__init__``.
    """
    digest = hashlib.sha256(source.encode()).hexdigest()
    return _packaged(_PARSES.names(digest, source, module, is_package))


def _read(path: Path) -> tuple[bytes, str]:
    """Content and SHA-256 (hex) of a file."""
    raw = path.read_bytes()
    return raw, hashlib.sha256(raw).hexdigest()


@cache
def _file_digest(path: Path) -> str:
    return _read(path)[1]


@cache
def _data_dirs() -> tuple[tuple[str, tuple[Path, ...]], ...]:
    """(name, files) of each package data directory (a directory without ``__init__.py``)."""
    out = []
    for directory in sorted(p for p in PACKAGE_DIR.iterdir() if p.is_dir()):
        if (directory / "__init__.py").exists() or directory.name.startswith((".", "_")):
            continue
        out.append((directory.name, tuple(sorted(p for p in directory.rglob("*") if p.is_file()))))
    return tuple(out)


def _data_files(source: str, module_file: Path) -> set[Path]:
    """Package data files that a module names in string literals: a file name, or a data
    directory (every file in it, unless the module names files of that directory)."""
    literals = set(_LITERAL.findall(source))
    out = set()
    for name, files in _data_dirs():
        named = {p for p in files if p.name in literals}
        if named:
            out |= named
        elif name in literals:
            out |= set(files)
    return out


@cache
def _module_facts(name: str) -> tuple[frozenset, frozenset]:
    """(package modules imported, files whose content counts) of one module, parsed once."""
    path = _module_path(name)
    if path is None:
        raise ModuleNotFoundError(f"{name!r} is not a module of the {PACKAGE} package")
    raw, digest = _read(path)
    source = raw.decode()
    imports = _packaged(_PARSES.names(digest, source, name, path.name == "__init__.py"))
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
def code_fingerprint(*modules: str) -> str:
    """SHA-256 (first 16 hex digits) of the source of ``modules`` and of everything of the
    package they import, with the package data files those modules name."""
    files = set()
    for name in module_closure(*modules):
        files |= _module_facts(name)[1]
    digest = hashlib.sha256()
    for path in sorted(files):
        digest.update(path.relative_to(PACKAGE_DIR).as_posix().encode() + b"\0")
        digest.update(bytes.fromhex(_file_digest(path)))
    return digest.hexdigest()[:16]


def script_modules(script: str | Path) -> tuple[str, ...]:
    """The package modules a (workflow) script imports directly."""
    raw, digest = _read(Path(script))
    return tuple(sorted(_packaged(_PARSES.names(digest, raw.decode(), None, False))))


def script_fingerprint(script: str | Path) -> str:
    """:func:`code_fingerprint` of the package modules a script imports (and the parse cache
    saved, if this took a parse)."""
    modules = script_modules(script)
    fingerprint = code_fingerprint(*modules) if modules else code_fingerprint(PACKAGE)
    _PARSES.save()
    return fingerprint
