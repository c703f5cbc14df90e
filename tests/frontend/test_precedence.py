"""Spot precedence and associativity; every operator spelling gives the same AST."""

from __future__ import annotations

import pytest

from pyspect_compiler import parse_formula
from pyspect_compiler.frontend.ast import Binary, InInterval, Num, PropRef, Unary, Var

PROPS = {name: "true" for name in "abcpq"}
a, b, c, p, q = (PropRef(n) for n in "abcpq")


def f(text: str):
    return parse_formula(text, props=PROPS)


@pytest.mark.parametrize(("text", "tree"), [
    ("a U b U c", Binary("U", a, Binary("U", b, c))),
    ("a R b W c", Binary("R", a, Binary("W", b, c))),
    ("!a & b", Binary("and", Unary("not", a), b)),
    ("!a U b", Binary("U", Unary("not", a), b)),
    ("G F p -> q", Binary("implies", Unary("G", Unary("F", p)), q)),
    ("a | b & c", Binary("or", a, Binary("and", b, c))),
    ("a & b | c", Binary("or", Binary("and", a, b), c)),
    ("a & b & c", Binary("and", Binary("and", a, b), c)),
    ("a | b | c", Binary("or", Binary("or", a, b), c)),
    ("a -> b -> c", Binary("implies", a, Binary("implies", b, c))),
    ("a <-> b -> c", Binary("iff", a, Binary("implies", b, c))),
    ("a -> b | c", Binary("implies", a, Binary("or", b, c))),
    ("a & b U c", Binary("and", a, Binary("U", b, c))),
    ("G a U b", Binary("U", Unary("G", a), b)),
    ("(a U b) U c", Binary("U", Binary("U", a, b), c)),
    ("X !a", Unary("X", Unary("not", a))),
    ("a U b | c", Binary("or", Binary("U", a, b), c)),
])
def test_precedence_and_associativity(text, tree):
    assert f(text) == tree


@pytest.mark.parametrize("text", [
    "!a & b | c -> G F p <-> q U a R b W c & X p",
    "not a and b or c implies always eventually p iff q until a release b weak_until c and next p",
    "¬a ∧ b ∨ c → □ ◇ p ↔ q U a R b W c ∧ ○ p",
    "!a && b || c => G F p <=> q until a R b weak_until c && X p",
])
def test_all_spellings_give_one_ast(text):
    ascii_tree = f("!a & b | c -> G F p <-> q U a R b W c & X p")
    assert f(text) == ascii_tree


def test_unary_binds_a_whole_predicate():
    from pyspect_compiler import parse

    sys = parse("system s { state x in [0, 1]; x' = 1; }").system
    got = parse_formula("G x in [0, 0.5] & !{x in [0.2, 0.3]}", system=sys)
    assert got.op == "and" and got.left == Unary("G", InInterval(Var("x", "state"), Num(0.0),
                                                                  Num(0.5)))
    assert got.right.op == "not" and got.right.arg.body.lo == Num(0.2)


def test_arithmetic_precedence_in_predicates():
    from pyspect_compiler import parse

    sys = parse("system s { state x in [0, 1]; state y in [0, 1]; x' = 1; y' = 1; }").system
    got = parse_formula("-x + 2*y^1 - 3 - 1 < 0", system=sys)
    left = got.terms[0]
    # ((-x + 2*y^1) - 3) - 1: left-associative minus, ^ tighter than *, unary minus on x
    assert left.op == "-" and left.right == Num(1.0)
    assert left.left.op == "-" and left.left.right == Num(3.0)
    assert left.left.left.left.__class__.__name__ == "Neg"


def test_the_ladder_is_read_from_the_grammar():
    from pyspect_compiler.frontend.precedence import ladder

    levels = {op: (lv.rank, lv.assoc) for lv in ladder() for op in lv.ops}
    # Spot's order, loosest first: -> <-> (right) < | < & < U R W (right) < unary
    assert levels["implies"] == levels["iff"] == (1, "right")
    assert levels["or"] == (2, "left") and levels["and"] == (3, "left")
    assert levels["U"] == levels["R"] == levels["W"] == (4, "right")
    assert levels["not"][1] == levels["G"][1] == "prefix"
    assert [lv.rule for lv in ladder()][-3:] == ["neg", "power", "atom"]
