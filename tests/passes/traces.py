"""The trace semantics of docs/semantics.md on a small finite system, by brute force: the
reference the pass tests compare the compiler's output with.

The system's states x, y take the values 0 and 1 (4 letters, traces z_0..z_N with N = 4:
1024 traces); props p = x >= 1/2, q = y >= 1/2. `reference` evaluates a formula's AST,
`evaluate_ir` a program instruction by instruction; both give, per trace (rows), the
truth at every step t (columns).
"""

from __future__ import annotations

import itertools

import numpy as np

from pyspect_compiler.frontend import ast as A
from pyspect_compiler.ir.affine import Interval

N = 4
HEAD = ("system s { state x in [0, 1]; state y in [0, 1]; input u in [0, 1]; x+ = u; y+ = u; }\n"
        "prop p = x in [0.5, 1];\nprop q = y in [0.5, 1];\n")
TRACES = np.array(list(itertools.product(range(4), repeat=N + 1)))  # letter = 2 x + y
LETTER_X, LETTER_Y = TRACES // 2, TRACES % 2

IR_OPS = {"tl.eventually_in": "F", "tl.always_in": "G", "tl.until_in": "U",
          "tl.release_in": "R", "tl.eventually": "F", "tl.always": "G", "tl.until": "U",
          "tl.release": "R"}


def _window(a: int, b: int, t: int) -> range:
    return range(t + a, min(t + b, N) + 1)


def eval_op(op: str, window, args: list[np.ndarray]) -> np.ndarray:
    """F, G, U or R over the window (None: [0, N]); column t is the truth at step t."""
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


def next_op(arg: np.ndarray, strong: bool) -> np.ndarray:
    out = np.empty_like(arg)
    out[:, :-1] = arg[:, 1:]
    out[:, -1] = not strong  # strong X is false at the last step, the weak next true
    return out


def reference(f: A.Formula) -> np.ndarray:
    """The formula's truth, read off the AST."""
    if isinstance(f, A.PropRef):
        return (LETTER_X if f.name == "p" else LETTER_Y).astype(bool)
    if isinstance(f, A.TrueF | A.FalseF):
        return np.full(TRACES.shape, isinstance(f, A.TrueF))
    window = None if f.window is None else (int(f.window.lo.value), int(f.window.hi.value))
    if isinstance(f, A.Unary):
        arg = reference(f.arg)
        if f.op == "not":
            return ~arg
        return next_op(arg, True) if f.op == "X" else eval_op(f.op, window, [arg])
    left, right = reference(f.left), reference(f.right)
    if f.op in ("and", "or"):
        return left & right if f.op == "and" else left | right
    return eval_op(f.op, window, [left, right])


def evaluate_ir(program) -> np.ndarray:
    """The program's root, evaluated instruction by instruction."""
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
        elif i.op == "tl.next":
            out = next_op(args[0], i.attr("strong"))
        else:
            window = i.attr("window")
            out = eval_op(IR_OPS[i.op], None if window is None else tuple(map(int, window)),
                          args)
        values[i.result.name] = out
    return values[program.blocks[0].root.name]
