"""Bounded-time operators as compositions of the windowed primitives (docs/semantics.md,
"Bounded operators").

With m = b - a (in the units of the horizon):

    F[a,b] ψ     = pre_for{a, strong}(until_for{m}(ψ, box), box)
    G[a,b] φ     = pre_for{a, weak}(always_for{m}(φ), box)
    φ U[a,b] ψ   = pre_for{a, strong}(until_for{m}(ψ, φ), φ)
    φ R[a,b] ψ   = pre_for{a, weak}(until_for{m}(φ & ψ, ψ) | always_for{m}(ψ), box; escape φ)

`until_for{m}(T, C)` reaches T within m staying in C, `always_for{m}(C)` stays in C
for m, `pre_for{a}(Y, C; E)` stays in C for a and is in Y at t + a, unless it meets
E before (R's release in [t, t + a)); past the horizon a strong pre_for is false, a
weak one true (the window is empty). A zero span is the identity, so no op is made
for it. Each function here is the `expands` fact of its logic op in ir/ops.py; the
lowering pass calls it as `expand(emit, operands, attrs, span)`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

Emit = Callable[..., Any]  # emit(op, operands, attrs, span) -> Value


def window_of(attrs: tuple) -> tuple[float, float]:
    """(a, m): the window's start and its length b - a."""
    a, b = dict(attrs)["window"]
    return float(a), float(b) - float(a)


def _delay(e: Emit, inner: Any, constraint: Any, a: float, strong: bool, span: Any,
           escape: Any = None) -> Any:
    if a == 0:
        return inner
    escape = e("empty", (), (), span) if escape is None else escape
    return e("pre_for", (inner, constraint, escape), (("span", a), ("strong", strong)), span)


def _within(e: Emit, target: Any, constraint: Any, m: float, span: Any) -> Any:
    return target if m == 0 else e("until_for", (target, constraint), (("span", m),), span)


def _hold(e: Emit, constraint: Any, m: float, span: Any) -> Any:
    return constraint if m == 0 else e("always_for", (constraint,), (("span", m),), span)


def expand_eventually(e: Emit, operands: tuple, attrs: tuple, span: Any) -> Any:
    a, m = window_of(attrs)
    box = e("universe", (), (), span)
    return _delay(e, _within(e, operands[0], box, m, span), box, a, True, span)


def expand_always(e: Emit, operands: tuple, attrs: tuple, span: Any) -> Any:
    a, m = window_of(attrs)
    box = e("universe", (), (), span)
    return _delay(e, _hold(e, operands[0], m, span), box, a, False, span)


def expand_until(e: Emit, operands: tuple, attrs: tuple, span: Any) -> Any:
    a, m = window_of(attrs)
    stay, goal = operands
    return _delay(e, _within(e, goal, stay, m, span), stay, a, True, span)


def expand_release(e: Emit, operands: tuple, attrs: tuple, span: Any) -> Any:
    a, m = window_of(attrs)
    release, hold = operands
    if m == 0:
        kept = hold
    else:
        both = e("intersect", (release, hold), (), span)
        kept = e("union", (_within(e, both, hold, m, span), _hold(e, hold, m, span)), (), span)
    return _delay(e, kept, e("universe", (), (), span), a, False, span, escape=release)


def nest_windows(outer: tuple, inner: tuple) -> tuple:
    """F[a,b] F[c,d] = F[a+c, b+d] and G[a,b] G[c,d] = G[a+c, b+d]: every time in
    [a+c, b+d] is t' + s with t' in [a, b], s in [c, d] (in steps too), clipping alike."""
    (a, b), (c, d) = dict(outer)["window"], dict(inner)["window"]
    return (("window", (a + c, b + d)),)
