"""Realize only what is new: a program whose known values enter as inputs.

Given the content hashes of a compiled program (ir/hashes.py) and the hashes
already realized, `plan` picks the instructions the requested specs need that
are not known; a known value they read becomes an input. `emit_partial` writes
that program as a module (the backend's prelude and one line per instruction,
the same lines as `codegen.emit_program_fn`), whose

    def program(ctx, given):
        v_0 = given['0']                       # realized before
        v_2 = rt.reach(ctx, v_p, v_1)          # new
        return {'2': v_2, ...}

returns every new value worth keeping. On hj the whole function is one
`jax.jit` whose arguments include `given`, so the reused tubes are inputs of
the XLA program; on hz the kept sets are passed as they are.

A predicate over time t is a closed form that the runtime evaluates at every
substep; kept as samples it would be interpolated instead, so it is never kept
(`keepable`) and is evaluated again wherever a new value reads it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from ..ir.core import Instr, Program, Value
from ..ir.ops import OPS
from .codegen import emit_instr, program_instrs, uses_params, value_name


def keepable(instr: Instr) -> bool:
    """A value worth keeping: a solve's tube, or a static set that does not vary in time."""
    return OPS[instr.op].dynamic or not instr.result.type.varying


@dataclass(frozen=True)
class Plan:
    compute: tuple[Instr, ...]  # program order
    given: tuple[Value, ...]  # known values the new ones read, or requested roots
    returned: tuple[Value, ...]  # new values the program returns (keepable ones and roots)


def plan(program: Program, specs: Sequence[str], hashes: Mapping[Value, str],
         known: Callable[[str], bool]) -> Plan:
    """What to compute for `specs` when the values whose hash is `known` are realized."""
    defs = program.defs
    roots = [program.block(s).root for s in specs]
    needed: set[Value] = set()
    given: set[Value] = set()
    stack = list(roots)
    while stack:
        v = stack.pop()
        if v in needed or v in given:
            continue
        if keepable(defs[v]) and known(hashes[v]):
            given.add(v)
            continue
        needed.add(v)
        stack.extend(defs[v].operands)
    compute = tuple(i for i in program_instrs(program, specs) if i.result in needed)
    returned = tuple(i.result for i in compute if keepable(i) or i.result in roots)
    order = {i.result: n for n, i in enumerate(program.instrs())}
    return Plan(compute, tuple(sorted(given, key=order.get)), returned)


def replan(program: Program, specs: Sequence[str], compute: frozenset[str],
           given: Sequence[str]) -> Plan | None:
    """A plan of the same shape as an earlier one (by value names) over `program`, or None
    if `program` lacks one of its values; it may compute more than the minimal plan."""
    defs = {v.name: i for v, i in program.defs.items()}
    if not all(n in defs for n in (*compute, *given)):
        return None
    roots = {program.block(s).root for s in specs}
    instrs = tuple(i for i in program.instrs() if i.result.name in compute)
    returned = tuple(i.result for i in instrs if keepable(i) or i.result in roots)
    return Plan(instrs, tuple(defs[n].result for n in given), returned)


def emit_partial(prelude: str, calls: Mapping[str, str], partial: Plan, header: str) -> str:
    """The module of a plan: header, prelude, `program(ctx, given)`."""
    lines = ["def program(ctx, given):",
             '    """The new values of this update; `given` holds values realized before."""']
    lines += [f"    {value_name(v)} = given[{v.name!r}]" for v in partial.given]
    if uses_params(partial.compute):
        lines.append("    P = ctx.params")
    lines += [emit_instr(i, calls) for i in partial.compute]
    out = ", ".join(f"{v.name!r}: {value_name(v)}" for v in partial.returned)
    lines.append(f"    return {{{out}}}")
    return f'"""{header}"""\n\n' + prelude + "\n\n" + "\n".join(lines) + "\n"
