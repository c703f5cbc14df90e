"""The static set constructors and Boolean operations of the runtime API.

Every set lies inside the state box (the universe): constructors clip to it and
complement is taken inside it.
"""

from __future__ import annotations

from functools import reduce as fold

import numpy as np

from .complement import complement_in_box
from .context import HZContext, Tube, Value, broadcast
from .ops import halfspace_intersection, intersection
from .ops import union as union2
from .zonotope import HybridZonotope, box_set, empty_set


class NotErodible(ValueError):
    """A program whose sets do not shrink with their predicates (policy.py then keeps no
    margin)."""


def box(ctx: HZContext, bounds: dict[str, tuple[float, float]]) -> HybridZonotope:
    """The state box with the named states restricted to [lo, hi]."""
    lo, hi = ctx.state_box.box[0].copy(), ctx.state_box.box[1].copy()
    for name, (a, b) in bounds.items():
        i = ctx.state_index(name)
        e = ctx.erode_by[i]
        lo[i], hi[i] = max(lo[i], float(a) + e), min(hi[i], float(b) - e)
    return box_set(lo, hi)


def universe(ctx: HZContext) -> HybridZonotope:
    return ctx.state_box


def empty(ctx: HZContext) -> HybridZonotope:
    return empty_set(ctx.n)


def halfspace(ctx: HZContext, coeffs: dict[str, float], bound: float) -> Value:
    """{z in box | sum coeffs[v] * v <= bound}; a "t" coefficient (t = k dt) makes a tube."""
    h = np.zeros(ctx.n)
    t_coef = 0.0
    for name, a in coeffs.items():
        if name == "t":
            t_coef = float(a)
        else:
            h[ctx.state_index(name)] += float(a)
    bound = float(bound) - float(np.abs(h) @ ctx.erode_by)     # h·(z + δ) <= b for |δ| <= e
    if t_coef == 0.0:
        return halfspace_intersection(ctx.state_box, h, float(bound))
    dt = ctx.system.dt
    return Tube([halfspace_intersection(ctx.state_box, h, float(bound) - t_coef * k * dt)
                 for k in range(ctx.steps + 1)])


def complement(ctx: HZContext, a: Value) -> Value:
    """The state box minus a (its closure: boundaries belong to both sides)."""
    if np.any(ctx.erode_by):
        # the complement of an eroded set grows: no eroded program through a complement
        raise NotErodible("complement")
    return broadcast(ctx, lambda s: complement_in_box(s, ctx.state_box), a)


def intersect(ctx: HZContext, *sets: Value) -> Value:
    if not sets:
        return ctx.state_box
    return broadcast(ctx, lambda *ss: fold(intersection, ss), *sets)


def union(ctx: HZContext, *sets: Value) -> Value:
    if not sets:
        return empty_set(ctx.n)
    return broadcast(ctx, lambda *ss: fold(union2, ss), *sets)
