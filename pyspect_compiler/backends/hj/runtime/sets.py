"""Implicit functions of sets on the grid: negative inside, zero on the boundary.

A static set is one grid array; a predicate that depends on t is a function
of t (timefn.TimeFn), and results of reach/rci are tubes of shape
(time_samples, *grid). Operations broadcast among the three.
The universe is the state box: on the grid it is everywhere inside, so it is
a negative constant (the box itself is enforced by every solve, see grid.pad).
"""

from __future__ import annotations

from collections.abc import Mapping

import jax.numpy as jnp
import numpy as np

from .timefn import TimeFn, combine


def box(ctx, bounds: Mapping[str, tuple[float, float]]):
    """{z : lo_v <= z_v <= hi_v for each named state v}; states not named are unbounded."""
    grid, zs = ctx.grid, ctx.mesh()
    value = None
    for name, (lo, hi) in bounds.items():
        i = ctx.state_index(name)
        centre, half = (lo + hi) / 2.0, (hi - lo) / 2.0
        offset = zs[i] - centre
        if grid.periodic[i]:
            period = grid.hi[i] - grid.lo[i]
            offset = jnp.mod(offset + period / 2.0, period) - period / 2.0
        # signed distance to the interval (exact inside the box, L-inf outside)
        side = jnp.abs(offset) - half
        value = side if value is None else jnp.maximum(value, side)
    return universe(ctx) if value is None else ctx.cast(value)


def halfspace(ctx, coeffs: Mapping[str, float], bound: float):
    """{z : sum_v coeffs[v] z_v <= bound}; a key "t" makes it a function of time."""
    zs = ctx.mesh()
    # a coefficient may be traced (a `param`); only exact zeros known now are dropped
    spatial = {v: c for v, c in coeffs.items() if v != "t" and not _is_zero(c)}
    rate = coeffs.get("t", 0.0)
    squares = sum(c * c for c in spatial.values())
    if not spatial:
        norm = 1.0 if _is_zero(rate) else abs(rate)
    else:
        norm = float(np.sqrt(squares)) if isinstance(squares, float | int) else jnp.sqrt(squares)
    # divided by |coeffs| so that the value is the signed distance to the plane
    value = -bound / norm
    for name, c in spatial.items():
        value = value + (c / norm) * zs[ctx.state_index(name)]
    if not _is_zero(rate):
        return TimeFn(lambda t: ctx.cast(value + (rate / norm) * t))
    return ctx.cast(value)


def _is_zero(c) -> bool:
    return isinstance(c, float | int) and c == 0.0


def universe(ctx):
    return ctx.cast(jnp.full(ctx.grid.shape, -ctx.far))


def empty(ctx):
    return ctx.cast(jnp.full(ctx.grid.shape, ctx.far))


def complement(ctx, a):
    return combine(ctx, [a], "neg")


def intersect(ctx, *sets):
    if not sets:
        return universe(ctx)
    return combine(ctx, sets, "max")


def union(ctx, *sets):
    if not sets:
        return empty(ctx)
    return combine(ctx, sets, "min")
