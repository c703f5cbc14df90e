"""Render a resolved expression as message text or Python (codegen): the one expression
printer (frontend/printer.render_expr) in two styles.

Parentheses are minimal for the grammar's precedence (read from spec.lark by
frontend/precedence.py), so a message quotes a term the way a user writes it.
"""

from __future__ import annotations

from collections.abc import Callable

from ..frontend.ast import Expr
from ..frontend.printer import ExprStyle, render_expr


def _python_call(module: str) -> Callable[[str, list[str]], str]:
    def call(func: str, args: list[str]) -> str:
        if func == "ifle":  # internal: x where a <= b else y
            a, b, x, y = args
            return f"{module}.where({a} <= {b}, {x}, {y})"
        name = {"min": "minimum", "max": "maximum"}.get(func, func)
        return f"{module}.{name}({', '.join(args)})"
    return call


MESSAGE = ExprStyle(op=lambda op: f" {op} " if op in "+-" else op, exact=False)


def to_text(expr: Expr) -> str:
    """The expression as source text, e.g. `v*tan(delta)/L` or `x - 2*y`."""
    return render_expr(expr, MESSAGE)


def to_python(expr: Expr, name_of: Callable[[str], str] | None = None,
              module: str = "jnp") -> str:
    """The expression as a Python expression over `module` (jax.numpy or numpy).

    For generated programs: `name_of` maps a variable to the Python name that
    holds it (e.g. `lambda n: f"z[{i}]"`). Integral exponents print as ints so
    `x ** 3` stays exact for negative x.
    """
    style = ExprStyle(op=lambda op: " ** " if op == "^" else f" {op} ", exact=False,
                      name_of=name_of or str, call=_python_call(module), params=True)
    return render_expr(expr, style)
