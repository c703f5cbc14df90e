"""The hand-written parser (frontend/fastparse.py) equals Lark's path, spans included,
and declines (Bail) whatever it is not sure of, so that Lark reports every error."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.frontend.fastparse import Bail, fast_parse
from pyspect_compiler.frontend.syntax import lark_parse_ast, parse_ast

from .test_inline import FORMULAS, spans

sys.path.insert(0, str(Path(__file__).parents[2] / "bench"))
from compile import generate  # noqa: E402

SPECS = sorted(Path(__file__).parents[2].joinpath("specs").glob("*.spec"))

MORE_FORMULAS = [
    "a -> b -> c <-> d", "a | b & c | d", "a U b R c W d & e", "p => q ∧ r ∨ ¬s → t ↔ u",
    "!G F X next always eventually not p", "x in [-1, 2] & -2^-3*x/4 - 1 >= y > 0",
    "p until q release r weak_until s and t or u implies v iff w",
    "{ {p} } && q || r", "f() < g(1, x, -2.5e-3) <= .5", "(((x))) + 1 < 2", "p && (q)",
]

FILE = """logic ltl; const a = -1.5 * 2;
system s { state x in [-a, a] periodic; state y in [0, 1];
  input u in [-1, 1]; disturbance d in [0, 0.5]; x' = y + d; y+ = u; }
prop p = x <= 1; spec s1 = G p; horizon 2 ^ 3;
backend hj { grid = [9, -9, 1.5, -0.5]; accuracy = weno5; on = true; off = false;
  name = "a\\"b"; empty = []; }
/* a block
   comment */ spec s2 = F p; // tail
"""


def assert_same(text: str, start: str) -> None:
    fast = fast_parse(text, "f", start)
    lark = lark_parse_ast(text, "f", start)
    assert fast == lark
    assert spans(fast) == spans(lark)


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_spec_files(path: Path) -> None:
    assert_same(path.read_text(), "start")


@pytest.mark.parametrize("text", FORMULAS + MORE_FORMULAS)
def test_formulas(text: str) -> None:
    assert_same(text, "formula_text")


def test_every_declaration_and_value() -> None:
    assert_same(FILE, "start")
    assert_same("", "start")


@pytest.mark.parametrize("shape", ["balanced", "chain"])
def test_generated_bench_specs(shape: str) -> None:
    assert_same(generate(300, shape), "start")


@pytest.mark.parametrize(("text", "start"), [
    ("spec s = x + 1;", "start"),  # a sort error: the builder's, reported by Lark's path
    ("spec s = p &;", "start"), ("prop G = x < 1;", "start"), ("const a = F(1);", "start"),
    ("x in [G, 1]", "formula_text"), ("p /* open", "formula_text"), ("p @ q", "formula_text"),
    ("spec s = 1e999 < x;", "start"), ('backend hj { s = "\\q"; }', "start"),
    ("181,181", "override_value"),
])
def test_declines_what_lark_must_decide(text: str, start: str) -> None:
    with pytest.raises(Bail):
        fast_parse(text, "f", start)


def test_errors_come_from_lark() -> None:
    text = "spec s = x + 1;\nspec t = p &;\n"
    with pytest.raises(CompileError) as via_parse_ast:
        parse_ast(text, "f")
    with pytest.raises(CompileError) as via_lark:
        lark_parse_ast(text, "f")
    assert via_parse_ast.value.render() == via_lark.value.render()


WORDS = ["p", "q", "x", "t", "f", "G", "F", "X", "U", "R", "W", "in", "and", "not", "true",
         "1", "2.5", "&", "|", "!", "->", "<->", "<=", "<", "+", "-", "*", "/", "^", "(", ")",
         "{", "}", "[", "]", ",", "=>", "||"]


@settings(max_examples=50, deadline=None)
@given(st.lists(st.sampled_from(WORDS), min_size=1, max_size=12))
def test_random_token_strings(words: list[str]) -> None:
    """Whatever the fast parser accepts, Lark accepts with the same AST and spans."""
    text = " ".join(words)
    try:
        fast = fast_parse(text, "f", "formula_text")
    except Bail:
        return
    lark = lark_parse_ast(text, "f", "formula_text")
    assert fast == lark
    assert spans(fast) == spans(lark)
