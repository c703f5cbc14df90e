"""run, compare and the plots read results through the result protocol only: an AST scan
finds no import of a backend's runtime and no comparison with a backend's name."""

from __future__ import annotations

import ast
from pathlib import Path

import pyspect_compiler
from pyspect_compiler.options import BACKENDS as BACKEND_NAMES

PACKAGE = Path(pyspect_compiler.__file__).parent
SCANNED = sorted((PACKAGE / "commands").glob("*.py")) + [PACKAGE / "plot.py"]
# JAX's disk cache is set up before any backend loads JAX; it holds nothing of hj's runtime.
ALLOWED = {"pyspect_compiler.backends.hj.cache"}


def module_name(path: Path) -> str:
    return ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)


def imported_modules(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in the file, relative ones resolved."""
    package = module_name(path).rsplit(".", 1)[0].split(".")
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else []))
            found += [(node.lineno, f"{module}.{alias.name}") for alias in node.names]
    return found


def backend_specific(module: str) -> bool:
    parts = module.split(".")
    return any(parts[i:i + 2] == ["backends", name] for name in BACKEND_NAMES
               for i in range(len(parts)))


def test_commands_and_plots_import_no_backend_runtime():
    bad = [f"{path.name}:{line} {module}" for path in SCANNED
           for line, module in imported_modules(path)
           if backend_specific(module) and not any(module.startswith(a) for a in ALLOWED)]
    assert bad == []


def name_literal(node: ast.AST) -> bool:
    if isinstance(node, ast.Constant):
        return node.value in BACKEND_NAMES
    if isinstance(node, ast.Tuple | ast.List | ast.Set):
        return any(name_literal(e) for e in node.elts)
    return False


def test_commands_and_plots_never_branch_on_a_backend_name():
    """No `backend == "hj"`, `"hz" in results`, `COLORS["hj"]` or `case "hj":`."""
    bad = []
    for path in SCANNED:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Compare):
                hit = any(name_literal(n) for n in [node.left, *node.comparators])
            elif isinstance(node, ast.Subscript):
                hit = name_literal(node.slice)
            elif isinstance(node, ast.MatchValue):
                hit = name_literal(node.value)
            else:
                continue
            if hit:
                bad.append(f"{path.name}:{node.lineno} {ast.unparse(node)}")
    assert bad == []


def test_the_scan_sees_imports_and_comparisons():
    """The scan itself: it resolves relative imports and finds a name comparison."""
    run = PACKAGE / "commands" / "run.py"
    assert any(m == "pyspect_compiler.backends.result.SetResult" for _, m in imported_modules(run))
    assert backend_specific("pyspect_compiler.backends.hz.runtime.milp.contains")
    assert name_literal(ast.parse('backend == "hj"').body[0].value.comparators[0])
