"""Desugaring into U, G, X, &, | and negated predicates (docs/semantics.md, "Semantics").

    F a      = true U a
    a -> b   = nnf(!a) | b
    a <-> b  = (a & b) | (nnf(!a) & nnf(!b))
    a W b    = (a U b) | G a
    a R b    = b W (a & b) = (b U (a & b)) | G b

Negations are built in NNF (the Negator of the nnf pass), and whatever they
produce is desugared too, so the result keeps negation on predicates only.
"""

from __future__ import annotations

from ..diagnostics import UNKNOWN_SPAN, Span
from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value
from .base import rebuild, register
from .nnf import Negator

SUGAR = ("tl.eventually", "tl.implies", "tl.iff", "tl.weak_until", "tl.release")


class Desugarer:
    def __init__(self, b: Builder) -> None:
        self.b = b
        self.negator = Negator(b, self.emit)

    def emit(self, op: str, operands: tuple[Value, ...], attrs: tuple = (),
             span: Span = UNKNOWN_SPAN) -> Value:
        b, e = self.b, self.emit
        if op not in SUGAR:  # most instructions: copied as they are
            return b.emit(op, operands, attrs, span)
        if op == "tl.eventually":
            return b.emit("tl.until", (b.emit("true", (), (), span), operands[0]), (), span)
        if op == "tl.implies":
            a, c = operands
            return b.emit("tl.or", (self.negator.negate(a), c), (), span)
        if op == "tl.iff":
            a, c = operands
            both = b.emit("tl.and", (a, c), (), span)
            neither = b.emit("tl.and", (self.negator.negate(a), self.negator.negate(c)), (), span)
            return b.emit("tl.or", (both, neither), (), span)
        if op == "tl.weak_until":
            a, c = operands
            return b.emit("tl.or", (b.emit("tl.until", (a, c), (), span),
                                    b.emit("tl.always", (a,), (), span)), (), span)
        if op == "tl.release":
            a, c = operands
            return e("tl.weak_until", (c, b.emit("tl.and", (a, c), (), span)), (), span)
        return b.emit(op, operands, attrs, span)


@register("desugar")
def desugar(program: Program) -> Program:
    state: dict[int, Desugarer] = {}  # the one Desugarer of the pass's builder

    def rewrite(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
        d = state.get(id(b))
        if d is None:
            d = state[id(b)] = Desugarer(b)
        return d.emit(instr.op, operands, instr.attrs, instr.span)

    out = rebuild(program, rewrite)
    for d in state.values():
        # Desugarer -> Negator -> bound Desugarer.emit is a cycle: break it, so the pass's
        # builder is freed as soon as the next pass is done with its output (not by the GC)
        d.negator = None
    return out
