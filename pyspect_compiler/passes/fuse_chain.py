"""fuse-always-until: G (C U T) with static T and C as one op, `always_until_d(T, C)`.

    %u = until_d %T, %C      ->    %g = always_until_d %T, %C
    %g = always_d %u

An exact identity (docs/semantics.md, "Type rules"): with S_N = T and
S_k = (C ∪ T) ∩ Pre(S_{k+1}), a trace with C or T at every step and T at N
satisfies C U T from every step (take the first later T), and G (C U T) needs
C or T at each step and, at N, Sat_N(C U T) = T. So G F p is the plain Pre
chain of G with p only at the end, where the unfused form intersects every
until set (which embeds the whole rest of its chain) with Pre of the next:
O(N) instead of O(N^2). It holds for tubes; hz runs this pass only then
(hz/capabilities.py), and the DCE after it drops an until no one else reads.
"""

from __future__ import annotations

from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value
from .base import copy, rebuild, register


@register("fuse-always-until")
def fuse_always_until(program: Program) -> Program:
    def rewrite(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
        if instr.op == "always_d":
            inner = b.defn(operands[0])
            if inner.op == "until_d" and not any(v.type.temporal for v in inner.operands):
                return b.emit("always_until_d", inner.operands, (), instr.span)
        return copy(b, instr, operands)

    if not any(i.op == "always_d" for i in program.instrs()):
        return program
    return rebuild(program, rewrite)
