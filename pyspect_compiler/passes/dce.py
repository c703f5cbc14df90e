"""DCE: drop the instructions that no spec's root depends on (then renumber)."""

from __future__ import annotations

from ..ir.builder import final_names
from ..ir.core import Program, SpecBlock, Value, make_instr, make_value
from .base import hint_of, rebuild, register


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
    if program.canonical:
        return renumbered(kept)
    return rebuild(Program(kept))  # re-typed structurally, as every pass's output is


def renumbered(blocks: tuple[SpecBlock, ...]) -> Program:
    """What rebuilding canonical blocks with `copy` gives (the same instructions and types,
    names assigned afresh from their hints), without going through the builder."""
    instrs = [i for b in blocks for i in b.instrs]
    hints = {i.result.name: h for i in instrs if (h := hint_of(i.result)) is not None}
    names = final_names(instrs, hints)
    renamed: dict[str, Value] = {}
    out = []
    for b in blocks:
        body = []
        for i in b.instrs:
            result = renamed[i.result.name] = make_value(names[i.result.name], i.result.type)
            body.append(make_instr(result, i.op, tuple([renamed[v.name] for v in i.operands]),
                                   i.attrs, i.span))
        out.append(SpecBlock(b.name, b.logic, b.backend, tuple(body), renamed[b.root.name],
                             b.span))
    return Program(tuple(out), canonical=True)
