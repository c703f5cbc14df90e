"""Logic-fragment lowering: the TLT primitives Q_L of each logic (docs/semantics.md).

    ltl_ct (continuous time): a U b -> reach(b, a), G a -> rci(a)
    ltl    (discrete time):   X a -> pre(a), weak X a -> pre(a, strong=false),
                              a U b -> until_d(b, a), G a -> always_d(a)
    both:                     & -> intersect, | -> union, ! -> complement,
                              F[a,b] G[a,b] U[a,b] R[a,b] -> pre_for, until_for,
                              always_for (the op's `expands`, ir/windows.py)

The table comes from the op table: each set op says which logic op it lowers
(`lowers`) and in which time domain it lives (`domain`). Each pass lowers the
specs of its own logic and leaves other specs alone.
An op the fragment has no primitive for (X in ltl_ct) stays at logic level;
the type checker then rejects the spec, naming it.
"""

from __future__ import annotations

from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value
from ..ir.ops import LOGICS, OPS
from .base import Rewrite, copy, fused, rebuild, register


def primitives(logic: str) -> dict[str, tuple[str, tuple[int, ...] | None]]:
    """logic op -> (set op, operand order) for the set ops of the logic's time domain
    (the op table's `lowers` and `domain`)."""
    domain = LOGICS[logic]
    table = {}
    for name, opdef in OPS.items():
        if opdef.lowers is None or opdef.domain not in ("both", domain):
            continue
        logic_op, order = opdef.lowers
        names = OPS[logic_op].operands
        table[logic_op] = (name, None if order is None else tuple(names.index(o) for o in order))
    return table


def _lowering(logic: str):
    table = primitives(logic)

    def rewrite(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
        op, span = instr.op, instr.span
        if op == "tl.eventually":  # F a = true U a
            op, operands = "tl.until", (b.emit("true", span=span), operands[0])
        found = table.get(op)
        if found is None:
            expand = OPS[op].expands  # a bounded operator: a composition (ir/windows.py)
            if expand is not None:
                return expand(b.emit, operands, instr.attrs, span)
            return copy(b, instr, operands)
        set_op, order = found
        if order is not None:
            operands = tuple(operands[k] for k in order)
        return b.emit(set_op, operands, instr.attrs, span)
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
