"""What every pass shares: the rebuild driver and the registry.

A pass is a function Program -> Program registered under a name. Most passes
are a `Rewrite`: called once per instruction in program order with the
instruction and its operands already rewritten, it emits the replacement
into the builder and returns the value that now stands for the old result.
Blocks (specs) keep their order; what a rewrite emits lands in the block of
the instruction it replaces; a value's name hint (a prop's name) carries over.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value

Rewrite = Callable[[Builder, Instr, tuple[Any, ...]], Any]
Pass = Callable[[Program], Program]

REGISTRY: dict[str, Pass] = {}


def register(name: str) -> Callable[[Pass], Pass]:
    def add(fn: Pass) -> Pass:
        REGISTRY[name] = fn
        fn.pass_name = name  # type: ignore[attr-defined]
        return fn
    return add


def copy(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
    return b.emit(instr.op, operands, instr.attrs, instr.span)


def rebuild(program: Program, rewrite: Rewrite = copy, hashcons: bool = False,
            blocks: Callable[[str], bool] | None = None) -> Program:
    """Apply `rewrite` to every instruction (of the blocks selected by `blocks`; others copy)."""
    b = Builder(ctx=None, hashcons=hashcons)
    env: dict[str, Any] = {}  # old value's name -> what stands for it now
    for block in program.blocks:
        b.begin_block(block.name, block.logic, block.backend, block.span)
        fn = rewrite if blocks is None or blocks(block.logic) else copy
        for instr in block.instrs:
            new = fn(b, instr, tuple([env[v.name] for v in instr.operands]))
            name = instr.result.name
            env[name] = new
            if not name[0].isdigit() and isinstance(new, Value):  # hint_of, inlined: hot
                b.suggest_name(new, name.partition(".")[0])
        b.end_block(env[block.root.name])
    return b.program()


def hint_of(value: Value) -> str | None:
    """A value's carried name: `p` for `%p` and `%p.2`; None for numbered values."""
    name = value.name
    if name[:1].isdigit():  # most values: numbered, no hint
        return None
    return name.partition(".")[0]
