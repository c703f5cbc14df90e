"""rtamt (an STL monitor from PyPI) as an oracle on discrete traces.

Where rtamt's semantics differ from ours, the comparison is restricted to where
they agree, or the formula is translated to say the same thing:
- rtamt's `next` is weak at the last sample (robustness +inf there); our X is
  strong, so X φ is sent as `not(next(not φ))`, which rtamt makes -inf there;
- rtamt has no universe: the box is written as an explicit conjunct;
- rtamt negates robustness (a Boolean complement of traces), while our `!` is
  §4's duality inside the box. The two agree on traces that stay in the box, so
  `test_in_the_box` sends `!` as rtamt's `not`; `test_leaving_the_box` lets the
  trace leave and sends the formula in negation normal form (written here, not
  the compiler's pass) with the box on every set;
- rtamt's verdict is the sign of a robustness, ambiguous at 0: trace values stay
  off every threshold; rtamt cannot evaluate a single-sample trace: K >= 2;
- rtamt's `<->` has robustness -|ρa - ρb|, never positive, so it is not a
  Boolean iff: `a <-> b` is sent as `(a & b) | (!a & !b)` (§4);
- rtamt has no R or W: `a W b = (a U b) | G a`, `a R b = b W (a & b)` (§4).
"""

from __future__ import annotations

import numpy as np
import rtamt
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.frontend import ast as A
from pyspect_compiler.monitor import monitor_batch

from .test_definitional import FORMULAS, spec_of

BOX = "((a >= -10) and (a <= 10) and (b >= -10) and (b <= 10))"
FALSE = "((a >= 1) and (a <= -1))"  # empty, robustness <= -1 everywhere
PREDICATES = {"p": ("(a >= 1)", "(a <= 1)"), "q": ("(b >= 1)", "(b <= 1)"),
              "r": ("((a >= -3) and (a <= 3))", "((a <= -3) or (a >= 3))")}
IN_BOX_A, IN_BOX_B = [-5.0, -2.0, 0.0, 2.0, 5.0], [-5.0, 5.0]
ANY_A, ANY_B = IN_BOX_A + [-20.0, 20.0], IN_BOX_B + [20.0]


def weak_until(a: str, b: str) -> str:
    return f"(({a}) until ({b})) or always({a})"


def boolean(f: A.Formula) -> str:
    """rtamt text with the box on every set and rtamt's own negation."""
    if isinstance(f, A.TrueF | A.FalseF):
        return BOX if isinstance(f, A.TrueF) else FALSE
    if isinstance(f, A.PropRef):
        return f"({PREDICATES[f.name][0]} and {BOX})"
    if isinstance(f, A.Unary):
        arg = boolean(f.arg)
        return {"not": f"not({arg})", "G": f"always({arg})", "F": f"eventually({arg})",
                "X": f"not(next(not({arg})))"}[f.op]
    a, b = boolean(f.left), boolean(f.right)
    return {"and": f"({a}) and ({b})", "or": f"({a}) or ({b})", "implies": f"({a}) -> ({b})",
            "iff": f"(({a}) and ({b})) or (not({a}) and not({b}))", "U": f"({a}) until ({b})",
            "W": weak_until(a, b), "R": weak_until(b, f"({a}) and ({b})")}[f.op]


def nnf(f: A.Formula, neg: bool = False) -> str:
    """rtamt text of f (or of !f) in negation normal form, every set inside the box."""
    if isinstance(f, A.TrueF | A.FalseF):
        return BOX if isinstance(f, A.TrueF) != neg else FALSE
    if isinstance(f, A.PropRef):
        return f"({PREDICATES[f.name][neg]} and {BOX})"
    if isinstance(f, A.Unary):
        return unary_nnf(f.op, f.arg, neg)
    return binary_nnf(f.op, f.left, f.right, neg)


