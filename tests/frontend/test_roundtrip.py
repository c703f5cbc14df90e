"""Pretty-print -> parse gives back an equal AST (files and generated formulas)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler import parse, parse_formula
from pyspect_compiler.frontend import ast as A
from pyspect_compiler.frontend.printer import format_formula, format_spec_file

REPO = Path(__file__).resolve().parents[2]
HEAD = ("system s { state x in [-10, 10]; state y in [-10, 10]; state θ in [0, 1];"
        " x' = y; y' = x; θ' = 0; }\n")
SYSTEM = parse(HEAD).system
PROPS = {"p": "x < 1", "q": "true", "r": "y in [0, 1]", "ψ_1": "θ <= 0.5"}


@pytest.mark.parametrize("spec", sorted((REPO / "specs").glob("*.spec")), ids=lambda p: p.stem)
def test_example_files_round_trip(spec):
    original = parse(spec)
    printed = format_spec_file(original)
    assert parse(printed, filename=original.path) == original


numbers = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).map(A.Num)
variables = st.sampled_from([A.Var("x", "state"), A.Var("y", "state"), A.Var("θ", "state"),
                             A.Var("t", "time")])


def affine(depth: int = 2):
    """Affine expressions of the shape resolution leaves (no constant-only subtree)."""
    base = st.one_of(variables, st.builds(lambda c, v: A.BinOp("*", c, v), numbers, variables))
    if depth == 0:
        return base
    sub = affine(depth - 1)
    return st.one_of(base,
                     st.builds(A.BinOp, st.sampled_from(["+", "-"]), sub, st.one_of(sub, numbers)),
                     st.builds(A.Neg, sub),
                     st.builds(lambda e, c: A.BinOp("/", e, c), sub,
                               numbers.filter(lambda n: n.value != 0)))


def nonlinear(depth: int = 2):
    """Expressions with products, powers and functions of variables (every subtree has a
    variable, as resolution leaves them)."""
    if depth == 0:
        return variables
    sub = nonlinear(depth - 1)
    return st.one_of(
        variables,
        st.builds(A.BinOp, st.sampled_from(["+", "-", "*", "/"]), sub, st.one_of(sub, numbers)),
        st.builds(lambda v, n: A.BinOp("^", v, A.Num(float(n))), sub, st.integers(2, 3)),
        st.builds(lambda f, e: A.Call(f, (e,)), st.sampled_from(["sqrt", "abs", "sin"]), sub),
        st.builds(lambda a, b: A.Call("max", (a, b)), sub, sub),
        st.builds(A.Neg, sub))


predicates = st.one_of(
    st.builds(lambda e, op, c: A.Compare((e, c), (op,)), nonlinear(),
              st.sampled_from(["<", "<=", ">", ">="]), numbers),
    st.builds(A.InInterval, affine(), numbers, numbers).filter(
        lambda i: i.lo.value <= i.hi.value),
    st.builds(lambda e, op, c: A.Compare((e, c), (op,)), affine(),
              st.sampled_from(["<", "<=", ">", ">="]), numbers),
)
atoms = st.one_of(st.sampled_from([A.PropRef("p"), A.PropRef("q"), A.PropRef("r"), A.PropRef("ψ_1"),
                                   A.TrueF(), A.FalseF()]),
                  predicates, st.builds(A.SetLiteral, predicates))


def formulas():
    return st.recursive(atoms, lambda sub: st.one_of(
        st.builds(A.Unary, st.sampled_from(A.UNARY_OPS), sub),
        st.builds(A.Binary, st.sampled_from(A.BINARY_OPS), sub, sub)), max_leaves=12)


@settings(max_examples=60, deadline=None)
@given(formulas())
def test_generated_formulas_round_trip(phi):
    text = format_formula(phi)
    assert parse_formula(text, props=PROPS, system=SYSTEM) == phi, text


@settings(max_examples=30, deadline=None)
@given(st.lists(formulas(), min_size=1, max_size=3))
def test_generated_files_round_trip(bodies):
    head = HEAD
    props = "".join(f"prop {k} = {v};\n" for k, v in PROPS.items())
    specs = "".join(f"spec s{i} = {format_formula(b)};\n" for i, b in enumerate(bodies))
    original = parse(head + props + specs + "horizon 2.5;\nbackend hj { cfl = 0.5; }")
    assert parse(format_spec_file(original)) == original
