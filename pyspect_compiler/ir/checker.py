"""The approximation type checker (docs/semantics.md, "Type rules").

`check` re-types a lowered program under a backend's typing context (its
inherent direction per op, whether the system has a disturbance, whether
temporal ops are computed as tubes) and decides per spec: the root must be
exact or under (the set certifies the spec) unless `allow_over`; invalid is
always rejected. A rejection is a CompileError at the instruction where the
bad direction arose, with the spec text's caret, and notes listing the chain
of types from the spec's root down to that instruction.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import CompileError
from ..utils import gc_paused
from .approx import Approx
from .core import Instr, Program, SpecBlock, Value, make_instr, make_value
from .printer import format_instr
from .typing import TypingContext, Unsupported, infer


@dataclass(frozen=True)
class Verdict:
    spec: str
    root: Value
    accepted: bool
    error: CompileError | None = None  # why it was rejected
    warning: str = ""  # accepted over a certificate's requirements (allow_over)

    @property
    def reasons(self) -> tuple[str, ...]:
        if self.error is None:
            return (self.warning,) if self.warning else ()
        return (self.error.message, *self.error.notes)


def retype(program: Program, ctx: TypingContext) -> tuple[Program, dict[Value, str]]:
    """The same program with every type inferred under `ctx`, and each direction's reason."""
    env: dict[str, Value] = {}  # keyed by names: a str hashes in C, a Value in Python
    defs: dict[str, Instr] = {}
    reasons: dict[Value, str] = {}
    blocks = []

    def defn(value: Value) -> Instr:
        return defs[value.name]

    for block in program.blocks:
        out = []
        for i in block.instrs:
            operands = tuple([env[v.name] for v in i.operands])
            ty, why = infer(ctx, i.op, dict(i.attrs) if i.attrs else {}, operands, defn)
            name = i.result.name
            value = env[name] = make_value(name, ty)
            instr = defs[name] = make_instr(value, i.op, operands, i.attrs, i.span)
            reasons[value] = why
            out.append(instr)
        blocks.append(SpecBlock(block.name, block.logic, block.backend, tuple(out),
                                env[block.root.name], block.span))
    return Program(tuple(blocks)), reasons


def check(program: Program, ctx: TypingContext,
          allow_over: bool = False) -> tuple[Program, dict[str, Verdict]]:
    with gc_paused():
        typed, reasons = retype(program, ctx)
        verdicts = {b.name: _verdict(typed, b, reasons, ctx, allow_over) for b in typed.blocks}
    return typed, verdicts


def _verdict(program: Program, block: SpecBlock, reasons: dict[Value, str],
             ctx: TypingContext, allow_over: bool) -> Verdict:
    root = block.root
    approx = root.type.approx
    if approx.certifies:
        return Verdict(block.name, root, True)
    if approx is Approx.OVER and allow_over:
        return Verdict(block.name, root, True, warning=(
            f"spec `{block.name}` is accepted as an over-approximation on {ctx.backend}"
            " (--allow-over): its set does not certify the spec"))
    return Verdict(block.name, root, False, _rejection(program, block, reasons, ctx))


def _rejection(program: Program, block: SpecBlock, reasons: dict[Value, str],
               ctx: TypingContext) -> CompileError:
    chain = _chain(program, block.root)
    origin = chain[-1]
    defs = program.defs
    notes = [f"because {reasons[origin.result]}"]
    notes += [f"input {format_instr(defs[v])}" for v in dict.fromkeys(origin.operands)]
    # the chain of types from the origin up to the root, as they arose
    notes += [f"then {format_instr(i)}: {reasons[i.result]}" for i in reversed(chain[:-1])]
    if block.root.type.approx is Approx.OVER:
        notes.append(f"the root {block.root} must be exact or under to certify the spec")
        hint = "pass --allow-over to accept an over-approximation that does not certify the spec"
    else:
        hint = ("rewrite the spec (see docs/semantics.md, \"Type rules\")"
                " or choose another backend")
    message = (f"spec `{block.name}` is rejected for {ctx.backend}:"
               f" {format_instr(origin)} is not a certificate")
    span = origin.span if origin.span.line else block.span
    if isinstance(ctx.directions.get(origin.op), Unsupported) and origin.span.line:
        # the backend cannot build this set at all: blame the text that asks for it (a
        # predicate in a prop), wherever the spec that uses it is
        if block.span.line and not _within(span, block.span):
            notes.append(f"used by spec `{block.name}` at {block.span.location()}")
    elif block.span.line and not _within(span, block.span):
        # CSE shared the construction with an earlier spec: point at this spec's own text
        notes.append(f"the same construction is written at {span.location()} (computed once)")
        span = block.span
    return CompileError(message, span, hint=hint, notes=tuple(notes))


def _within(inner, outer) -> bool:
    return ((outer.line, outer.col) <= (inner.line, inner.col)
            and (inner.end_line, inner.end_col) <= (outer.end_line, outer.end_col))


def _chain(program: Program, root: Value) -> list[Instr]:
    """Root first, then down through the operands whose direction is not a certificate's.

    Stops at the instruction whose operands (their own directions) are all
    fine: that is where the bad direction arose. Invalid operands are
    followed before over ones.
    """
    defs = program.defs
    chain = [defs[root]]
    while True:
        bad = [v for v in chain[-1].operands if not v.type.approx.certifies]
        if not bad:
            return chain
        bad.sort(key=lambda v: v.type.approx is not Approx.INVALID)
        chain.append(defs[bad[0]])
