"""Windowed operators on the grid: until_for, always_for, pre_for (docs/semantics.md,
"Bounded operators"), over static, time-invariant operands (the checker enforces it).

Time-invariant dynamics and operands make a solve depend on the time to go only: the
reach tube R of reach(T, C) over the horizon holds at time t the set that reaches T
within T_h - t. So the window [t, t + m] clipped at the horizon is R at max(t, T_h - m):
one solve gives every start, the clipped ones being its intermediate values.

pre_for(Y, C, E){a} needs, for each start t <= T_h - a, the backward solve of duration
a from Y(t + a) (imposing C, and E as a target: R's escape); they run batched (vmap),
one per time sample. The starts past the horizon are empty (strong) or, weak, the one
solve from C at the horizon (stay in C up to it, unless E comes first).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
from jax import lax

from .integrators import repeat, tvd_rk
from .solver import rci, reach, spatial_rhs, within_box
from .timefn import is_tube


def intervals_of(ctx, span: float) -> int:
    """A span in seconds as a whole number of sample intervals (the compiler checked)."""
    interval = ctx.horizon / (len(ctx.times) - 1)
    return int(round(span / interval))


def _clipped(ctx, tube, span: float):
    """The tube read at max(t, T_h - span): the window's solve, clipped at the horizon."""
    count = len(ctx.times)
    index = np.maximum(np.arange(count), count - 1 - intervals_of(ctx, span))
    return tube[jnp.asarray(index)]


def until_for(ctx, target, constraint, span: float):
    """Reach the target within span, in the constraint until then."""
    return _clipped(ctx, reach(ctx, target, constraint), span)


def always_for(ctx, constraint, span: float):
    """Stay in the constraint for span."""
    return _clipped(ctx, rci(ctx, constraint), span)


def _stepper(ctx, constraint, escape):
    """v -> v one sample interval earlier, imposing the constraint and the escape."""
    rows = ctx.rows
    step, dt, substeps = tvd_rk(ctx.integrator), ctx.dt, ctx.substeps
    rhs = spatial_rhs(ctx, rows)
    c = rows.widen(ctx.cast(within_box(ctx, constraint)))
    g = rows.widen(ctx.cast(escape))

    def interval(v):
        def substep(_, v):
            return jnp.minimum(jnp.maximum(step(v, rhs, dt), c), g)
        return repeat(substep, substeps, v, ctx.steps_in_place, rows.width)
    return interval


def pre_for(ctx, target, constraint, escape, span: float, strong: bool):
    """In the constraint for span and in the target at its end, unless the escape first."""
    count, a = len(ctx.times), intervals_of(ctx, span)
    interval = _stepper(ctx, constraint, escape)
    tube = ctx.cast(target)

    def delayed(v):
        return lax.fori_loop(0, a, lambda _, v: interval(v), v)
    if is_tube(ctx, tube):  # the target at t + a for every start t = 0 .. T_h - a
        heads = jax.vmap(delayed)(tube[a:])
    else:  # a static target: every start solves the same problem, so solve it once
        heads = jnp.broadcast_to(delayed(tube), (count - a, *ctx.grid.shape))
    if strong:
        tail = jnp.full((a, *ctx.grid.shape), ctx.far, dtype=heads.dtype)
    else:  # from C at the horizon, one interval per step back: the starts T_h - a + 1 ..
        start = jnp.minimum(ctx.cast(within_box(ctx, constraint)), ctx.cast(escape))

        def back(v, _):
            v = interval(v)
            return v, v
        _, earlier = lax.scan(back, start, None, length=a - 1)
        tail = jnp.concatenate([earlier[::-1], start[None]], axis=0)
    return jnp.concatenate([heads, tail], axis=0)


def delay_chain(ctx, end, constraint, escape, span: float):
    """(a + 1, *grid) in sample intervals a = span: [j] is j intervals of pre_for's solve
    before its end set `end` (stay in the constraint, the escape as a target): the chain
    of one window entered a intervals before its end, every intermediate value kept (a
    policy steers into them; the tube of pre_for holds only [a])."""
    interval = _stepper(ctx, constraint, escape)
    end = ctx.cast(end)

    def back(v, _):
        v = interval(v)
        return v, v
    _, earlier = lax.scan(back, end, None, length=intervals_of(ctx, span))
    return jnp.concatenate([end[None], earlier], axis=0)
