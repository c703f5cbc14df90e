"""Interval bounds of an expression over a box of its variables.

Used to prove facts for every point of a box (e.g. "this derivative never
changes sign"). Bounds are outer (sound) but not necessarily tight. Where the
expression may be undefined on the box (a pole of tan, a division by an
interval containing 0, sqrt or log of a negative number) `Undefined` is raised.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..frontend.ast import Call, Expr, Name, Neg, Num, Var

Interval = tuple[float, float]


class Undefined(Exception):
    """The expression may be undefined somewhere on the box."""


def _hull(*points: float) -> Interval:
    values = [p for p in points if not math.isnan(p)]
    if len(values) < len(points):
        raise Undefined
    return min(values), max(values)


def _mul(a: Interval, b: Interval) -> Interval:
    products = [x * y if not (x == 0 or y == 0) else 0.0 for x in a for y in b]
    return _hull(*products)


def _div(a: Interval, b: Interval) -> Interval:
    if b[0] <= 0.0 <= b[1]:
        raise Undefined
    return _mul(a, (1.0 / b[1], 1.0 / b[0]))


def _int_pow(a: Interval, n: int) -> Interval:
    if n < 0:
        return _div((1.0, 1.0), _int_pow(a, -n))
    lo, hi = a[0] ** n, a[1] ** n
    if n % 2 == 0 and a[0] <= 0.0 <= a[1]:
        return 0.0, max(lo, hi)
    return _hull(lo, hi)


def _pow(a: Interval, b: Interval) -> Interval:
    if b[0] == b[1] and b[0] == int(b[0]):
        return _int_pow(a, int(b[0]))
    if a[0] < 0.0 or (a[0] == 0.0 and b[0] <= 0.0):
        raise Undefined
    lo_log = math.log(a[0]) if a[0] > 0 else -math.inf
    return _exp(_mul((lo_log, math.log(a[1]) if a[1] > 0 else -math.inf), b))


def _exp(a: Interval) -> Interval:
    return math.exp(min(a[0], 700.0)), math.exp(min(a[1], 700.0))


def _periodic_extrema(a: Interval, phase: float) -> Interval:
    """Bounds of cos(x - phase) over a: extrema at multiples of pi from phase."""
    lo, hi = a
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi - lo >= 2 * math.pi:
        return -1.0, 1.0
    values = [math.cos(lo - phase), math.cos(hi - phase)]
    k = math.ceil((lo - phase) / math.pi)
    while phase + k * math.pi <= hi:
        values.append(1.0 if k % 2 == 0 else -1.0)
        k += 1
    return min(values), max(values)


def _tan(a: Interval) -> Interval:
    lo, hi = a
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise Undefined
    first_pole = math.pi / 2 + math.ceil((lo - math.pi / 2) / math.pi) * math.pi
    if first_pole <= hi:
        raise Undefined
    return math.tan(lo), math.tan(hi)


def _sqrt(a: Interval) -> Interval:
    if a[0] < 0.0:
        raise Undefined
    return math.sqrt(a[0]), math.sqrt(a[1])


def _log(a: Interval) -> Interval:
    if a[0] <= 0.0:
        raise Undefined
    return math.log(a[0]), math.log(a[1])


def _abs(a: Interval) -> Interval:
    if a[0] <= 0.0 <= a[1]:
        return 0.0, max(-a[0], a[1])
    return _hull(abs(a[0]), abs(a[1]))


def _sign(a: Interval) -> Interval:
    def s(x: float) -> float:
        return float((x > 0) - (x < 0))
    return s(a[0]), s(a[1])


_FUNCS = {
    "sin": lambda a: _periodic_extrema(a, math.pi / 2),
    "cos": lambda a: _periodic_extrema(a, 0.0),
    "tan": _tan, "sqrt": _sqrt, "exp": _exp, "abs": _abs, "log": _log, "sign": _sign,
    "min": lambda a, b: (min(a[0], b[0]), min(a[1], b[1])),
    "max": lambda a, b: (max(a[0], b[0]), max(a[1], b[1])),
    "ifle": lambda a, b, x, y: _hull(x[0], x[1], y[0], y[1]),
}
_ARITH = {
    "+": lambda a, b: (a[0] + b[0], a[1] + b[1]),
    "-": lambda a, b: (a[0] - b[1], a[1] - b[0]),
    "*": _mul, "/": _div, "^": _pow,
}


def interval(expr: Expr, box: Mapping[str, Interval]) -> Interval:
    """Outer bounds (lo, hi) of expr when each variable ranges over box[name]."""
    if isinstance(expr, Num):
        return expr.value, expr.value
    if isinstance(expr, Var | Name):
        return box[expr.name if isinstance(expr, Var) else expr.id]
    if isinstance(expr, Neg):
        lo, hi = interval(expr.operand, box)
        return -hi, -lo
    if isinstance(expr, Call):
        return _FUNCS[expr.func](*(interval(a, box) for a in expr.args))
    bounds = _ARITH[expr.op](interval(expr.left, box), interval(expr.right, box))
    return _hull(*bounds)
