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

from ..diagnostics import UNKNOWN_SPAN, Span
from ..ir.builder import Builder
from ..ir.core import Instr, Program, Value, make_instr

Rewrite = Callable[[Builder, Instr, tuple[Any, ...]], Any]
Pass = Callable[[Program], Program]

REGISTRY: dict[str, Pass] = {}
FUSED: dict[tuple[str, str], Pass] = {}  # two passes a pipeline may run as one walk


def register(name: str) -> Callable[[Pass], Pass]:
    def add(fn: Pass) -> Pass:
        REGISTRY[name] = fn
        fn.pass_name = name  # type: ignore[attr-defined]
        return fn
    return add


def fused(first: str, second: str) -> Callable[[Pass], Pass]:
    """Register `fn` as equal to running the pass `first`, then `second`."""
    def add(fn: Pass) -> Pass:
        FUSED[first, second] = fn
        return fn
    return add


def copy(b: Builder, instr: Instr, operands: tuple[Value, ...]) -> Value:
    return b.emit(instr.op, operands, instr.attrs, instr.span)


def rebuild(program: Program, rewrite: Rewrite = copy, hashcons: bool = False,
            blocks: Callable[[str], bool] | None = None,
            then: Rewrite | None = None) -> Program:
    """Apply `rewrite` to every instruction (of the blocks selected by `blocks`; others copy).

    With `then`, what `rewrite` emits goes straight through the rewrite `then` of a
    second pass (see `Through`): one walk gives what rebuilding the result with `then`
    gives."""
    b = Builder(ctx=None, hashcons=hashcons)
    target = b if then is None else Through(b, then)
    env: dict[str, Any] = {}  # old value's name -> what stands for it now
    for block in program.blocks:
        b.begin_block(block.name, block.logic, block.backend, block.span)
        fn = rewrite if blocks is None or blocks(block.logic) else copy
        for instr in block.instrs:
            new = fn(target, instr, tuple([env[v.name] for v in instr.operands]))
            name = instr.result.name
            env[name] = new
            if not name[0].isdigit() and isinstance(new, Value):  # hint_of, inlined: hot
                b.suggest_name(new, name.partition(".")[0])
        b.end_block(env[block.root.name])
    return b.program()


class Through:
    """The builder a first rewrite sees when two passes are fused: each instruction it
    emits is handed, as it is made, to the second pass's rewrite, which emits into the
    real builder.

    This equals running the passes one after the other when the first rewrite only
    emits (it reads no definitions and passes no name hints) and returns the value of
    its last emit: the second pass then meets the same instructions in the same order,
    each value with the hint it would have carried (a prop's name, from the first
    pass's rebuild)."""

    __slots__ = ("b", "then")

    def __init__(self, b: Builder, then: Rewrite) -> None:
        self.b, self.then = b, then

    def emit(self, op: str, operands: tuple[Value, ...] = (), attrs: tuple = (),
             span: Span = UNKNOWN_SPAN) -> Value:
        if type(operands) is not tuple:
            operands = tuple(operands)
        if type(attrs) is not tuple:
            attrs = tuple(attrs)
        return self.then(self.b, make_instr(None, op, operands, attrs, span), operands)


def hint_of(value: Value) -> str | None:
    """A value's carried name: `p` for `%p` and `%p.2`; None for numbered values."""
    name = value.name
    if name[:1].isdigit():  # most values: numbered, no hint
        return None
    return name.partition(".")[0]
