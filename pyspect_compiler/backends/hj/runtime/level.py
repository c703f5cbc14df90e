"""A nonlinear predicate's set: its implicit function evaluated on the grid.

The expression comes as nested tuples (ir/level.py's `expr_tree`): a number, a
state's name or "t", or (op, operands...). Static, it is one grid array, exact
as a set (the grid value is the function itself). Over time it is a TimeFn
whose bounds over a solver step [t0, t1] come from interval arithmetic in t
(the states are points): a moving disk can pass over a point between the two
ends of a step, so the ends alone would bound it unsoundly.
"""

from __future__ import annotations

import math

import jax.numpy as jnp

from .timefn import TimeFn

TAU = 2.0 * math.pi


def level(ctx, expr):
    """{z : expr(z, t) <= 0}."""
    zs = dict(zip(ctx.grid.names, ctx.mesh(), strict=True))
    full = jnp.zeros(ctx.grid.shape)

    def at(t):
        return ctx.cast(full + _point(expr, zs, t))

    if not _mentions_time(expr):
        return at(0.0)

    def bounds(t0, t1):
        lo, hi = _interval(expr, zs, (t0, t1), ctx.far)
        return ctx.cast(full + lo), ctx.cast(full + hi)

    return TimeFn(at, bounds)


def _mentions_time(expr) -> bool:
    if isinstance(expr, str):
        return expr == "t"
    return isinstance(expr, tuple) and any(_mentions_time(e) for e in expr[1:])


POINT = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b,
    "/": lambda a, b: a / b, "^": lambda a, b: a ** b, "neg": lambda a: -a,
    "sin": jnp.sin, "cos": jnp.cos, "tan": jnp.tan, "sqrt": jnp.sqrt, "exp": jnp.exp,
    "abs": jnp.abs, "min": jnp.minimum, "max": jnp.maximum,
}


def _point(expr, zs, t):
    if isinstance(expr, str):
        return t if expr == "t" else zs[expr]
    if not isinstance(expr, tuple):  # a number (a param's value may be traced)
        return expr
    return POINT[expr[0]](*(_point(e, zs, t) for e in expr[1:]))


# ------------------------------------------------------- interval arithmetic


def _interval(expr, zs, span, far):
    """(lo, hi) of the expression with t in span and every state at its grid point."""
    if isinstance(expr, str):
        return span if expr == "t" else (zs[expr], zs[expr])
    if not isinstance(expr, tuple):  # a number
        return expr, expr
    op, args = expr[0], [_interval(e, zs, span, far) for e in expr[1:]]
    if op == "^":
        return _power(args[0], expr[2], far)
    return INTERVAL[op](*args, far=far)


def _add(a, b, far):
    return a[0] + b[0], a[1] + b[1]


def _sub(a, b, far):
    return a[0] - b[1], a[1] - b[0]


def _mul(a, b, far):
    products = [a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]]
    return _hull(products)


def _div(a, b, far):
    """a * [1/b.hi, 1/b.lo] when b excludes 0; unbounded otherwise."""
    straddles = (b[0] <= 0) & (b[1] >= 0)
    safe_lo = jnp.where(straddles, 1.0, b[0])
    safe_hi = jnp.where(straddles, 1.0, b[1])
    lo, hi = _mul(a, (1.0 / safe_hi, 1.0 / safe_lo), far)
    return jnp.where(straddles, -far, lo), jnp.where(straddles, far, hi)


def _hull(values):
    lo, hi = values[0], values[0]
    for v in values[1:]:
        lo, hi = jnp.minimum(lo, v), jnp.maximum(hi, v)
    return lo, hi


def _power(a, exponent, far):
    """A constant exponent: monotone pieces (an even power has its minimum at 0)."""
    if not isinstance(exponent, float):
        return -far, far  # a variable (or traced param) exponent: nothing is assumed
    lo, hi = a[0] ** exponent, a[1] ** exponent
    if exponent < 0:  # a pole at 0
        straddles = (a[0] <= 0) & (a[1] >= 0)
        lo, hi = jnp.minimum(lo, hi), jnp.maximum(lo, hi)
        return jnp.where(straddles, -far, lo), jnp.where(straddles, far, hi)
    if float(exponent).is_integer() and int(exponent) % 2 == 0:
        straddles = (a[0] <= 0) & (a[1] >= 0)
        return jnp.where(straddles, 0.0, jnp.minimum(lo, hi)), jnp.maximum(lo, hi)
    return jnp.minimum(lo, hi), jnp.maximum(lo, hi)


def _monotone(fn):
    return lambda a, far: (fn(a[0]), fn(a[1]))


def _abs(a, far):
    straddles = (a[0] <= 0) & (a[1] >= 0)
    lo = jnp.where(straddles, 0.0, jnp.minimum(jnp.abs(a[0]), jnp.abs(a[1])))
    return lo, jnp.maximum(jnp.abs(a[0]), jnp.abs(a[1]))


def _hits(a, c, period):
    """Whether [a.lo, a.hi] contains c + k * period for some integer k."""
    return jnp.floor((a[1] - c) / period) * period + c >= a[0]


def _sin(a, far):
    lo, hi = _hull([jnp.sin(a[0]), jnp.sin(a[1])])
    hi = jnp.where(_hits(a, math.pi / 2, TAU), 1.0, hi)
    lo = jnp.where(_hits(a, -math.pi / 2, TAU), -1.0, lo)
    return lo, hi


def _cos(a, far):
    return _sin((a[0] + math.pi / 2, a[1] + math.pi / 2), far)


def _tan(a, far):
    pole = _hits(a, math.pi / 2, math.pi)
    return jnp.where(pole, -far, jnp.tan(a[0])), jnp.where(pole, far, jnp.tan(a[1]))


def _sqrt(a, far):
    return jnp.sqrt(jnp.maximum(a[0], 0.0)), jnp.sqrt(jnp.maximum(a[1], 0.0))


INTERVAL = {
    "+": _add, "-": _sub, "*": _mul, "/": _div,
    "neg": lambda a, far: (-a[1], -a[0]),
    "sin": _sin, "cos": _cos, "tan": _tan, "sqrt": _sqrt, "exp": _monotone(jnp.exp),
    "abs": _abs,
    "min": lambda a, b, far: (jnp.minimum(a[0], b[0]), jnp.minimum(a[1], b[1])),
    "max": lambda a, b, far: (jnp.maximum(a[0], b[0]), jnp.maximum(a[1], b[1])),
}
