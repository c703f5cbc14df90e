"""Random formulas (as spec text) on random traces against a definitional evaluator.

The reference below is the finite-horizon semantics read literally, one sample
and one trace at a time, with negation by §4's dualities and the box as the
universe; no arrays, no shared code with the monitor beyond the parser.
Traces take values on the boundaries of the props (a = 1, a = ±3) and outside
the box (a = ±20, b = 20), so closed sets and leaving the box are exercised.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.frontend import ast as A
from pyspect_compiler.frontend import parse
from pyspect_compiler.monitor import monitor_batch

SYSTEM = """logic ltl;
system s { state a in [-10, 10]; state b in [-10, 10]; input u in [-1, 1];
           a+ = a + u; b+ = b; }
prop p = a >= 1;
prop q = b >= 1;
prop r = a in [-3, 3];
"""

# Each prop and its closed complement, per state (a, b).
PROPS = {"p": (lambda a, b: a >= 1, lambda a, b: a <= 1),
         "q": (lambda a, b: b >= 1, lambda a, b: b <= 1),
         "r": (lambda a, b: -3 <= a <= 3, lambda a, b: a <= -3 or a >= 3)}
A_VALUES = [-20.0, -5.0, -3.0, 0.0, 1.0, 3.0, 5.0, 20.0]
B_VALUES = [-5.0, 1.0, 5.0, 20.0]


def in_box(a: float, b: float) -> bool:
    return -10 <= a <= 10 and -10 <= b <= 10


class Reference:
    """sat(f, k, neg): does f (or its negation) hold at sample k of one trace?"""

    def __init__(self, trace: list[tuple[float, float]]) -> None:
        self.z = trace
        self.K = len(trace)
        self.sat = cache(self._sat)

    def box(self, k: int) -> bool:
        return in_box(*self.z[k])

    def _sat(self, f: A.Formula, k: int, neg: bool) -> bool:
        if isinstance(f, A.TrueF | A.FalseF):
            return self.box(k) and (isinstance(f, A.TrueF) != neg)
        if isinstance(f, A.PropRef):
            return self.box(k) and PROPS[f.name][neg](*self.z[k])
        if isinstance(f, A.Unary):
            return self.unary(f.op, f.arg, k, neg)
        return self.binary(f.op, f.left, f.right, k, neg)

    def unary(self, op: str, a: A.Formula, k: int, neg: bool) -> bool:
        if op == "not":
            return self.sat(a, k, not neg)
        if op == "X":
            if neg:   # weak next of !a
                return self.box(k) and (k == self.K - 1 or self.sat(a, k + 1, True))
            return self.box(k) and k < self.K - 1 and self.sat(a, k + 1, False)
        if (op == "G") != neg:
            return self.always(lambda j: self.sat(a, j, neg), k)
        return self.until(self.box, lambda j: self.sat(a, j, neg), k)

    def binary(self, op: str, a: A.Formula, b: A.Formula, k: int, neg: bool) -> bool:
        def s(f, n=False):
            return lambda j: self.sat(f, j, n)
        if op in ("and", "or"):
            conj = (op == "and") != neg
            x, y = s(a, neg)(k), s(b, neg)(k)
            return (x and y) if conj else (x or y)
        if op == "implies":
            return (s(a)(k) and s(b, True)(k)) if neg else (s(a, True)(k) or s(b)(k))
        if op == "iff":
            same = (s(a)(k) and s(b)(k)) or (s(a, True)(k) and s(b, True)(k))
            differ = (s(a)(k) and s(b, True)(k)) or (s(a, True)(k) and s(b)(k))
            return differ if neg else same
        if op == "U":
            return self.release(s(a, True), s(b, True), k) if neg else \
                self.until(s(a), s(b), k)
        if op == "R":
            return self.until(s(a, True), s(b, True), k) if neg else \
                self.release(s(a), s(b), k)
        # W: (a U b) | G a; negated: !b U (!a & !b)
        if neg:
            return self.until(s(b, True), lambda j: s(a, True)(j) and s(b, True)(j), k)
        return self.until(s(a), s(b), k) or self.always(s(a), k)

    def always(self, a, k: int) -> bool:
        return all(a(j) for j in range(k, self.K))

    def until(self, a, b, k: int) -> bool:
        return any(b(j) and all(a(i) for i in range(k, j)) for j in range(k, self.K))

    def release(self, a, b, k: int) -> bool:   # b W (a & b)
        both = lambda j: a(j) and b(j)  # noqa: E731
        return self.until(b, both, k) or self.always(b, k)


def extend(children):
    unary = st.tuples(st.sampled_from(["!", "G ", "F ", "X "]), children)
    binary = st.tuples(children, st.sampled_from(["&", "|", "->", "<->", "U", "R", "W"]),
                       children)
    return (unary.map(lambda t: f"{t[0]}({t[1]})")
            | binary.map(lambda t: f"({t[0]}) {t[1]} ({t[2]})"))


FORMULAS = st.recursive(st.sampled_from(["p", "q", "r", "true", "false"]), extend,
                        max_leaves=7)


@st.composite
def batches(draw) -> np.ndarray:
    """1..5 traces of one length K in 2..7, as (N, K, 2)."""
    k = draw(st.integers(2, 7))
    n = draw(st.integers(1, 5))
    sample = st.tuples(st.sampled_from(A_VALUES), st.sampled_from(B_VALUES))
    return np.array(draw(st.lists(st.lists(sample, min_size=k, max_size=k),
                                  min_size=n, max_size=n)))


def spec_of(formula: str, samples: int) -> A.SpecFile:
    return parse(SYSTEM + f"spec s = {formula};\nhorizon {samples - 1};\n")


def reference(spec_file: A.SpecFile, trace: np.ndarray, k: int = 0) -> bool:
    return Reference([tuple(row) for row in trace]).sat(spec_file.spec("s").body, k, False)


def run(formula: str, states: np.ndarray):
    spec_file = spec_of(formula, states.shape[1])
    times = np.arange(states.shape[1], dtype=float)
    return spec_file, monitor_batch(spec_file, "s", times, states)


@settings(max_examples=100, deadline=None)
@given(FORMULAS, batches())
def test_the_monitor_agrees_with_the_definition(formula: str, states: np.ndarray) -> None:
    spec_file, verdicts = run(formula, states)
    assert [v.satisfied for v in verdicts] == [reference(spec_file, z) for z in states]


def static_and_not_disjunctive(f: A.Formula, neg: bool = False) -> bool:
    """A predicate whose failure is its own (not a disjunction, blamed whole on a tie)."""
    if isinstance(f, A.Unary) and f.op == "not":
        return static_and_not_disjunctive(f.arg, not neg)
    if isinstance(f, A.Unary | A.Binary) and f.op in A.TEMPORAL_OPS:
        return False
    return not (isinstance(f, A.Binary) and f.op in (("and", "iff") if neg else
                                                     ("or", "implies", "iff")))


@settings(max_examples=80, deadline=None)
@given(FORMULAS, batches(), st.data())
def test_the_blame_is_a_failing_subformula_and_the_prefix_decides(formula, states, data):
    spec_file, verdicts = run(formula, states)
    for z, verdict in zip(states, verdicts, strict=True):
        if verdict.satisfied:
            continue
        k = int(verdict.time)
        # The printed subformula is spec text. A blamed predicate is false at the
        # failing time (a temporal one names an obligation begun earlier and lost
        # then: `p U X r` begun at 0 is lost at 1 when r fails at 1, though
        # `p U X r` evaluated afresh at 1 may hold).
        blamed = spec_of(verdict.subformula, len(z))
        if static_and_not_disjunctive(blamed.spec("s").body):
            assert not reference(blamed, z, k), (verdict.subformula, k)
        # Whatever the trace does after the failing time, the spec still fails.
        tail = data.draw(st.lists(st.tuples(st.sampled_from(A_VALUES),
                                            st.sampled_from(B_VALUES)),
                                  min_size=len(z) - k - 1, max_size=len(z) - k - 1))
        changed = np.concatenate([z[:k + 1], np.array(tail).reshape(-1, 2)])
        assert not reference(spec_file, changed), (k, changed)
