"""Logic-fragment lowering: the TLT primitives Q_L of each logic (DESIGN.md §4).

    ltl_ct (continuous time): a U b -> reach(b, a), G a -> rci(a)
    ltl    (discrete time):   X a -> pre(a), weak X a -> pre(a, strong=false),
                              a U b -> until_d(b, a), G a -> always_d(a)
    both:                     & -> intersect, | -> union, ! -> complement

Each pass lowers the specs of its own logic and leaves other specs alone.
An op the fragment has no primitive for (X in ltl_ct) stays at logic level;
the type checker then rejects the spec, naming it.
"""

from __future__ import annotations

from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value
from .base import Rewrite, copy, fused, rebuild, register

CONNECTIVES = {"tl.and": "intersect", "tl.or": "union", "tl.not": "complement"}
UNTIL = {"ltl_ct": "reach", "ltl": "until_d"}
ALWAYS = {"ltl_ct": "rci", "ltl": "always_d"}


def _lowering(logic: str):
    def rewrite(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
        op, span = instr.op, instr.span
        if op in CONNECTIVES:
            return b.emit(CONNECTIVES[op], operands, (), span)
        if op == "tl.until":
            constraint, target = operands
            return b.emit(UNTIL[logic], (target, constraint), (), span)
        if op == "tl.eventually":
            return b.emit(UNTIL[logic], (operands[0], b.emit("true", span=span)), (), span)
        if op == "tl.always":
            return b.emit(ALWAYS[logic], operands, (), span)
        if op == "tl.next" and logic == "ltl":
            return b.emit("pre", operands, instr.attrs, span)
        return copy(b, instr, operands)
    return rewrite


def _lower(program: Program, logic: str, then: Rewrite | None = None) -> Program:
    if program.canonical and all(b.logic != logic for b in program.blocks):
        # no spec of this logic: rebuilding would copy it as it is
        return program if then is None else rebuild(program, then)
    return rebuild(program, _lowering(logic), blocks=lambda block_logic: block_logic == logic,
                   then=then)


@register("lower-ltl-ct")
def lower_ltl_ct(program: Program) -> Program:
    return _lower(program, "ltl_ct")


@register("lower-ltl")
def lower_ltl(program: Program) -> Program:
    return _lower(program, "ltl")


# Run as one walk when a pipeline lowers predicates right after the logic (the default
# pipelines do): the logic rewrites only emit, each returning its last emit (base.Through).
@fused("lower-ltl-ct", "lower-predicates")
def lower_ltl_ct_predicates(program: Program) -> Program:
    from .lower_predicates import lower_predicate  # here: keeps the registry's pass order
    return _lower(program, "ltl_ct", then=lower_predicate)


@fused("lower-ltl", "lower-predicates")
def lower_ltl_predicates(program: Program) -> Program:
    from .lower_predicates import lower_predicate
    return _lower(program, "ltl", then=lower_predicate)


@register("lower-logic")
def lower_logic(program: Program) -> Program:
    """Each spec by its own logic (what the default pipeline runs)."""
    return lower_ltl(lower_ltl_ct(program))
