"""NNF: negation only on predicates (DESIGN.md §4).

Uses the dualities ¬F a = G ¬a, ¬G a = F ¬a, ¬(a U b) = ¬a R ¬b,
¬(a R b) = ¬a U ¬b, ¬(a W b) = ¬b U (¬a & ¬b), ¬(a -> b) = a & ¬b,
¬(a <-> b) = (a & ¬b) | (¬a & b), ¬X a = weak next of ¬a (and back),
¬true = false. The negation of each value is built once (memo), iteratively.
"""

from __future__ import annotations

from collections.abc import Callable

from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value
from .base import copy, rebuild, register

Emit = Callable[..., Value]  # emit(op, operands, attrs=(), span=...) -> Value

DUAL = {"tl.and": "tl.or", "tl.or": "tl.and", "tl.eventually": "tl.always",
        "tl.always": "tl.eventually", "tl.until": "tl.release", "tl.release": "tl.until",
        "true": "false", "false": "true"}


class Negator:
    """Builds NNF negations of values in a builder; `emit` may desugar on the fly."""

    def __init__(self, b: Builder, emit: Emit | None = None) -> None:
        self.b = b
        self.emit = emit or b.emit
        self.memo: dict[Value, Value] = {}

    def negate(self, value: Value) -> Value:
        stack = [(value, False)]
        while stack:
            v, ready = stack.pop()
            if v in self.memo:
                continue
            instr = self.b.defn(v)
            kids = [k for k in _negated_operands(instr) if k not in self.memo]
            if not ready and kids:
                stack.append((v, True))
                stack.extend((k, False) for k in reversed(kids))
                continue
            self.memo[v] = self._negation(instr)
        return self.memo[value]

    def _negation(self, i: Instr) -> Value:
        n, e, ops, span = self.memo, self.emit, i.operands, i.span
        if i.op == "tl.not":
            return ops[0]
        if i.op in ("tl.and", "tl.or", "tl.eventually", "tl.always", "tl.until", "tl.release"):
            return e(DUAL[i.op], tuple(n[v] for v in ops), (), span)
        if i.op in ("true", "false"):
            return e(DUAL[i.op], (), (), span)
        if i.op == "tl.next":
            return e("tl.next", (n[ops[0]],), (("strong", not i.attr("strong")),), span)
        if i.op == "tl.weak_until":
            a, b = ops
            return e("tl.until", (n[b], e("tl.and", (n[a], n[b]), (), span)), (), span)
        if i.op == "tl.implies":
            return e("tl.and", (ops[0], n[ops[1]]), (), span)
        if i.op == "tl.iff":
            a, b = ops
            left = e("tl.and", (a, n[b]), (), span)
            return e("tl.or", (left, e("tl.and", (n[a], b), (), span)), (), span)
        return e("tl.not", (i.result,), (), span)  # a predicate (or a set): negation stays


def _negated_operands(instr: Instr) -> tuple[Value, ...]:
    if instr.op in ("tl.not", "true", "false", "prop") or not instr.op.startswith("tl."):
        return ()
    if instr.op == "tl.implies":
        return (instr.operands[1],)
    return instr.operands


@register("nnf")
def nnf(program: Program) -> Program:
    if program.canonical and not any(i.op == "tl.not" for i in program.instrs()):
        return program  # nothing to negate: rebuilding would copy it as it is
    state: dict[int, Negator] = {}

    def rewrite(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
        if instr.op != "tl.not":
            return copy(b, instr, operands)
        negator = state.get(id(b))
        if negator is None:
            negator = state[id(b)] = Negator(b)
        return negator.negate(operands[0])

    return rebuild(program, rewrite)
