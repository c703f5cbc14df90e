"""The inline AST builder (frontend/inline.py) equals the tree path, spans included."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from pyspect_compiler.diagnostics import CompileError, Span
from pyspect_compiler.frontend.syntax import parse_ast, parse_tree
from pyspect_compiler.frontend.transform import to_ast

SPECS = sorted(Path(__file__).parents[2].joinpath("specs").glob("*.spec"))

FORMULAS = [
    "(p & q) U r", "((p)) | !(x - 16*t <= 40)", "G F (x in [-1, (2)]) -> X p",
    "{x <= 1} & true | false", "p <-> q W r R s", "-(x) + f(1, v)^2 < 3 <= v",
    "always (eventually p) and not next q",
]

BAD = [
    ("spec s = x + 1;\nspec t = p &;\n", "start"),  # a sort error, then a syntax error
    ("spec s = x + 1 & (p | 3);\n", "start"),  # two sort errors: the first in post-order
    ("spec s = 1e999 < x;\n", "start"),
    ("backend hj { name = \"\\q\"; }\n", "start"),
    ("p & (x + )", "formula_text"),
    ("(p", "formula_text"),
]


def spans(node: object, path: str = "") -> list[tuple[str, Span]]:
    """Every span in a value, with where it sits (AST dataclasses, tuples, named tuples)."""
    if isinstance(node, Span):
        return [(path, node)]
    if dataclasses.is_dataclass(node):
        return [s for f in dataclasses.fields(node)
                for s in spans(getattr(node, f.name), f"{path}.{f.name}")]
    if isinstance(node, tuple):
        return [s for k, item in enumerate(node) for s in spans(item, f"{path}[{k}]")]
    return []


def both(text: str, start: str) -> tuple[object, object]:
    return to_ast(parse_tree(text, "f", start), "f", text), parse_ast(text, "f", start)


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_spec_files_equal_with_spans(path: Path) -> None:
    tree_path, inline = both(path.read_text(), "start")
    assert inline == tree_path
    assert spans(inline) == spans(tree_path)


@pytest.mark.parametrize("text", FORMULAS)
def test_formulas_equal_with_spans(text: str) -> None:
    tree_path, inline = both(text, "formula_text")
    assert inline == tree_path
    assert spans(inline) == spans(tree_path)


def test_override_values_equal() -> None:
    for text in ("181,181", "[1, -2.5, weno5]", "false", '"a b"'):
        assert both(text, "override_value")[1] == both(text, "override_value")[0]


@pytest.mark.parametrize(("text", "start"), BAD)
def test_errors_equal(text: str, start: str) -> None:
    with pytest.raises(CompileError) as tree_err:
        to_ast(parse_tree(text, "f", start), "f", text)
    with pytest.raises(CompileError) as inline_err:
        parse_ast(text, "f", start)
    assert inline_err.value.render() == tree_err.value.render()
