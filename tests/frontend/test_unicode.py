"""Identifiers follow Python's rules: Unicode letters (θ, ψ, ω) are names; keywords, t, pi
and function names stay reserved."""

from __future__ import annotations

import pytest

from pyspect_compiler import compile_spec, parse
from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.frontend.printer import format_spec_file
from pyspect_compiler.ir.printer import format_program

SPEC = """system car {
  state x in [-4, 4];
  state θ in [-2, 2];
  input ω in [-1, 1];
  x' = cos(θ);
  θ' = ω;
}
const ψ_max = 1;
prop ψ = θ in [-ψ_max, ψ_max];
spec safe = G ψ;
horizon 0.5;
backend hj { grid = [11, 11]; accuracy = first; }
"""


def test_unicode_names_parse_print_and_round_trip():
    f = parse(SPEC)
    assert [s.name for s in f.system.states] == ["x", "θ"]
    assert f.system.inputs[0].name == "ω" and f.props[0].name == "ψ"
    text = format_spec_file(f)
    assert "state θ in [-2, 2];" in text and "prop ψ = θ in [-1, 1];" in text
    assert parse(text) == f


def test_unicode_names_reach_the_ir_and_the_generated_program():
    compiled = compile_spec(SPEC, "hj")
    assert "%ψ = box θ=[-1, 1] : set<exact, static>" in format_program(compiled.ir)
    result = compiled.run()["safe"]
    assert result.contains({"x": 0.0, "θ": 0.0}) and not result.contains({"x": 0.0, "θ": 1.5})


@pytest.mark.parametrize("decl", ["const t = 1;", "const pi = 3;", "const sin = 1;",
                                  "prop always = true;", "const periodic = 1;"])
def test_reserved_words_stay_reserved(decl):
    with pytest.raises(CompileError, match="is a reserved word and cannot be declared"):
        parse(decl)


def test_a_symbol_is_not_a_name():
    with pytest.raises(CompileError, match="unexpected character '€'") as err:
        parse("const a€ = 1;")
    assert "identifiers follow Python's rules" in err.value.hint
