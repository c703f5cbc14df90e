"""What resolution produces: folded constants, roles, state order, spans."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from pyspect_compiler import CompileError, parse, parse_formula
from pyspect_compiler.frontend import ast as A

REPO = Path(__file__).resolve().parents[2]


def test_double_integrator_matches_design_example():
    f = parse(REPO / "specs" / "double_integrator.spec")
    assert f.logic is None and f.horizon == 40.0
    assert [(c.name, c.value) for c in f.consts] == [("a_max", 1.0)]
    sys = f.system
    assert sys.name == "vehicle" and sys.time == "continuous"
    assert [(v.name, v.lo, v.hi) for v in sys.states] == [("x", -100, 100), ("v", -10, 10)]
    assert [(v.name, v.lo, v.hi) for v in sys.inputs] == [("u", -1.0, 1.0)]
    assert f.prop("p").body == A.InInterval(A.Var("x", "state"), A.Num(-50.0), A.Num(50.0))
    assert f.spec("safe").body == A.Unary("G", A.PropRef("p"))
    assert f.spec("recur").body == A.Unary("G", A.Unary("F", A.PropRef("p")))
    assert f.backend("hj").as_dict() == {"grid": (91, 91), "accuracy": "weno5"}
    assert f.backend("hz").as_dict() == {"dt": 0.5}


def test_constants_fold_with_earlier_constants_pi_and_functions():
    f = parse("const a = 2; const b = a ^ 3 + sqrt(16) - cos(pi); const c = max(a, b) / 4;")
    assert [c.value for c in f.consts] == [2.0, 13.0, 3.25]
    assert all(isinstance(c.expr, A.Num) for c in f.consts)


def test_equations_are_put_in_state_order_and_names_get_roles():
    f = parse("const k = 2;\nsystem s { state x in [0, 1]; state y in [-pi, pi] periodic;"
              " input u in [0, 1]; disturbance w in [-1, 1];"
              " y' = u + w; x' = k * y; }")
    eqs = f.system.equations
    assert [e.state for e in eqs] == ["x", "y"]
    assert eqs[0].rhs == A.BinOp("*", A.Num(2.0), A.Var("y", "state"))
    assert eqs[1].rhs == A.BinOp("+", A.Var("u", "input"), A.Var("w", "disturbance"))
    assert f.system.states[1].periodic and f.system.states[1].hi == pytest.approx(math.pi)


def test_time_is_a_var_in_continuous_predicates():
    f = parse("system s { state x in [0, 100]; x' = 1; }\nprop d = 0 <= x - 16*t <= 40;")
    body = f.prop("d").body
    assert body.ops == ("<=", "<=")
    assert body.terms[1] == A.BinOp("-", A.Var("x", "state"),
                                    A.BinOp("*", A.Num(16.0), A.Var("t", "time")))


def test_spans_count_characters_and_cover_the_node():
    text = "// é ü\nprop p = true;\nspec s = G  p;"
    f = parse(text, "u.spec")
    g = f.spec("s").body
    assert (g.span.file, g.span.line, g.span.col, g.span.end_col) == ("u.spec", 3, 10, 14)
    assert (g.op_span.col, g.op_span.end_col) == (10, 11)
    assert (g.arg.span.line, g.arg.span.col) == (3, 13)
    assert g.span.source == text


def test_parse_reads_a_named_file_and_text(tmp_path):
    path = tmp_path / "a.spec"
    path.write_text("prop p = true;\nspec s = G p;\n")
    assert parse(str(path)).path == str(path)
    assert parse(path) == parse("prop p = true;\nspec s = G p;\n", filename=str(path))
    with pytest.raises(CompileError, match="cannot read"):
        parse(tmp_path / "missing.spec")


def test_parse_formula_with_props_from_python():
    sys = parse("system s { state x in [0, 1]; x' = 1; }").system
    phi = parse_formula("G F p -> q", props={"p": "x in [0, 0.5]", "q": A.TrueF()}, system=sys)
    assert phi == A.Binary("implies", A.Unary("G", A.Unary("F", A.PropRef("p"))), A.PropRef("q"))
    with pytest.raises(CompileError, match="undefined proposition 'r'"):
        parse_formula("G r", props={"p": "true"})
    with pytest.raises(CompileError, match="X \\(next\\) is not in the logic ltl_ct"):
        parse_formula("X p", props={"p": "true"}, logic="ltl_ct")
    with pytest.raises(CompileError, match="refers to itself"):
        parse_formula("p", props={"p": "q", "q": "p"})
