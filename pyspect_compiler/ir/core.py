"""The IR's data structures: frozen `Value`, `Instr`, `SpecBlock`, `Program`.

Shaped like a jaxpr: a flat SSA program in which every instruction binds one
value and every value has a type. A spec file becomes one `Program` holding a
`SpecBlock` per spec; values are file-scoped, so a later block may use the
values of an earlier one (that is how CSE shares work across specs). Nothing
is mutated: a pass builds a new program with `Builder`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from ..diagnostics import UNKNOWN_SPAN, Span
from .types import SetType

SPAN = field(default=UNKNOWN_SPAN, compare=False, repr=False)
Attrs = tuple[tuple[str, Any], ...]


@dataclass(frozen=True)
class Value:
    name: str  # printed as %name
    type: SetType

    def __hash__(self) -> int:
        # names are unique within a program, so equal values have equal names; hashing the
        # name alone keeps dict lookups cheap (passes do millions of them)
        return hash(self.name)

    def __str__(self) -> str:
        return f"%{self.name}"


@dataclass(frozen=True)
class Instr:
    result: Value
    op: str
    operands: tuple[Value, ...] = ()
    attrs: Attrs = ()
    span: Span = SPAN  # the AST node it came from

    def attr(self, key: str, default: Any = None) -> Any:
        return next((v for k, v in self.attrs if k == key), default)

    @property
    def attr_dict(self) -> dict[str, Any]:
        return dict(self.attrs)


_new = object.__new__


def make_value(name: str, type: SetType) -> Value:
    """`Value(name, type)` without the frozen dataclass's per-field `object.__setattr__`
    (passes build hundreds of thousands of values; this is ~2x faster, the object equal)."""
    value = _new(Value)
    d = value.__dict__
    d["name"] = name
    d["type"] = type
    return value


def make_instr(result: Value, op: str, operands: tuple[Value, ...], attrs: Attrs,
               span: Span) -> Instr:
    """`Instr(result, op, operands, attrs, span)`, built as `make_value` builds values."""
    instr = _new(Instr)
    d = instr.__dict__
    d["result"] = result
    d["op"] = op
    d["operands"] = operands
    d["attrs"] = attrs
    d["span"] = span
    return instr


@dataclass(frozen=True)
class SpecBlock:
    name: str
    logic: str  # "ltl" | "ltl_ct"
    backend: str
    instrs: tuple[Instr, ...]
    root: Value
    span: Span = SPAN  # the spec declaration


@dataclass(frozen=True)
class Program:
    blocks: tuple[SpecBlock, ...]
    # made by a Builder without a typing context: names and types are what rebuilding it
    # unchanged gives, so a pass that changes nothing may return it as it is
    canonical: bool = field(default=False, compare=False, repr=False)

    def instrs(self) -> Iterator[Instr]:
        for block in self.blocks:
            yield from block.instrs

    def __len__(self) -> int:
        return sum(len(b.instrs) for b in self.blocks)

    @cached_property
    def defs(self) -> dict[Value, Instr]:
        return {i.result: i for i in self.instrs()}

    def block(self, name: str) -> SpecBlock:
        return next(b for b in self.blocks if b.name == name)

    def roots(self) -> dict[str, Value]:
        return {b.name: b.root for b in self.blocks}

    def cone(self, root: Value) -> list[Instr]:
        """The instructions `root` depends on, in program order (iterative, linear)."""
        defs, seen, stack = self.defs, {root}, [root]
        while stack:
            v = stack.pop()
            for o in defs[v].operands:
                if o not in seen:
                    seen.add(o)
                    stack.append(o)
        return [i for i in self.instrs() if i.result in seen]