def unary_nnf(op: str, arg: A.Formula, neg: bool) -> str:
    if op == "not":
        return nnf(arg, not neg)
    inner = nnf(arg, neg)
    if op == "X":   # strong, or (negated) weak, and in the box now
        step = f"next({inner})" if neg else f"not(next(not({inner})))"
        return f"({BOX} and {step})"
    if (op == "G") != neg:
        return f"always({inner})"
    return f"({BOX}) until ({inner})"


def binary_nnf(op: str, left: A.Formula, right: A.Formula, neg: bool) -> str:
    a, b, na, nb = nnf(left), nnf(right), nnf(left, True), nnf(right, True)
    if op in ("and", "or"):
        x, y = (na, nb) if neg else (a, b)
        return f"({x}) {'and' if (op == 'and') != neg else 'or'} ({y})"
    if op == "implies":
        return f"({a}) and ({nb})" if neg else f"({na}) or ({b})"
    if op == "iff":
        if neg:
            return f"(({a}) and ({nb})) or (({na}) and ({b}))"
        return f"(({a}) and ({b})) or (({na}) and ({nb}))"
    release = weak_until(nb, f"({na}) and ({nb})") if op == "U" else \
        weak_until(b, f"({a}) and ({b})")
    until = f"({na}) until ({nb})" if op == "R" else f"({a}) until ({b})"
    if op == "W":
        return f"({nb}) until (({na}) and ({nb}))" if neg else weak_until(a, b)
    return (release if neg else until) if op == "U" else (until if neg else release)


def rtamt_verdicts(text: str, states: np.ndarray) -> list[bool]:
    spec = rtamt.StlDiscreteTimeSpecification()
    spec.declare_var("a", "float")
    spec.declare_var("b", "float")
    spec.spec = text
    spec.parse()
    out = []
    for z in states:
        robustness = spec.evaluate({"time": list(range(len(z))), "a": list(z[:, 0]),
                                    "b": list(z[:, 1])})
        assert robustness[0][1] != 0, "a trace value sits on a threshold"
        out.append(robustness[0][1] > 0)
    return out


def traces(a_values: list[float], b_values: list[float]):
    sample = st.tuples(st.sampled_from(a_values), st.sampled_from(b_values))
    batch = st.integers(2, 6).flatmap(lambda k: st.lists(
        st.lists(sample, min_size=k, max_size=k), min_size=1, max_size=3))
    return batch.map(lambda z: np.array(z, dtype=float))


def ours(formula: str, states: np.ndarray) -> tuple[A.Formula, list[bool]]:
    spec_file = spec_of(formula, states.shape[1])
    verdicts = monitor_batch(spec_file, "s", np.arange(states.shape[1], dtype=float), states)
    return spec_file.spec("s").body, [v.satisfied for v in verdicts]


@settings(max_examples=40, deadline=None)
@given(FORMULAS, traces(IN_BOX_A, IN_BOX_B))
def test_in_the_box(formula: str, states: np.ndarray) -> None:
    body, verdicts = ours(formula, states)
    assert verdicts == rtamt_verdicts(boolean(body), states)


@settings(max_examples=40, deadline=None)
@given(FORMULAS, traces(ANY_A, ANY_B))
def test_leaving_the_box(formula: str, states: np.ndarray) -> None:
    body, verdicts = ours(formula, states)
    assert verdicts == rtamt_verdicts(nnf(body), states)


def test_the_oracle_sees_the_difference_the_box_makes() -> None:
    # !G p on a trace that leaves the box while in p: rtamt's Boolean `not` says
    # satisfied, the box-as-universe reading (ours, and nnf) says not.
    states = np.array([[[5.0, 0.0], [20.0, 0.0], [5.0, 0.0]]])
    body, verdicts = ours("!G p", states)
    assert verdicts == [False]
    assert rtamt_verdicts(nnf(body), states) == [False]
    assert rtamt_verdicts(boolean(body), states) == [True]
