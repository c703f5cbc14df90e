"""API arguments are checked at the boundary: a TypeError or CompileError that names the
argument, never an AttributeError, KeyError or a path parsed as spec text."""

from __future__ import annotations

import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.frontend import parse_formula

from .conftest import SMALL

CASES = [  # (call, exception type, message start)
    (lambda: compile_spec("specs/double_integrator.spc", "hz"), CompileError,
     "cannot read specs/double_integrator.spc"),
    (lambda: compile_spec("missing.spec", "hz"), CompileError, "cannot read missing.spec"),
    (lambda: compile_spec(SMALL.encode(), "hz"), TypeError, "compile_spec: source is bytes"),
    (lambda: compile_spec(5, "hz"), TypeError, "compile_spec: source must be spec text"),
    (lambda: compile_spec(SMALL, 3), TypeError, "compile_spec: backend must be a str"),
    (lambda: compile_spec(SMALL, "zz"), CompileError, "unknown backend 'zz'"),
    (lambda: compile_spec(SMALL, "hz", options=[("dt", 1)]), TypeError,
     "compile_spec: options must be a mapping"),
    (lambda: compile_spec(SMALL, "hz", options={"grid": 3}), CompileError,
     "unknown option 'grid' for backend hz"),
    (lambda: compile_spec(SMALL, "hz", passes=5), TypeError, "compile_spec: passes must be"),
    (lambda: compile_spec(SMALL, "hz", spec=["safe"]), TypeError, "compile_spec: spec must be"),
    (lambda: compile_spec(SMALL, "hz", allow_over="yes"), TypeError,
     "compile_spec: allow_over must be True or False"),
    (lambda: compile_spec(SMALL, "hz").text("nope"), CompileError, "no IR stage 'nope'"),
    (lambda: compile_spec(SMALL, "hz").run(specs=5), TypeError, "run: specs must be"),
    (lambda: compile_spec(SMALL, "hz").run(specs=["nope"]), CompileError, "no spec named"),
    (lambda: parse_formula("G p", props={"p": 5}), TypeError,
     "parse_formula: props['p'] must be prop text"),
    (lambda: parse_formula("G p", props=["p"]), TypeError, "parse_formula: props must map"),
    (lambda: parse_formula("G p", system="vehicle"), TypeError,
     "parse_formula: system must be a System"),
    (lambda: parse_formula("G p", props={"p": "true"}, logic="nope"), CompileError,
     "unknown logic 'nope'"),
    (lambda: parse_formula(b"G p"), TypeError, "parse_formula: text must be a str"),
    (lambda: compile_spec(SMALL, "hz").run(specs="safe")["safe"].save("/nonexistent/x.npz"),
     CompileError, "--save: cannot write '/nonexistent/x.npz'"),
]


@pytest.mark.parametrize("index", range(len(CASES)))
def test_a_bad_argument_is_a_clear_error(index):
    call, kind, start = CASES[index]
    with pytest.raises(kind) as caught:
        call()
    message = caught.value.message if isinstance(caught.value, CompileError) else str(caught.value)
    assert message.startswith(start), message


def test_one_spec_name_is_one_name_not_its_characters():
    realized = compile_spec(SMALL, "hz").run(specs="safe")
    assert list(realized.results) == ["safe"]


def test_a_path_to_an_existing_file_still_reads_it(tmp_path):
    path = tmp_path / "small.spec"
    path.write_text(SMALL)
    assert compile_spec(str(path), "hz").spec_file.path == str(path)
    assert compile_spec(SMALL, "hz").spec_file.path == "<string>"  # text stays text
