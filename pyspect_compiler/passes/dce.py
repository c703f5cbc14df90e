"""DCE: drop the instructions that no spec's root depends on (then renumber)."""

from __future__ import annotations

from ..ir.core import Program, SpecBlock
from .base import rebuild, register


@register("dce")
def dce(program: Program) -> Program:
    operands = {i.result.name: i.operands for i in program.instrs()}  # names hash in C
    live: set[str] = set()
    stack = [b.root.name for b in program.blocks]
    while stack:
        v = stack.pop()
        if v in live:
            continue
        live.add(v)
        stack.extend(o.name for o in operands[v])
    if program.canonical and len(live) == len(operands):
        return program  # nothing dead: rebuilding would copy it as it is
    kept = tuple(SpecBlock(b.name, b.logic, b.backend,
                           tuple(i for i in b.instrs if i.result.name in live), b.root, b.span)
                 for b in program.blocks)
    return rebuild(Program(kept))
