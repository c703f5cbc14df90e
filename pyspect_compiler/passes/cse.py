"""CSE: a subformula used twice is computed once, also across the specs of a file.

Two instructions with the same op, attributes and operands (operands of an
n-ary op in any order) become one value: the first, in the block that first
needs it. Later specs then read it (see ir/printer.py for the textual form).
"""

from __future__ import annotations

from ..ir.core import Program
from ..ir.ops import OPS
from .base import rebuild, register


@register("cse")
def cse(program: Program) -> Program:
    if program.canonical and not _has_duplicates(program):
        return program  # hash-consing would merge nothing: rebuilding would copy it
    return rebuild(program, hashcons=True)


def _has_duplicates(program: Program) -> bool:
    """Whether two instructions have the builder's hash-consing key (the first merge;
    without one no operand is renamed, so no later instruction can merge either)."""
    keys = set()
    for i in program.instrs():
        names = tuple(v.name for v in i.operands)
        key = (i.op, tuple(sorted(names)) if OPS[i.op].nary else names, i.attrs)
        if key in keys:
            return True
        keys.add(key)
    return False
