"""Simplification keeps the meaning of nested temporal operators, by brute force: random
formulas over G, F, U, X, &, | and negation, evaluated on every trace of the small finite
system of traces.py (1024 traces, N = 4 steps), before and after nnf, desugar
and simplify. The stacks of G and F that collapse (G G, F G F, a U G (a U b), ...) are drawn
often, and X is mixed in, which must stop every collapse it sits between."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler import parse
from pyspect_compiler.ir.build import build_program
from pyspect_compiler.passes import run_pipeline

from .traces import HEAD, N, evaluate_ir, reference

LEAVES = st.sampled_from(["p", "q", "!p", "!q", "true"])
SIDES = ["p", "!q", "true"]  # few left (or right) sides, so that stacks share them
WRAPPERS = st.sampled_from(["G {}", "F {}", "X {}", "!{}", "p U {}", "!q U {}", "true U {}",
                            "{} U p", "{} U !q"])


def _stack(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    """Up to four operators wrapped around `inner`: G, F, X, ! and U with a shared side."""
    def wrap(parts: tuple[str, list[str]]) -> str:
        text, wrappers = parts
        for w in wrappers:
            text = w.format(f"({text})")
        return text
    return st.tuples(inner, st.lists(WRAPPERS, min_size=1, max_size=4)).map(wrap)


def _extend(sub: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    binary = st.tuples(sub, st.sampled_from(["U", "&", "|"]), sub)
    return st.one_of(_stack(sub), binary.map(lambda b: f"({b[0]}) {b[1]} ({b[2]})"))


FORMULAS = st.recursive(LEAVES, _extend, max_leaves=5)


@settings(max_examples=300, deadline=None)
@given(FORMULAS)
def test_simplification_keeps_the_meaning(text):
    spec_file = parse(HEAD + f"spec s = {text};\nhorizon {N};\n")
    want = reference(spec_file.specs[0].body)
    program = run_pipeline(build_program(spec_file, "hz", "ltl"), "nnf,desugar,simplify",
                           verify_each=True)
    np.testing.assert_array_equal(evaluate_ir(program), want, err_msg=text)
