"""`param NAME = value;`: the generated program takes it as an argument."""

from __future__ import annotations

import subprocess
import sys

import pytest

from pyspect_compiler import CompileError, compile_spec, parse
from pyspect_compiler.backends.execute import emit
from pyspect_compiler.cli import main

from .conftest import spec_text


def test_a_param_is_an_argument_not_a_literal(text):
    source = emit(compile_spec(text, "hj"))
    assert "PARAMS = {'a_max': 1.0}" in source
    assert "U_LO, U_HI = np.array([(-P['a_max'])], dtype=float)" in source


def test_a_param_in_a_time_varying_predicate_is_read_from_P():
    text = spec_text().replace("prop q = v in [-1, 1];",
                               "param speed = 2;\nprop q = 0 <= x - speed*t <= 3;")
    source = emit(compile_spec(text, "hj"))
    assert "'t': (-P['speed'])" in source and "P = ctx.params" in source


def test_typing_does_not_depend_on_the_value(text):
    one = compile_spec(text, "hj")
    other = compile_spec(parse(text, params={"a_max": 0.25}), "hj")
    assert one.text() == other.text()


def test_unknown_param_override_points_at_the_flag(tmp_path, capsys, text):
    spec = tmp_path / "di.spec"
    spec.write_text(text)
    assert main(["check", str(spec), "--backend", "hz", "--set", "param.b_max=2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("<--set>:1:1: error: no param named 'b_max'")
    assert "params in this file: a_max" in err


def test_a_param_cannot_be_defined_by_a_param():
    with pytest.raises(CompileError, match="param 'b' is defined by another param"):
        parse("param a = 1; param b = 2 * a;")


def test_generated_program_takes_and_guards_params(tmp_path, text):
    prog = tmp_path / "prog.py"
    prog.write_text(emit(compile_spec(text.replace("grid = [21, 21]", "grid = [11, 11]"),
                                      "hj", spec="safe")))
    run = lambda *a: subprocess.run([sys.executable, str(prog), *a],  # noqa: E731
                                    capture_output=True, text=True)
    low, high = run("--param", "a_max=0.2"), run("--param", "a_max=2")
    assert low.returncode == 0 and high.returncode == 0
    fraction = lambda r: float(r.stdout.split()[-1])  # noqa: E731
    assert fraction(low) < fraction(high)
    # the compiler checked that u's interval is not empty; a value that empties it is refused
    refused = run("--param", "a_max=-1")
    assert refused.returncode == 2
    assert "(-P['a_max']) > P['a_max']` true, which the compiler relied on" in refused.stderr


def test_hz_refuses_a_param_folded_into_its_matrices(tmp_path, text):
    prog = tmp_path / "prog.py"
    prog.write_text(emit(compile_spec(text, "hz", spec="safe")))
    out = subprocess.run([sys.executable, str(prog), "--param", "a_max=0.5"],
                         capture_output=True, text=True)
    assert out.returncode == 2
    assert "param a_max enters the hz system's matrices" in out.stderr


def test_workspace_set_rejects_an_unknown_param(text):
    from pyspect_compiler import Workspace

    ws = Workspace(text, backend="hz")
    with pytest.raises(CompileError, match="no param named 'b_max'"):
        ws.set(b_max=1.0)
