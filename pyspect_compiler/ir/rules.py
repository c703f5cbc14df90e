"""Transfer rules of the approximation type checker, one per kind of op.

A transfer rule returns the direction the op's *construction* gives, from its
operands' directions as it reads them, and the reason (its docstring says it
in one line, for the generated table in docs/semantics.md); the checker then joins
it with the backend's inherent direction for the op (docs/semantics.md, "Type
rules"). The op table (ir/ops.py) names each op's rule.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

from .approx import Approx, flip, join

E, U, O, X = Approx.EXACT, Approx.UNDER, Approx.OVER, Approx.INVALID


class Operand(NamedTuple):
    """What a transfer rule knows about one operand."""

    name: str  # "%p", for reasons
    approx: Approx  # as this op reads it (the tube direction for a dynamic op)
    temporal: bool
    final_forcing: bool


@dataclass(frozen=True)
class RuleContext:
    disturbance: bool = False


Rule = Callable[[tuple[Operand, ...], dict, RuleContext], tuple[Approx, str]]


# ------------------------------------------------------------ transfer rules


def leaf(ops, attrs, ctx):
    """exact"""
    return E, "a predicate set is exact"


def logic(ops, attrs, ctx):
    """join of the operands (logic level: the formula's own meaning)"""
    return join(*[o.approx for o in ops]), "logic level: the formula's own meaning"


def logic_not(ops, attrs, ctx):
    """the operand's direction, flipped (logic level)"""
    return flip(ops[0].approx), "logic level: negation flips under/over"


def complement(ops, attrs, ctx):
    """static operand: its direction flipped; temporal operand: invalid (NNF removes it)"""
    (a,) = ops
    if a.temporal:
        return X, (f"complement of the temporal set {a.name} is not computable"
                   " (negation must be pushed to predicates: run nnf)")
    return flip(a.approx), "complement of a static set: exact, flips under/over"


def intersect(ops, attrs, ctx):
    """join of the operands if at most one is temporal; over if two are (∃u(A∧B) ⊆ ∃uA ∩ ∃uB)"""
    temporal = [o.name for o in ops if o.temporal]
    if len(temporal) >= 2:
        return join(*[o.approx for o in ops], O), (
            f"intersection of the temporal sets {', '.join(temporal)} is over"
            " (∃u(A∧B) ⊆ ∃uA ∩ ∃uB)")
    return join(*[o.approx for o in ops]), "intersection with at most one temporal input: join"


def union(ops, attrs, ctx):
    """join of the operands; under when two are temporal and the system has a disturbance"""
    temporal = [o.name for o in ops if o.temporal]
    if len(temporal) >= 2 and ctx.disturbance:
        return join(*[o.approx for o in ops], U), (
            f"union of the temporal sets {', '.join(temporal)} under a disturbance is under"
            " (a strategy may hedge between branches)")
    return join(*[o.approx for o in ops]), "union: join of inputs"


def reach(ops, attrs, ctx):
    """join of target and constraint; over when the constraint is temporal; under when the
    target is temporal and the system has a disturbance"""
    target, constraint = ops
    approx = join(target.approx, constraint.approx)
    reasons = []
    # both effects can hold at once (then over joined with under: invalid)
    if constraint.temporal:
        approx = join(approx, O)
        reasons.append(f"the constraint {constraint.name} is temporal: the trace may"
                       " leave its promise unkept, so the set is over")
    if target.temporal and ctx.disturbance:
        approx = join(approx, U)
        reasons.append(f"the target {target.name} is temporal under a disturbance:"
                       " the controller cannot hedge between its branches (under)")
    if not reasons:
        return approx, f"static constraint: join of target and constraint ({approx})"
    return approx, "; ".join(reasons)


def invariant(ops, attrs, ctx):
    """the constraint's direction when it is static or final-forcing; over otherwise"""
    (c,) = ops
    if c.temporal and not c.final_forcing:
        return join(c.approx, O), (f"the constraint {c.name} is temporal and not final-forcing:"
                                   " the trace can keep postponing it, so the set is over")
    why = "final-forcing" if c.temporal else "static"
    return c.approx, f"the constraint {c.name} is {why}: the set has its direction ({c.approx})"


def delayed(ops, attrs, ctx):
    """as reach, with the escape joined in (and, temporal under a disturbance, under): a
    reach whose targets are the escape before the delay's end and the target at it"""
    target, constraint, escape = ops
    approx, why = reach((target, constraint), attrs, ctx)
    if escape.temporal and ctx.disturbance:
        return join(approx, U), f"{why}; the escape {escape.name} is temporal under a disturbance"
    return join(approx, escape.approx), why


def pre(ops, attrs, ctx):
    """the target's direction"""
    return ops[0].approx, f"predecessor: the target's direction ({ops[0].approx})"


def fresh_pre(attrs: dict) -> Approx:
    """over for a strong next (it cannot be false at the last step), under for a weak one"""
    # A strong next over a fresh horizon cannot be false at the tube's last step: over.
    return O if attrs.get("strong", True) else U


def more_time(attrs: dict) -> Approx:
    """over (a fresh horizon gives F and U more time)"""
    return O  # a fresh horizon gives F and U more time than the tube leaves them


def longer_g(attrs: dict) -> Approx:
    """under (a fresh horizon makes G longer, hence stronger)"""
    return U  # a fresh horizon makes G longer, hence stronger


def chain(ops, attrs, ctx):
    """join of target and constraint, which must be static (G (C U T) as one Pre chain: an
    exact identity)"""
    temporal = [o.name for o in ops if o.temporal]
    if temporal:
        return X, (f"always_until_d needs static operands; {', '.join(temporal)} is temporal"
                   " (write always_d of until_d instead)")
    return join(*[o.approx for o in ops]), ("G (C U T) with static T and C, as one Pre chain:"
                                            " an exact identity, the join of T and C")
