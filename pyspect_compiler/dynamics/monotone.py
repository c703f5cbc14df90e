"""When is the optimal input of a non-affine system at a vertex of its box?

If f(z, u, d) = r(z) + sum_i c_i(z) phi_i(z, w_i) summed over the inputs and
disturbances w_i (each additive term holds at most one of them, and w_i enters
every equation through the same scalar phi_i up to a w-free factor c_ji(z)),
then p . f = r.p + sum_i (p . c_i(z)) phi_i(z, w_i) is separable, and when each
phi_i is monotone in w_i for every fixed z its optimum over the box is at a
vertex. Monotonicity is proven by the sign of d phi_i / d w_i: the factors of
the derivative that depend on w_i must keep one sign on the whole box (interval
bounds); factors free of w_i depend on z alone and are constant for fixed z.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..diagnostics import CompileError
from ..frontend.ast import BinOp, Expr, Neg, System
from ..frontend.printer import format_number
from .interval import Interval, Undefined, interval
from .symbolic import ONE, affine_decompose, diff, free_vars, simplify
from .text import to_text

VERTEX_HINT = ("HJ needs dynamics that are control-affine, or in which each input and "
               "disturbance enters separately and monotonically on its box")
_NO_CLOSED_FORM = "the optimal input has no closed form"


def additive_terms(expr: Expr) -> list[Expr]:
    """The summands of expr (signs kept inside: a - b gives a and -b)."""
    if isinstance(expr, BinOp) and expr.op in "+-":
        right = additive_terms(expr.right)
        if expr.op == "-":
            right = [Neg(t, t.span) for t in right]
        return additive_terms(expr.left) + right
    if isinstance(expr, Neg):
        return [Neg(t, t.span) for t in additive_terms(expr.operand)]
    return [expr]


def factors(expr: Expr) -> list[tuple[Expr, int]]:
    """expr as a product of (factor, +1 | -1) (numerator / denominator); signs dropped."""
    if isinstance(expr, BinOp) and expr.op in "*/":
        right = factors(expr.right)
        if expr.op == "/":
            right = [(f, -k) for f, k in right]
        return factors(expr.left) + right
    if isinstance(expr, Neg):
        return factors(expr.operand)
    return [(expr, 1)]


def _dependent(expr: Expr, name: str) -> list[tuple[Expr, int]]:
    return [(f, k) for f, k in factors(expr) if name in free_vars(f)]


def _product(parts: list[tuple[Expr, int]]) -> Expr:
    out: Expr = ONE
    for f, k in parts:
        out = BinOp("*" if k > 0 else "/", out, f)
    return simplify(out)


def _keeps_sign(expr: Expr, is_denominator: bool, box: Mapping[str, Interval]) -> bool:
    try:
        lo, hi = interval(expr, box)
    except Undefined:
        return False
    if is_denominator:
        return lo > 0 or hi < 0
    return lo >= 0 or hi <= 0


def _describe(system: System, name: str) -> str:
    decl = next(v for v in system.inputs + system.disturbances if v.name == name)
    role = "input" if decl in system.inputs else "disturbance"
    return f"the {role} '{name}' on [{format_number(decl.lo)}, {format_number(decl.hi)}]"


def _check_one(system: System, name: str, parts: list[Expr],
               box: Mapping[str, Interval]) -> None:
    """parts: the w-dependent sum of each equation in which `name` appears."""
    try:
        for part in parts:
            affine_decompose(part, [name])
        return  # affine in this name everywhere: p . f is affine in it
    except CompileError:
        pass
    shapes = [_dependent(p, name) for p in parts]
    where = shapes[0][0][0] if shapes[0] else parts[0]
    for part, shape in zip(parts[1:], shapes[1:], strict=True):
        if shape != shapes[0]:
            raise CompileError(
                f"{_describe(system, name)} enters two equations through different "
                f"functions, {to_text(_product(shapes[0]))} and {to_text(_product(shape))}; "
                f"{_NO_CLOSED_FORM}", part.span, VERTEX_HINT)
    derivative = diff(_product(shapes[0]), name)
    for factor, k in _dependent(derivative, name):
        if not _keeps_sign(factor, k < 0, box):
            raise CompileError(
                f"{_describe(system, name)} enters through {to_text(where)}, which is not "
                f"monotone in it for every state; {_NO_CLOSED_FORM}", where.span, VERTEX_HINT)


def check_vertex_optimal(system: System, rhs: Sequence[Expr]) -> None:
    """Raise a CompileError at the first term that breaks the vertex property."""
    decls = system.states + system.inputs + system.disturbances
    box = {v.name: (float(v.lo), float(v.hi)) for v in decls}
    controlled = [v.name for v in system.inputs + system.disturbances]
    per_name: dict[str, list[Expr]] = {n: [] for n in controlled}
    for expr in rhs:
        grouped: dict[str, list[Expr]] = {}
        for term in additive_terms(expr):
            present = [n for n in controlled if n in free_vars(term)]
            if len(present) > 1:
                raise CompileError(
                    f"{_describe(system, present[0])} and {_describe(system, present[1])} "
                    f"enter jointly through {to_text(term)}; {_NO_CLOSED_FORM}",
                    term.span, VERTEX_HINT)
            if present:
                grouped.setdefault(present[0], []).append(term)
        for n, terms in grouped.items():
            total = terms[0]
            for t in terms[1:]:
                total = BinOp("+", total, t, t.span)
            per_name[n].append(total)
    for n in controlled:
        if per_name[n]:
            _check_one(system, n, per_name[n], box)
