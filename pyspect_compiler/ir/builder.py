"""Building programs: the one way passes and lowering create instructions.

`emit` types each instruction as it is made and returns a provisional value.
Passes build with `ctx=None`: kinds and time dependence only, every direction
exact (directions do not steer any pass); the pipeline then types the result
once under IDEAL (passes.run_pipeline), which keeps the passes cheap.
`program()` then names the values: a value with a name hint (a prop's name)
is `%name` (`%name.1` on a clash), every other value is numbered in program
order (`%0`, `%1`, ...). So every
pass produces compact, deterministic names, and the textual IR of a stage
depends only on the program, not on the passes' internals.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from ..diagnostics import UNKNOWN_SPAN, Span
from .core import Instr, Program, SpecBlock, Value, make_instr, make_value
from .ops import OPS
from .typing import IDEAL, TypingContext, infer, structural_type


class _Shapes(dict):
    """(op, n-ary?, operand count) per op, derived from the op table on first use (an op
    registered at run time included): emit's arity test."""

    def __missing__(self, name: str) -> tuple:
        opdef = OPS[name]
        shape = self[name] = (opdef, opdef.nary, len(opdef.operands))
        return shape


_SHAPES = _Shapes()


class Builder:
    """Dicts here are keyed by value *names* (unique in a builder): a str hashes in C,
    a Value would call its Python `__hash__` millions of times per pipeline."""

    def __init__(self, ctx: TypingContext | None = IDEAL, hashcons: bool = False) -> None:
        self.ctx = ctx
        self.hashcons = hashcons
        self._defs: dict[str, Instr] = {}
        self._hints: dict[str, str] = {}
        self._keys: dict[tuple, Value] = {}
        self._blocks: list[tuple[str, str, str, list[Instr], Value, Span]] = []
        self._current: list[Instr] | None = None
        self._header: tuple[str, str, str, Span] | None = None

    # ----------------------------------------------------------- blocks

    def begin_block(self, name: str, logic: str, backend: str, span: Span = UNKNOWN_SPAN) -> None:
        self._current, self._header = [], (name, logic, backend, span)

    def end_block(self, root: Value) -> None:
        name, logic, backend, span = self._header
        self._blocks.append((name, logic, backend, self._current, root, span))
        self._current = self._header = None

    # ----------------------------------------------------- instructions

    def emit(self, op: str, operands: tuple[Value, ...] = (), attrs: tuple = (),
             span: Span = UNKNOWN_SPAN, hint: str | None = None) -> Value:
        # the hot path of every pass (tens of thousands of calls): plain tests, op shapes
        # looked up once
        if type(operands) is not tuple:
            operands = tuple(operands)
        if type(attrs) is not tuple:
            attrs = tuple(attrs)
        opdef, nary, arity = _SHAPES[op]
        if self.hashcons:
            # n-ary ops are commutative: operands in any order are the same set
            names = tuple([v.name for v in operands])
            key = (op, tuple(sorted(names)) if nary else names, attrs)
            found = self._keys.get(key)
            if found is not None:
                if hint:
                    self.suggest_name(found, hint)
                return found
        n = len(operands)
        if (n < 2) if nary else (n != arity):
            raise ValueError(f"{op} takes {opdef.operands} operands, got {n}")
        if self.ctx is None:
            ty = structural_type(opdef, attrs, operands)
        else:
            ty, _ = infer(self.ctx, op, dict(attrs), operands, self.defn)
        name = f"#{len(self._defs)}"
        value = make_value(name, ty)
        instr = self._defs[name] = make_instr(value, op, operands, attrs, span)
        self._current.append(instr)
        if self.hashcons:
            self._keys[key] = value
        if hint:
            self.suggest_name(value, hint)
        return value

    def emit_nary(self, op: str, operands: list[Value], span: Span = UNKNOWN_SPAN,
                  hint: str | None = None) -> Value:
        """An n-ary op, or its single operand when there is only one."""
        if len(operands) == 1:
            self.suggest_name(operands[0], hint)
            return operands[0]
        return self.emit(op, tuple(operands), (), span, hint)

    def suggest_name(self, value: Value, hint: str | None) -> None:
        if hint and not hint[0].isdigit() and value.name not in self._hints:
            self._hints[value.name] = hint

    def defn(self, value: Value) -> Instr:
        return self._defs[value.name]

    # ------------------------------------------------------------ output

    def program(self) -> Program:
        """The program with final names (a structurally typed one is marked canonical:
        rebuilding it unchanged gives it back, which lets a pass that changes nothing
        return its input).

        The builder's values are renamed in place: they are its own (emit made them and
        nothing outside has seen them), and every operand and root that reads one is the
        same object, so no instruction is rebuilt. The builder is spent afterwards."""
        names = self._final_names()
        blocks = []
        for name, logic, backend, instrs, root, span in self._blocks:
            for i in instrs:
                d = i.result.__dict__
                d["name"] = names[d["name"]]
            blocks.append(SpecBlock(name, logic, backend, tuple(instrs), root, span))
        self._defs = self._keys = None  # keyed by the provisional names: spent
        return Program(tuple(blocks), canonical=self.ctx is None)

    def _final_names(self) -> dict[str, str]:
        return final_names((i for b in self._blocks for i in b[3]), self._hints)


def final_names(instrs: Iterable[Instr], hints: Mapping[str, str]) -> dict[str, str]:
    """Each result's final name, in program order: its hint (`p`, `p.1` on a clash) or
    the next number."""
    names: dict[str, str] = {}
    taken: set[str] = set()
    counter = 0
    for i in instrs:
        old = i.result.name
        hint = hints.get(old)
        if hint is None:
            names[old] = str(counter)
            counter += 1
            continue
        name, k = hint, 0
        while name in taken:
            k += 1
            name = f"{hint}.{k}"
        taken.add(name)
        names[old] = name
    return names
