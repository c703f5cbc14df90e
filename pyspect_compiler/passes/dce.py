"""DCE: drop the instructions that no spec's root depends on (then renumber)."""

from __future__ import annotations

from ..ir.core import Program, SpecBlock
from .base import rebuild, register


@register("dce")
def dce(program: Program) -> Program:
    defs, live = program.defs, set()
    stack = [b.root for b in program.blocks]
    while stack:
        v = stack.pop()
        if v in live:
            continue
        live.add(v)
        stack.extend(defs[v].operands)
    kept = tuple(SpecBlock(b.name, b.logic, b.backend,
                           tuple(i for i in b.instrs if i.result in live), b.root, b.span)
                 for b in program.blocks)
    return rebuild(Program(kept))
