"""Sets that vary in time, as functions of t evaluated where a solver needs them.

A predicate over t (a moving halfspace, and the set algebra over such) is
kept as a function V(t) rather than sampled into a tube: the solvers impose
target and constraint at every step's own time, and interpolating samples of
a max/min of moving halfspaces is not the set between samples (it lets a
trajectory inside a moving obstacle between two samples). It also saves the
memory of one full tube per predicate. Results of reach and rci are tubes
(samples at ctx.times); read in between, they are interpolated linearly.

A solver step covers a time span, and a constraint must hold throughout it,
not only at its ends (an obstacle can cross a point between two steps). So
every TimeFn also bounds itself over a span: `bounds(t0, t1) -> (lo, hi)`,
by interval arithmetic over its expression (a moving halfspace is linear in
t, so its extremes are at the ends; max, min and negation propagate the
bounds). The solver imposes a constraint through `hi`: sound, never looser.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import reduce

import jax
import jax.numpy as jnp
from jax import lax

from .rows import Rows


class TimeFn:
    """A set's implicit function at time t, `fn(t)`, and its bounds over a time span."""

    def __init__(self, fn: Callable, bounds: Callable | None = None) -> None:
        self.fn = fn
        # linear in t unless told otherwise: the extremes over [t0, t1] are at its ends
        self.bounds = bounds or (lambda t0, t1: _ends(fn(t0), fn(t1)))

    def __call__(self, t):
        return self.fn(t)


def _ends(a, b):
    return jnp.minimum(a, b), jnp.maximum(a, b)


def is_tube(ctx, value) -> bool:
    return not isinstance(value, TimeFn) and jnp.ndim(value) == ctx.grid.ndim + 1


def is_static(ctx, value) -> bool:
    return not isinstance(value, TimeFn) and not is_tube(ctx, value)


def interpolate(ctx, tube) -> Callable:
    """t -> the tube between its samples (exact at the samples)."""
    count = tube.shape[0]
    horizon = float(ctx.times[-1])

    def at(t):
        position = jnp.clip(t / horizon * (count - 1), 0.0, count - 1.0)
        k = jnp.clip(jnp.floor(position).astype(jnp.int32), 0, count - 2)
        w = (position - k).astype(tube.dtype)
        earlier = lax.dynamic_index_in_dim(tube, k, keepdims=False)
        later = lax.dynamic_index_in_dim(tube, k + 1, keepdims=False)
        return earlier + w * (later - earlier)

    return at


def as_time_fn(ctx, value, rows: Rows | None = None) -> TimeFn:
    """Any set value as a TimeFn (a tube within one sample interval is linear in t).
    `rows` (rows.py): a tube is read on those stepping rows, padded once, here."""
    if isinstance(value, TimeFn):
        return value
    value = ctx.cast(value)
    if is_tube(ctx, value):
        # A tube is an earlier solve's own approximation, sampled: read at the step's
        # time (t0), as reference solvers read a tube, rather than bounded over the step.
        at = interpolate(ctx, value if rows is None else rows.widen(value))
        return TimeFn(at, lambda t0, t1: (at(t0), at(t0)))
    return TimeFn(lambda t: value, lambda t0, t1: (value, value))


# The set algebra on implicit functions, and how each op maps bounds (lo, hi).
OPS = {
    "neg": (lambda vs: -vs[0], lambda bs: (-bs[0][1], -bs[0][0])),
    "max": (lambda vs: reduce(jnp.maximum, vs),
            lambda bs: (reduce(jnp.maximum, [b[0] for b in bs]),
                        reduce(jnp.maximum, [b[1] for b in bs]))),
    "min": (lambda vs: reduce(jnp.minimum, vs),
            lambda bs: (reduce(jnp.minimum, [b[0] for b in bs]),
                        reduce(jnp.minimum, [b[1] for b in bs]))),
}


def combine(ctx, sets, kind: str):
    """The op `kind` over set values: an array when none is a TimeFn, else a TimeFn."""
    op, bound_op = OPS[kind]
    if not any(isinstance(s, TimeFn) for s in sets):
        return op([ctx.cast(s) for s in sets])
    fns = [as_time_fn(ctx, s) for s in sets]
    return TimeFn(lambda t: op([ctx.cast(f(t)) for f in fns]),
                  lambda t0, t1: bound_op([f.bounds(t0, t1) for f in fns]))


def sample(ctx, value):
    """A value as it leaves the program: static array, or a tube over ctx.times."""
    if isinstance(value, TimeFn):
        return ctx.cast(jax.vmap(lambda t: ctx.cast(value(t)))(ctx.times_array()))
    return ctx.cast(value)
