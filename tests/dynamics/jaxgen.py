"""Test oracle: a resolved expression compiled to an elementwise JAX function by closures.

`to_jax(expr)` returns `fn(env)` where env maps variable names to arrays (or
scalars); the result broadcasts like numpy. The expression tree is walked once,
at compile time, into nested closures, so calling `fn` inside `jax.jit` traces
straight-line jax.numpy code.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import jax.numpy as jnp

from pyspect_compiler.frontend.ast import Call, Expr, Name, Neg, Num, Var

JaxFn = Callable[[Mapping[str, object]], object]

_FUNCS = {
    "sin": jnp.sin, "cos": jnp.cos, "tan": jnp.tan, "sqrt": jnp.sqrt, "exp": jnp.exp,
    "abs": jnp.abs, "min": jnp.minimum, "max": jnp.maximum, "log": jnp.log,
    "sign": jnp.sign, "ifle": lambda a, b, x, y: jnp.where(a <= b, x, y),
}
_ARITH = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b,
    "*": lambda a, b: a * b, "/": lambda a, b: a / b,
}


def _integer_power(base: JaxFn, n: int) -> JaxFn:
    # x ** int lowers to lax.integer_pow: repeated multiplication, exact signs
    # for negative bases (jnp.power with a float exponent would give nan).
    return lambda env: jnp.asarray(base(env)) ** n


def to_jax(expr: Expr) -> JaxFn:
    """An elementwise function env -> array evaluating expr with jax.numpy."""
    if isinstance(expr, Num):
        value = float(expr.value)
        return lambda env: jnp.asarray(value)
    if isinstance(expr, Var | Name):
        name = expr.name if isinstance(expr, Var) else expr.id
        return lambda env: jnp.asarray(env[name])
    if isinstance(expr, Neg):
        inner = to_jax(expr.operand)
        return lambda env: -inner(env)
    if isinstance(expr, Call):
        fn = _FUNCS[expr.func]
        args = tuple(to_jax(a) for a in expr.args)
        return lambda env: fn(*(a(env) for a in args))
    left = to_jax(expr.left)
    if expr.op == "^":
        right = expr.right
        if isinstance(right, Num) and right.value == int(right.value) and abs(right.value) <= 64:
            return _integer_power(left, int(right.value))
        exponent = to_jax(right)
        return lambda env: jnp.power(left(env), exponent(env))
    op, right_fn = _ARITH[expr.op], to_jax(expr.right)
    return lambda env: op(left(env), right_fn(env))
