"""The textual IR, one line per instruction (the form is below; `pyspect ir` prints it).

`parser.parse_program` reads it back to an equal program.

A program (one spec file) prints as a sequence of spec blocks:

    spec @safe logic=ltl_ct backend=hj {
      %p = box x=[-50, 50] : set<exact, static>
      %0 = rci %p : set<under, temporal>
      return %0
    }
    spec @recur logic=ltl_ct backend=hj {
      %1 = universe : set<exact, static>
      %2 = reach %p, %1 : set<under, temporal>
      %3 = rci %2 : set<under, temporal>
      return %3
    }

Values are file-scoped and defined once: a block lists the instructions it
introduced, and may use values of earlier blocks (`%p` above: after CSE a
later spec reads what an earlier one computed). Block order is spec order;
within a block, instructions are in program order. One instruction a line:
`%name = op operands attributes : type`, operands comma-separated in the op
table's order (reach: target, constraint). Attributes in the op's pretty form
(ir/attrs.FORMS, named by the op table's `syntax`):

    box        x=[-50, 50] v=[-1, 1]      (states not named span the state box)
    halfspace  x - 16*t <= 40             (sum(coeffs[v] * v) <= bound)
    prop       0 <= x - 16*t <= 40        (an affine predicate, before lowering)
    pre        strong=true | strong=false (tl.next likewise)

or, for any op, in the generic form, each value in its kind's codec
(ir/attrs.KINDS): `%v = opname %a, %b {key = value, ...} : type`.

Numbers print as integers when integral, otherwise as the shortest repr that
reads back to the same float. `//` starts a comment.
"""

from __future__ import annotations

from collections.abc import Mapping

from .attrs import FORMS, KINDS
from .core import Instr, Program, SpecBlock, Value
from .ops import OPS


def format_program(program: Program, notes: Mapping[Value, str] | None = None) -> str:
    """The textual IR; `notes` (value -> text) end its instructions' lines as `// text`
    comments, which the parser ignores (`pyspect ir --hashes` prints content hashes so)."""
    return "".join(format_block(b, notes) for b in program.blocks)


def format_block(block: SpecBlock, notes: Mapping[Value, str] | None = None) -> str:
    width = max((len(str(i.result)) for i in block.instrs), default=0)
    lines = [f"spec @{block.name} logic={block.logic} backend={block.backend} {{"]
    for i in block.instrs:
        note = (notes or {}).get(i.result)
        lines.append(f"  {format_instr(i, width)}" + (f"  // {note}" if note else ""))
    lines += [f"  return {block.root}", "}"]
    return "\n".join(lines) + "\n"


def format_instr(instr: Instr, width: int = 0) -> str:
    parts = [instr.op]
    if instr.operands:
        parts.append(", ".join(str(v) for v in instr.operands))
    attrs = format_attrs(instr)
    if attrs:
        parts.append(attrs)
    return f"{str(instr.result).ljust(width)} = {' '.join(parts)} : {instr.result.type}"


def format_attrs(instr: Instr) -> str:
    if not instr.attrs:
        return ""
    opdef = OPS.get(instr.op)
    if opdef is not None and opdef.syntax is not None:
        return FORMS[opdef.syntax].format(instr.attr_dict)
    return format_generic_attrs(instr.attrs, dict(opdef.attrs) if opdef else {})


def format_generic_attrs(attrs: tuple, kinds: dict[str, str]) -> str:
    """`{key = value, ...}`, each value in its kind's codec."""
    return "{" + ", ".join(f"{k} = {KINDS[kinds[k]].text(v) if k in kinds else repr(v)}"
                           for k, v in attrs) + "}"
