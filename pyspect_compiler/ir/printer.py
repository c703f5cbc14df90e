"""The textual IR (DESIGN.md §4). `parser.parse_program` reads it back to an equal program.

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
table's order (reach: target, constraint). Attributes by kind:

    box        x=[-50, 50] v=[-1, 1]      (states not named span the state box)
    halfspace  x - 16*t <= 40             (sum(coeffs[v] * v) <= bound)
    prop       0 <= x - 16*t <= 40        (an affine predicate, before lowering)
    pre        strong=true | strong=false (tl.next likewise)

Numbers print as integers when integral, otherwise as the shortest repr that
reads back to the same float. `//` starts a comment.
"""

from __future__ import annotations

from .affine import Affine, Chain, format_number, format_predicate
from .core import Instr, Program, SpecBlock


def format_program(program: Program) -> str:
    return "".join(format_block(b) for b in program.blocks)


def format_block(block: SpecBlock) -> str:
    width = max((len(str(i.result)) for i in block.instrs), default=0)
    lines = [f"spec @{block.name} logic={block.logic} backend={block.backend} {{"]
    lines += [f"  {format_instr(i, width)}" for i in block.instrs]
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
    a = instr.attr_dict
    if instr.op == "box":
        return " ".join(f"{s}=[{format_number(lo)}, {format_number(hi)}]"
                        for s, lo, hi in a["bounds"])
    if instr.op == "halfspace":
        lhs = Affine(a["coeffs"], 0.0)
        return format_predicate(Chain((lhs, Affine((), a["bound"])), ("<=",)))
    if instr.op == "prop":
        return format_predicate(a["pred"])
    if "strong" in a:
        return f"strong={'true' if a['strong'] else 'false'}"
    return ""
