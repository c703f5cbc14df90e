"""Render a resolved expression back to spec-like text (for error messages).

Parentheses are minimal for the grammar's precedence (+ - < * / < unary - < ^,
with ^ right-associative), so a message quotes a term the way a user writes it.
"""

from __future__ import annotations

from ..frontend.ast import BinOp, Call, Expr, Name, Neg, Num, Var

_PREC = {"+": 1, "-": 1, "*": 2, "/": 2, "^": 4}
_NEG_PREC = 3
_ATOM_PREC = 5


def format_number(value: float) -> str:
    """`2` for integral values, `0.3` otherwise (shortest round-trip repr)."""
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def _prec(expr: Expr) -> int:
    if isinstance(expr, BinOp):
        return _PREC[expr.op]
    if isinstance(expr, Neg) or (isinstance(expr, Num) and expr.value < 0):
        return _NEG_PREC
    return _ATOM_PREC


def _wrap(expr: Expr, needs_parens: bool) -> str:
    text = to_text(expr)
    return f"({text})" if needs_parens else text


def to_text(expr: Expr) -> str:
    """The expression as source text, e.g. `v*tan(delta)/L` or `x - 2*y`."""
    if isinstance(expr, Num):
        return format_number(expr.value)
    if isinstance(expr, Var | Name):
        return expr.name if isinstance(expr, Var) else expr.id
    if isinstance(expr, Neg):
        return "-" + _wrap(expr.operand, _prec(expr.operand) < _NEG_PREC)
    if isinstance(expr, Call):
        return f"{expr.func}({', '.join(to_text(a) for a in expr.args)})"
    if isinstance(expr, BinOp):
        p = _PREC[expr.op]
        if expr.op == "^":
            left = _wrap(expr.left, _prec(expr.left) <= p)
            right = _wrap(expr.right, _prec(expr.right) < _NEG_PREC)  # 2^-x reads back
            return f"{left}^{right}"
        left = _wrap(expr.left, _prec(expr.left) < p)
        right = _wrap(expr.right, _prec(expr.right) < p
                      or (_prec(expr.right) == p and expr.op in "-/"))
        sep = f" {expr.op} " if p == 1 else expr.op
        return f"{left}{sep}{right}"
    raise TypeError(f"not an expression: {expr!r}")
