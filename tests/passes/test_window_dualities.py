"""NNF, desugaring and simplification of bounded operators, by brute force: on every trace
of the small finite system of traces.py, random formulas mean the same before and after
the passes (the reference: docs/semantics.md, "Bounded operators")."""

from __future__ import annotations

import random

import numpy as np
import pytest

from pyspect_compiler import parse
from pyspect_compiler.ir.build import build_program
from pyspect_compiler.passes import run_pipeline

from .traces import HEAD, N, evaluate_ir, reference


def random_formula(rng: random.Random, depth: int) -> str:
    if depth == 0:
        return rng.choice(["p", "q", "!p", "!q"])
    a, b = rng.randint(0, 2), rng.randint(0, 2)
    window = f"[{min(a, b)}, {min(a, b) + rng.randint(0, 3)}]"
    sub = lambda: random_formula(rng, depth - 1)  # noqa: E731
    form = rng.choice(["F", "G", "U", "R", "!F", "!G", "!U", "!R", "and", "or", "FF", "GG"])
    if form in ("F", "G", "!F", "!G"):
        return f"{form}{window} ({sub()})"
    if form in ("FF", "GG"):
        return f"{form[0]}{window} {form[0]}[1, 2] ({sub()})"
    if form in ("U", "R", "!U", "!R"):
        return f"{'!' * (form[0] == '!')}(({sub()}) {form[-1]}{window} ({sub()}))"
    return f"({sub()}) {'&' if form == 'and' else '|'} ({sub()})"


@pytest.mark.parametrize("seed", range(40))
def test_passes_keep_the_meaning_of_bounded_formulas(seed):
    text = random_formula(random.Random(seed), depth=3)
    spec_file = parse(HEAD + f"spec s = {text};\nhorizon {N};\n")
    want = reference(spec_file.specs[0].body)
    program = run_pipeline(build_program(spec_file, "hz", "ltl"), "nnf,desugar,simplify",
                           verify_each=True)
    defs = {i.result.name: i.op for i in program.instrs()}
    assert not any(i.op == "tl.not" and defs[i.operands[0].name] != "prop"
                   for i in program.instrs()), "negation left above a predicate"
    np.testing.assert_array_equal(evaluate_ir(program), want, err_msg=text)
