"""Structural checks on a program: what every pass must preserve.

- every operand and root is defined before its use, every value bound once;
- every op is in the op table, with its arity and attribute schema;
- kinds and time dependence are consistent (temporal iff the op is temporal
  or an operand is; varying iff an operand is or the op's attributes mention t);
- spec names are unique and each block's logic is known.

Approximation directions are the type checker's business, not the verifier's.
A violation is a CompileError naming the instruction (this is a compiler bug
when it follows a pass, a user error when it follows hand-written IR).
"""

from __future__ import annotations

from ..diagnostics import CompileError
from .attrs import KINDS
from .core import Instr, Program
from .ops import LOGICS, OPS
from .printer import format_instr
from .types import STATIC, TEMPORAL
from .typing import attrs_mention_time


def verify(program: Program, after: str = "") -> None:
    defined: set = set()
    names: set[str] = set()
    specs: set[str] = set()
    where = f" after {after}" if after else ""
    for block in program.blocks:
        if block.name in specs:
            _fail(f"spec @{block.name} is defined twice{where}")
        specs.add(block.name)
        if block.logic not in LOGICS:
            _fail(f"spec @{block.name} has unknown logic {block.logic!r}{where}")
        for instr in block.instrs:
            _check_instr(instr, defined, where)
            if instr.result.name in names:
                _fail(f"{instr.result} is bound twice{where}", instr)
            names.add(instr.result.name)
            defined.add(instr.result)
        if block.root not in defined:
            _fail(f"spec @{block.name} returns {block.root}, which is not defined{where}")


def _check_instr(instr: Instr, defined: set, where: str) -> None:
    opdef = OPS.get(instr.op)
    if opdef is None:
        _fail(f"unknown op {instr.op!r}{where}", instr)
    for v in instr.operands:
        if v not in defined:
            _fail(f"{v} is used before it is defined (or with another type){where}", instr)
    if not opdef.arity_ok(len(instr.operands)):
        want = "at least 2" if opdef.nary else str(len(opdef.operands))
        _fail(f"{instr.op} takes {want} operands, got {len(instr.operands)}{where}", instr)
    keys = tuple(k for k, _ in instr.attrs)
    if keys != tuple(k for k, _ in opdef.attrs):
        _fail(f"{instr.op} has attributes {keys}, its schema is {opdef.attrs}{where}", instr)
    for (key, kind), (_, value) in zip(opdef.attrs, instr.attrs, strict=True):
        if not KINDS[kind].check(value):
            _fail(f"{instr.op} attribute {key} is not a valid {kind}: {value!r}{where}", instr)
    _check_type(instr, opdef, where)


def _check_type(instr: Instr, opdef, where: str) -> None:
    ty = instr.result.type
    temporal = opdef.temporal or any(v.type.temporal for v in instr.operands)
    if ty.kind != (TEMPORAL if temporal else STATIC):
        _fail(f"{instr.result} should be {TEMPORAL if temporal else STATIC}{where}", instr)
    varying = (any(v.type.varying for v in instr.operands)
               or attrs_mention_time(instr.op, instr.attr_dict))
    if ty.varying != varying:
        state = "depends" if varying else "does not depend"
        _fail(f"{instr.result} {state} on time t, its type says otherwise{where}", instr)


def _fail(message: str, instr: Instr | None = None) -> None:
    notes = (format_instr(instr),) if instr is not None else ()
    span = instr.span if instr is not None else None
    raise CompileError(f"invalid IR: {message}", span, notes=notes,
                       hint="the IR must be well formed; see pyspect_compiler/ir/verifier.py")
