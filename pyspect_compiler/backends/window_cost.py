"""What a spec's windowed ops cost, read off the checked IR (what `pyspect run` reports).

A windowed op (until_for, always_for, pre_for) over static operands shares one chain
among all its starts: span / step + 1 steps. Over a temporal operand each start has its
own chain (the sliding window, docs/semantics.md "Bounded operators"): up to
(N + 1) x span / step steps for N + 1 starts, fewer where the operand repeats a set.
"""

from __future__ import annotations

from ..ir.core import Program


def window_costs(program: Program, spec: str, step: float, horizon: float) -> list[str]:
    """One line per windowed op of the spec's cone, with its bound on backward steps."""
    lines = []
    starts = int(round(horizon / step)) + 1
    for instr in program.cone(program.block(spec).root):
        span = instr.attr("span")
        if span is None:
            continue
        m = int(round(span / step))
        temporal = [str(v) for v in instr.operands if v.type.temporal]
        if temporal:
            lines.append(f"{instr.result} = {instr.op} {{span = {span:g}}} reads the temporal"
                         f" {', '.join(temporal)}: a sliding window of {m} steps from each of"
                         f" {starts} starts (at most {starts * m} steps; {m + 1} if static)")
        else:
            lines.append(f"{instr.result} = {instr.op} {{span = {span:g}}}: one shared chain"
                         f" of {m} steps")
    return lines
