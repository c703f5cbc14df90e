"""Render a resolved expression as spec text (error messages) or Python (codegen).

Parentheses are minimal for the grammar's precedence (read from spec.lark by
frontend/precedence.py), so a message quotes a term the way a user writes it.
"""

from __future__ import annotations

from collections.abc import Callable

from ..frontend.ast import BinOp, Call, Expr, Name, Neg, Num, Var
from ..frontend.printer import ARITH_LEVEL, ATOM, NEG, POWER, format_number

_PREC = {**ARITH_LEVEL, "^": POWER}  # the grammar's ladder (frontend/precedence.py)
_NEG_PREC = NEG
_ATOM_PREC = ATOM


def _prec(expr: Expr) -> int:
    if isinstance(expr, BinOp):
        return _PREC[expr.op]
    if isinstance(expr, Neg) or (isinstance(expr, Num) and expr.value < 0):
        return _NEG_PREC
    return _ATOM_PREC


class _Style:
    """How leaves, calls and operators are spelled: spec text or Python source."""

    def __init__(self, python: bool = False, name_of=None, module: str = "jnp") -> None:
        self.python, self.module = python, module
        self.name_of = name_of or (lambda name: name)

    def call(self, func: str, args: list[str]) -> str:
        if not self.python:
            return f"{func}({', '.join(args)})"
        if func == "ifle":  # internal: x where a <= b else y
            a, b, x, y = args
            return f"{self.module}.where({a} <= {b}, {x}, {y})"
        name = {"min": "minimum", "max": "maximum"}.get(func, func)
        return f"{self.module}.{name}({', '.join(args)})"

    def op(self, op: str) -> str:
        if not self.python:
            return f" {op} " if op in "+-" else op
        return " ** " if op == "^" else f" {op} "


def _render(expr: Expr, style: _Style) -> str:
    def wrap(child: Expr, needs_parens: bool) -> str:
        text = _render(child, style)
        return f"({text})" if needs_parens else text

    if isinstance(expr, Num):
        return format_number(expr.value)
    if isinstance(expr, Var | Name):
        return style.name_of(expr.name if isinstance(expr, Var) else expr.id)
    if isinstance(expr, Neg):
        return "-" + wrap(expr.operand, _prec(expr.operand) < _NEG_PREC)
    if isinstance(expr, Call):
        return style.call(expr.func, [_render(a, style) for a in expr.args])
    if isinstance(expr, BinOp):
        p = _PREC[expr.op]
        if expr.op == "^":  # right-associative; 2^-x reads back in both languages
            left = wrap(expr.left, _prec(expr.left) <= p)
            right = wrap(expr.right, _prec(expr.right) < _NEG_PREC)
        else:
            left = wrap(expr.left, _prec(expr.left) < p)
            right = wrap(expr.right, _prec(expr.right) < p
                         or (_prec(expr.right) == p and expr.op in "-/"))
        return f"{left}{style.op(expr.op)}{right}"
    raise TypeError(f"not an expression: {expr!r}")


def to_text(expr: Expr) -> str:
    """The expression as source text, e.g. `v*tan(delta)/L` or `x - 2*y`."""
    return _render(expr, _Style())


def to_python(expr: Expr, name_of: Callable[[str], str] | None = None,
              module: str = "jnp") -> str:
    """The expression as a Python expression over `module` (jax.numpy or numpy).

    For generated programs: `name_of` maps a variable to the Python name that
    holds it (e.g. `lambda n: f"z[{i}]"`). Integral exponents print as ints so
    `x ** 3` stays exact for negative x.
    """
    return _render(expr, _Style(python=True, name_of=name_of, module=module))
