"""Content hashes of IR values: what a value is, not where it sits in the program.

A value's hash covers its op, its attributes (each through its kind's JSON
codec, ir/attrs.py, so no op is special-cased), its operands' hashes, and a
*context*: every value gets the `static` key (the backend and the options that
change how any set is represented, e.g. hj's grid), a dynamic op (the op
table's `dynamic` fact) also the `dynamic` key (the system, the horizon and
every numerics option). Names, spans, comments and types do not enter: an
edit changes exactly the hashes downstream of what it touched, so a
`Workspace` (compiler layer) can keep every realized value whose hash is
unchanged.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .attrs import KINDS
from .core import Instr, Program, Value
from .ops import OPS

DIGITS = 16  # hex digits kept: 64 bits, ample for the values of one workspace


@dataclass(frozen=True)
class HashContext:
    """The parts of a value's meaning that are not in the IR (see the module docstring)."""

    static: str
    dynamic: str


def digest(data: Any) -> str:
    """A stable hex digest of JSON-serializable data (keys sorted, no whitespace)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:DIGITS]


def instr_key(instr: Instr, operand_hashes: list[str], context: HashContext) -> list:
    kinds = dict(OPS[instr.op].attrs)
    attrs = [[k, KINDS[kinds[k]].json(v)] for k, v in instr.attrs]
    key = [instr.op, attrs, operand_hashes, context.static]
    if OPS[instr.op].dynamic:
        key.append(context.dynamic)
    return key


def value_hashes(program: Program, context: HashContext) -> dict[Value, str]:
    """Every value of `program` -> its content hash (program order: operands come first)."""
    hashes: dict[Value, str] = {}
    for instr in program.instrs():
        operands = [hashes[v] for v in instr.operands]
        hashes[instr.result] = digest(instr_key(instr, operands, context))
    return hashes


def hash_context(backend: str, options: Mapping[str, Any], static_keys: tuple[str, ...],
                 system: Any, horizon: Any) -> HashContext:
    """The context of a compiled program: `static_keys` name the options that change static
    sets (the option schema's `static` fact); `system` enters through its repr, which leaves
    out spans, so moving or commenting the system block changes nothing. Static sets also
    depend on the state box (a box spans it in the states it does not name) and, where the
    backend samples sets in time (a static key), on the horizon."""
    states = repr(getattr(system, "states", None))
    static = digest([backend, {k: options.get(k) for k in static_keys}, states,
                     repr(horizon) if static_keys else None])
    dynamic = digest([static, dict(options), repr(system), repr(horizon)])
    return HashContext(static, dynamic)
