"""The package's shape: subpackages by role, a small top level, no import cycles, functions of
one screen and modules of a few hundred lines."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

from aclmoments import fingerprint as fp

PACKAGE = fp.PACKAGE_DIR
#: Longest function (lines, decorators excluded) and module.
MAX_FUNCTION_LINES = 120
MAX_MODULE_LINES = 800
MAX_TOP_LEVEL_MODULES = 15


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def test_the_top_level_holds_at_most_fifteen_modules_and_subpackages_by_role():
    top = [p for p in PACKAGE.glob("*.py") if p.name != "__init__.py"]
    assert len(top) <= MAX_TOP_LEVEL_MODULES, sorted(p.name for p in top)
    for role in ("formats", "physics", "estimation", "studies", "outputs", "pipeline"):
        assert (PACKAGE / role / "__init__.py").is_file(), role


def _import_graph() -> dict[str, set[str]]:
    modules = _modules()
    graph = {}
    for name, path in modules.items():
        deps = fp.imported_modules(path.read_text(), name, path.name == "__init__.py")
        # A module's own parent packages run on import; they are not its dependencies.
        graph[name] = {d for d in deps if d in modules and not name.startswith(d + ".")}
        graph[name].discard(name)
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(graph)))
    try:
        for v in graph:
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(limit)
    return out


def test_no_import_cycles():
    """No two modules import each other, directly or through others (imports inside
    functions included): the layers have no upward arrows."""
    assert _cycles(_import_graph()) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_functions_of_one_screen_and_modules_of_a_few_hundred_lines():
    long_functions, long_modules = [], []
    for name, path in _modules().items():
        source = path.read_text()
        if len(source.splitlines()) > MAX_MODULE_LINES:
            long_modules.append((name, len(source.splitlines())))
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES:
                    long_functions.append((f"{name}.{node.name}", lines))
    assert not long_functions, long_functions
    assert not long_modules, long_modules
