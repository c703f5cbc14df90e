"""Run passes on IR text; the verifier checks every result.

Inputs name their leaves (`%a`, kept: a name carries over like a prop's) and
number everything else (renumbered by each pass); the root is `%9`.
"""

from __future__ import annotations

from pyspect_compiler.ir.parser import parse_program
from pyspect_compiler.ir.printer import format_program
from pyspect_compiler.ir.verifier import verify
from pyspect_compiler.passes import run_pipeline

S, T = "set<exact, static>", "set<exact, temporal>"


def block(body: str, root: str = "%9", logic: str = "ltl") -> str:
    lines = "\n".join(f"  {line.strip()}" for line in body.strip().splitlines())
    return f"spec @s logic={logic} backend=hj {{\n{lines}\n  return {root}\n}}\n"


def run(pipeline: str, body: str, logic: str = "ltl") -> str:
    program = parse_program(block(body, logic=logic))
    verify(program)
    out = run_pipeline(program, pipeline, verify_each=True)
    text = format_program(out)
    assert parse_program(text) == out
    return text


def lines(text: str, props: bool = True) -> list[str]:
    """The instruction lines of a one-block program, without alignment (and without props)."""
    out = [" ".join(line.split()) for line in text.splitlines()[1:-1]]
    return out if props else [line for line in out if " = prop " not in line]
