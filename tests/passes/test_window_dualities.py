"""NNF, desugaring and simplification of bounded operators, by brute force: on every trace
of a small finite system, random formulas mean the same before and after the passes.

The system's states x, y take the values 0 and 1 (4 letters, traces z_0..z_N with N = 4:
1024 traces); props p = x >= 1/2, q = y >= 1/2. The reference evaluates the AST by the
trace semantics of docs/semantics.md ("Bounded operators"); the passes' output is
evaluated instruction by instruction from the IR.
"""

from __future__ import annotations

import itertools
import random

import numpy as np
import pytest

from pyspect_compiler import parse
from pyspect_compiler.frontend import ast as A
from pyspect_compiler.ir.affine import Interval
from pyspect_compiler.ir.build import build_program
from pyspect_compiler.passes import run_pipeline

N = 4
HEAD = ("system s { state x in [0, 1]; state y in [0, 1]; input u in [0, 1]; x+ = u; y+ = u; }\n"
        "prop p = x in [0.5, 1];\nprop q = y in [0.5, 1];\n")
TRACES = np.array(list(itertools.product(range(4), repeat=N + 1)))  # letter = 2 x + y
LETTER_X, LETTER_Y = TRACES // 2, TRACES % 2


def _window(a: int, b: int, t: int) -> range:
    return range(t + a, min(t + b, N) + 1)


def _eval_op(op: str, window, args: list[np.ndarray]) -> np.ndarray:
    """Column t: the truth at step t, for every trace (rows)."""
    out = np.zeros_like(args[0]) if args else None
    a, b = window if window is not None else (0, N)
    for t in range(N + 1):
        w = _window(a, b, t)
        if op in ("F", "G"):
            vals = [args[0][:, s] for s in w]
            out[:, t] = np.any(vals, axis=0) if op == "F" else np.all(vals, axis=0) \
                if vals else (op == "G")
        elif op in ("U", "R"):
            left, right = args
            acc = np.zeros(len(left), bool) if op == "U" else np.ones(len(left), bool)
            for s in w:
                before = np.all([left[:, k] for k in range(t, s)], axis=0) if s > t else True
                some = np.any([left[:, k] for k in range(t, s)], axis=0) if s > t else False
                acc = acc | (right[:, s] & before) if op == "U" else acc & (right[:, s] | some)
            out[:, t] = acc
    return out


def reference(f: A.Formula) -> np.ndarray:
    if isinstance(f, A.PropRef):
        return (LETTER_X if f.name == "p" else LETTER_Y).astype(bool)
    if isinstance(f, A.TrueF | A.FalseF):
        return np.full(TRACES.shape, isinstance(f, A.TrueF))
    window = None if f.window is None else (int(f.window.lo.value), int(f.window.hi.value))
    if isinstance(f, A.Unary):
        arg = reference(f.arg)
        return ~arg if f.op == "not" else _eval_op(f.op, window, [arg])
    left, right = reference(f.left), reference(f.right)
    if f.op in ("and", "or"):
        return left & right if f.op == "and" else left | right
    return _eval_op(f.op, window, [left, right])


IR_OPS = {"tl.eventually_in": "F", "tl.always_in": "G", "tl.until_in": "U",
          "tl.release_in": "R", "tl.eventually": "F", "tl.always": "G", "tl.until": "U",
          "tl.release": "R"}


def evaluate_ir(program) -> np.ndarray:
    values: dict[str, np.ndarray] = {}
    for i in program.instrs():
        args = [values[v.name] for v in i.operands]
        if i.op == "prop":
            pred = i.attr("pred")
            assert isinstance(pred, Interval)
            letters = LETTER_X if pred.expr.coeffs[0][0] == "x" else LETTER_Y
            out = (letters >= pred.lo) & (letters <= pred.hi)
        elif i.op in ("true", "false"):
            out = np.full(TRACES.shape, i.op == "true")
        elif i.op == "tl.not":
            out = ~args[0]
        elif i.op in ("tl.and", "tl.or"):
            out = np.logical_and.reduce(args) if i.op == "tl.and" else np.logical_or.reduce(args)
        else:
            window = i.attr("window")
            out = _eval_op(IR_OPS[i.op], None if window is None else tuple(map(int, window)),
                           args)
        values[i.result.name] = out
    return values[program.blocks[0].root.name]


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
