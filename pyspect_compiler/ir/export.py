"""The IR as JSON (one object per spec block) and as a networkx graph / DOT text.

The DOT text is written from the networkx graph by hand (no pydot needed):
one node per value, labelled with its instruction and type; an edge per
operand; each spec's root marked with a double border.
"""

from __future__ import annotations

from typing import Any

import networkx as nx

from .attrs import KINDS
from .core import Instr, Program
from .ops import OPS
from .printer import format_instr


def instr_json(instr: Instr) -> dict[str, Any]:
    return {"value": str(instr.result), "op": instr.op,
            "operands": [str(v) for v in instr.operands],
            "attrs": _attrs_json(instr), "type": str(instr.result.type),
            "approx": str(instr.result.type.approx), "kind": instr.result.type.kind,
            "varying": instr.result.type.varying,
            "location": instr.span.location() if instr.span.line else None}


def _attrs_json(instr: Instr) -> dict[str, Any]:
    kinds = dict(OPS[instr.op].attrs)
    return {k: KINDS[kinds[k]].json(v) for k, v in instr.attrs}


def program_json(program: Program) -> dict[str, Any]:
    return {"specs": [{"name": b.name, "logic": b.logic, "backend": b.backend,
                       "root": str(b.root), "instrs": [instr_json(i) for i in b.instrs]}
                      for b in program.blocks]}


def program_graph(program: Program) -> nx.DiGraph:
    g = nx.DiGraph()
    for instr in program.instrs():
        g.add_node(str(instr.result), label=format_instr(instr), op=instr.op)
        for v in instr.operands:
            g.add_edge(str(v), str(instr.result))
    for b in program.blocks:
        g.nodes[str(b.root)].setdefault("specs", []).append(b.name)
    return g


def program_dot(program: Program) -> str:
    g = program_graph(program)
    lines = ["digraph ir {", "  rankdir=BT;", '  node [shape=box, fontname="monospace"];']
    for node, data in g.nodes(data=True):
        label = data["label"]
        extra = ""
        if data.get("specs"):
            label += "\\nspec " + ", ".join(f"@{s}" for s in data["specs"])
            extra = ", peripheries=2"
        lines.append(f'  "{node}" [label="{_escape(label)}"{extra}];')
    lines += [f'  "{u}" -> "{v}";' for u, v in g.edges()]
    return "\n".join(lines + ["}"]) + "\n"


def _escape(text: str) -> str:
    return text.replace('"', '\\"')
