"""Spec text for IR tests: the paper's double integrator plus a few props."""

from __future__ import annotations

from pyspect_compiler.compiler import Compiled, compile_spec
from pyspect_compiler.ir.core import Program
from pyspect_compiler.ir.parser import parse_program
from pyspect_compiler.ir.printer import format_program
from pyspect_compiler.ir.verifier import verify

SYSTEM = """const a_max = 1.0;
system vehicle {
  state x in [-100, 100];
  state v in [-10, 10];
  input u in [-a_max, a_max];
%s  x' = v;
  v' = u%s;
}
"""

PROPS = """prop p = x in [-50, 50];
prop q = v in [-1, 1];
prop r = x - v <= 10;
"""


def spec_text(specs: dict[str, str], logic: str | None = None, disturbance: bool = False,
              props: str = PROPS) -> str:
    head = f"logic {logic};\n" if logic else ""
    dist = ("  disturbance w in [-0.1, 0.1];\n", " + w") if disturbance else ("", "")
    body = "".join(f"spec {name} = {formula};\n" for name, formula in specs.items())
    return head + SYSTEM % dist + props + body + "horizon 40;\n"


def compile_formulas(backend: str = "hj", passes: str | None = None, options=None,
                     allow_over: bool = False, logic: str | None = None,
                     disturbance: bool = False, **specs: str) -> Compiled:
    text = spec_text(specs, logic, disturbance)
    compiled = compile_spec(text, backend, options=options, allow_over=allow_over,
                            passes=passes, verify_each=True)
    for stage in compiled.stages.values():
        assert_round_trip(stage)
    return compiled


def assert_round_trip(program: Program) -> None:
    verify(program)
    text = format_program(program)
    assert parse_program(text) == program, text


def ops_of(program: Program) -> list[str]:
    return [i.op for i in program.instrs()]


def body(compiled: Compiled, stage: str = "checked") -> str:
    """The program text without spec headers, for compact expectations."""
    return "\n".join(line.strip() for line in compiled.text(stage).splitlines()
                     if line.startswith("  ") and not line.strip().startswith("return"))
