"""Predicate lowering: affine predicates to boxes and halfspaces (docs/semantics.md, "Semantics").

    x in [a, b]            box x=[a, b]
    e in [a, b]            e <= b and -e <= -a as halfspaces (e affine, not a lone state)
    e0 op e1 op e2 ...     one halfspace per comparison, intersected (closed: < is <=);
                           two comparisons bounding one state with unit coefficients
                           and no t become that state's box bounds
    true, false            universe, empty
    complement of a box, halfspace or their intersection
                           the exact union of the complementary halfspaces
                           (a box's: its 2k outer halfspaces)

    lhs <= rhs, a nonlinear term
                           level {expr = lhs - rhs} (rhs - lhs for >=): the set where the
                           implicit function is <= 0 (ir/level.py); its complement is the
                           level set of the negated function (closed: exact)

A comparison without variables folds to universe or empty.
"""

from __future__ import annotations

from ..diagnostics import CompileError
from ..frontend.params import as_number
from ..ir.affine import Affine, Chain, Interval
from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value
from ..ir.level import difference, is_expr, negated
from .base import copy, rebuild, register
from .simplify import make_nary

Constraint = tuple[tuple[tuple[str, float], ...], float]  # coeffs . v <= bound


@register("lower-predicates")
def lower_predicates(program: Program) -> Program:
    return rebuild(program, lower_predicate)


def lower_predicate(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
    """The pass's rewrite (reads only the instruction's op, attributes and span)."""
    if instr.op == "prop":
        pred = instr.attr("pred")
        return _set_of(b, _constraints(pred), instr.span, _levels(pred))
    if instr.op in ("true", "false"):
        return b.emit("universe" if instr.op == "true" else "empty", span=instr.span)
    if instr.op == "complement":
        outer = _complement(b, operands[0], instr.span)
        if outer is not None:
            return outer
    if instr.op in ("intersect", "union"):
        return make_nary(b, instr.op, list(operands), instr.span, splice=True)
    return copy(b, instr, operands)


def _constraints(pred: Interval | Chain) -> list[Constraint] | None:
    """The predicate as `coeffs . v <= bound` constraints; None when it is unsatisfiable."""
    if isinstance(pred, Interval):
        pairs = [(Affine((), pred.lo), "<=", pred.expr), (pred.expr, "<=", Affine((), pred.hi))]
    else:
        pairs = list(zip(pred.terms, pred.ops, pred.terms[1:], strict=False))
    out: list[Constraint] = []
    for left, op, right in pairs:
        if is_expr(left) or is_expr(right):
            continue  # a level set (_levels)
        diff = left.plus(right.scaled(-1.0)) if op in ("<", "<=") else right.plus(left.scaled(-1))
        if not diff.coeffs:  # a constant comparison: diff < 0 (strict) or diff <= 0
            if diff.const > 0 or (op in ("<", ">") and diff.const >= 0):
                return None
            continue
        out.append((diff.coeffs, -diff.const))
    return out


def _levels(pred: Interval | Chain) -> list:
    """The implicit functions (<= 0) of the comparisons with a nonlinear term."""
    if isinstance(pred, Interval):
        return []
    pairs = zip(pred.terms, pred.ops, pred.terms[1:], strict=False)
    return [difference(left, right) if op in ("<", "<=") else difference(right, left)
            for left, op, right in pairs if is_expr(left) or is_expr(right)]


def _set_of(b: Builder, constraints: list[Constraint] | None, span, levels=()) -> Value:
    if constraints is None:
        return b.emit("empty", span=span)
    bounds: dict[str, list[float]] = {}
    for coeffs, bound in constraints:
        if len(coeffs) == 1 and abs(coeffs[0][1]) == 1 and coeffs[0][0] != "t":
            name, c = coeffs[0]
            pair = bounds.setdefault(name, [None, None])
            k, limit = (0, max) if c < 0 else (1, min)
            pair[k] = c * bound if pair[k] is None else limit(pair[k], c * bound)
    box = {n: lh for n, lh in bounds.items() if None not in lh}
    parts = [b.emit("halfspace", (), (("coeffs", coeffs), ("bound", as_number(bound))), span)
             for coeffs, bound in constraints if not _in_box(coeffs, box)]
    if box:
        if any(lo > hi for lo, hi in box.values()):
            return b.emit("empty", span=span)
        bounds_attr = tuple((n, as_number(lo), as_number(hi)) for n, (lo, hi) in box.items())
        parts.insert(0, b.emit("box", (), (("bounds", bounds_attr),), span))
    parts += [b.emit("level", (), (("expr", e),), span) for e in levels]
    if not parts:
        return b.emit("universe", span=span)
    return b.emit_nary("intersect", parts, span)


def _in_box(coeffs, box: dict) -> bool:
    return len(coeffs) == 1 and coeffs[0][0] in box and abs(coeffs[0][1]) == 1


def _complement(b: Builder, value: Value, span) -> Value | None:
    """The exact complement of a lowered predicate, or None when it is not one."""
    instr = b.defn(value)
    if instr.op in ("universe", "empty"):
        return b.emit("empty" if instr.op == "universe" else "universe", span=span)
    pieces = [b.defn(v) for v in instr.operands] if instr.op == "intersect" else [instr]
    if not all(p.op in ("box", "halfspace", "level") for p in pieces):
        return None
    constraints = [c for p in pieces for c in _as_constraints(p)]
    _reject_empty_interior(constraints, span)
    outer: list[Value] = []
    for p in pieces:
        if p.op == "level":
            outer.append(b.emit("level", (), (("expr", negated(p.attr("expr"))),), span))
        for coeffs, bound in _as_constraints(p):
            flipped = tuple((v, -c) for v, c in coeffs)
            outer.append(b.emit("halfspace", (), (("coeffs", flipped), ("bound", -bound)), span))
    return b.emit_nary("union", outer, span) if outer else b.emit("empty", span=span)


def _reject_empty_interior(constraints: list[Constraint], span) -> None:
    """Sets are closed, so a complement is the closure of the set-complement: exact up to
    boundaries. A set without interior (`x in [0, 0]`, `a <= e` with `e <= a`) would
    complement to the whole box, losing the set itself: refuse it instead."""
    seen = {(tuple(sorted(coeffs)), bound) for coeffs, bound in constraints}
    for coeffs, bound in seen:
        opposite = (tuple(sorted((v, -c) for v, c in coeffs)), -bound)
        if opposite in seen:
            raise CompileError(
                "cannot negate a predicate without interior: its closed complement would be"
                " the whole state box", span,
                hint="negate a set with interior, e.g. widen `x in [0, 0]` to `x in [-0.1, 0.1]`")


def _as_constraints(instr: Instr) -> list[Constraint]:
    if instr.op == "level":
        return []
    if instr.op == "halfspace":
        return [(instr.attr("coeffs"), instr.attr("bound"))]
    out: list[Constraint] = []
    for name, lo, hi in instr.attr("bounds"):
        out += [(((name, -1.0),), -lo), (((name, 1.0),), hi)]
    return out
