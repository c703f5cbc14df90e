"""The monitor's bounded operators: rtamt (its bounded STL operators, discrete time) as
the oracle on traces in the box, the box as universe on hand-made traces, and the blame's
promise (the prefix up to the failing time decides) on random windowed formulas."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.frontend import ast as A
from pyspect_compiler.monitor import monitor_batch

from .test_definitional import spec_of as spec_file
from .test_rtamt import BOX, IN_BOX_A, IN_BOX_B, PREDICATES, rtamt_verdicts, traces
from .traces import states


def windows():
    return st.tuples(st.integers(0, 3), st.integers(0, 3)).map(
        lambda ab: (min(ab), max(ab)))


def extend(children):
    unary = st.tuples(st.sampled_from(["!", "G", "F"]), windows(), children)
    binary = st.tuples(children, st.sampled_from(["U", "R", "&", "|"]), windows(), children)
    return (unary.map(lambda t: f"!({t[2]})" if t[0] == "!" else f"{t[0]}[{t[1][0]}, {t[1][1]}]"
                      f" ({t[2]})")
            | binary.map(lambda t: f"({t[0]}) {t[1]}" + (f"[{t[2][0]}, {t[2][1]}]"
                         if t[1] in "UR" else "") + f" ({t[3]})"))


BOUNDED = st.recursive(st.sampled_from(["p", "q", "r"]), extend, max_leaves=5)


def rtamt_text(f: A.Formula) -> str:
    """rtamt's bounded operators; in the box rtamt's Boolean `not` is our negation, and
    a R[a,b] b is sent as not((not a) until[a:b] (not b))."""
    if isinstance(f, A.PropRef):
        return f"({PREDICATES[f.name][0]} and {BOX})"
    if isinstance(f, A.Unary):
        arg = rtamt_text(f.arg)
        if f.op == "not":
            return f"not({arg})"
        a, b = int(f.window.lo.value), int(f.window.hi.value)
        return f"{'always' if f.op == 'G' else 'eventually'}[{a}:{b}]({arg})"
    left, right = rtamt_text(f.left), rtamt_text(f.right)
    if f.op in ("and", "or"):
        return f"({left}) {f.op} ({right})"
    a, b = int(f.window.lo.value), int(f.window.hi.value)
    if f.op == "U":
        return f"({left}) until[{a}:{b}] ({right})"
    return f"not((not({left})) until[{a}:{b}] (not({right})))"


def ours(formula: str, z: np.ndarray) -> tuple[A.SpecFile, list]:
    spec = spec_file(formula, z.shape[1])
    return spec, monitor_batch(spec, "s", np.arange(z.shape[1], dtype=float), z)


@settings(max_examples=60, deadline=None)
@given(BOUNDED, traces(IN_BOX_A, IN_BOX_B))
def test_bounded_operators_agree_with_rtamt(formula: str, z: np.ndarray) -> None:
    spec, verdicts = ours(formula, z)
    assert [v.satisfied for v in verdicts] == rtamt_verdicts(rtamt_text(spec.spec("s").body), z)


@settings(max_examples=60, deadline=None)
@given(BOUNDED, traces(IN_BOX_A, IN_BOX_B), st.data())
def test_the_prefix_up_to_the_failing_time_decides(formula, z, data) -> None:
    spec, verdicts = ours(formula, z)
    for trace, verdict in zip(z, verdicts, strict=True):
        if verdict.satisfied:
            continue
        k = int(verdict.time)
        tail = data.draw(st.lists(st.tuples(st.sampled_from(IN_BOX_A), st.sampled_from(IN_BOX_B)),
                                  min_size=len(trace) - k - 1, max_size=len(trace) - k - 1))
        changed = np.concatenate([trace[:k + 1], np.array(tail).reshape(-1, 2)])[None]
        assert not monitor_batch(spec, "s", np.arange(len(trace), dtype=float),
                                 changed)[0].satisfied


def verdict(formula: str, word: str) -> bool:
    z = states(word)[None]
    return ours(formula, z)[1][0].satisfied


def test_windows_clip_at_the_horizon_and_the_box_is_the_universe() -> None:
    assert verdict("F[1, 2] p", "- - p")
    assert not verdict("F[1, 2] p", "- - - p")          # p after the window
    assert not verdict("F[1, 2] p", "- o p")            # left the box on the way
    assert verdict("G[1, 2] p", "- p p -")
    assert verdict("G[2, 5] p", "- - p")                 # clipped at the horizon
    assert verdict("G[3, 5] p", "- - -")                 # an empty window: in the box
    assert not verdict("G[3, 5] p", "- o -")
    assert verdict("q U[1, 2] p", "q q p")
    assert not verdict("q U[1, 2] p", "p - -")           # p too early, q broken
    assert verdict("q R[1, 2] p", "q - -")               # released before the window
    assert not verdict("q R[1, 2] p", "- - p")           # p missing at 1
    assert verdict("q R[1, 2] p", "- pq -")              # released at 1, p there
    assert not verdict("!F[1, 2] p", "- p -")
