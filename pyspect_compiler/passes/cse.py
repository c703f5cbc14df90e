"""CSE: a subformula used twice is computed once, also across the specs of a file.

Two instructions with the same op, attributes and operands (operands of an
n-ary op in any order) become one value: the first, in the block that first
needs it. Later specs then read it (see ir/printer.py for the textual form).
"""

from __future__ import annotations

from ..ir.core import Program
from .base import rebuild, register


@register("cse")
def cse(program: Program) -> Program:
    return rebuild(program, hashcons=True)
