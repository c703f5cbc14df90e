"""Bounded operators in the front end: every spelling, the printer's round trip, and each
bad window as one CompileError at the bound or the bracket (warnings likewise)."""

from __future__ import annotations

import pytest

from pyspect_compiler import CompileError, compile_spec, parse
from pyspect_compiler.frontend import ast as A
from pyspect_compiler.frontend.printer import format_spec_file

HEAD = ("system s { state x in [-5, 5]; input u in [-1, 1]; x' = u; }\n"
        "const w = 2;\nprop p = x in [0, 1];\nprop q = x in [-1, 0];\n")


def _spec(body: str, horizon: str = "horizon 10;") -> A.SpecFile:
    return parse(HEAD + f"spec s = {body};\n{horizon}\n")


@pytest.mark.parametrize("text, op, lo, hi", [
    ("F[1, 3] p", "F", 1, 3), ("eventually[1, 3] p", "F", 1, 3), ("◇[1:3] p", "F", 1, 3),
    ("G[0:w] p", "G", 0, 2), ("always[w, 2*w] p", "G", 2, 4), ("□[1,] p", "G", 1, None),
    ("p U[1, 3] q", "U", 1, 3), ("p until[0:] q", "U", 0, None),
    ("p R[1, 2] q", "R", 1, 2), ("p release[w:w] q", "R", 2, 2),
])
def test_every_spelling_parses_to_a_window(text, op, lo, hi):
    body = _spec(text).specs[0].body
    assert body.op == op
    assert body.window.lo.value == lo
    assert (body.window.hi is None) if hi is None else body.window.hi.value == hi


def test_precedence_and_the_round_trip():
    f = _spec("!p U[1, 2] G[0, 1] q & F[2,] p")
    body = f.specs[0].body  # & binds looser than U: (!p U[1,2] G[0,1] q) & F[2,] p
    assert body.op == "and" and body.left.op == "U" and body.left.right.op == "G"
    assert parse(format_spec_file(f)) == f
    assert "U[1, 2] G[0, 1] q & F[2,] p" in format_spec_file(f)


@pytest.mark.parametrize("body, col, message", [
    ("F[-1, 3] p", 12, "negative window bound -1"),
    ("F[3, 1] p", 11, "empty window [3, 1]"),
    ("p U[w, 1] q", 13, "empty window [2, 1]"),
    ("F[0, x] p", 15, "a window bound cannot depend on state 'x'"),
    ("F[0, t] p", 15, "a window bound cannot depend on time 't'"),
])
def test_a_bad_window_is_an_error_at_the_bracket(body, col, message):
    with pytest.raises(CompileError) as err:
        _spec(body)
    assert err.value.message == message
    assert (err.value.span.line, err.value.span.col) == (5, col)


def test_a_window_in_a_prop_is_a_temporal_operator():
    with pytest.raises(CompileError) as err:
        parse(HEAD + "prop r = F[0, 1] p;\n")
    assert err.value.message == "temporal operator F (eventually) in a proposition"
    assert (err.value.span.line, err.value.span.col) == (5, 10)


@pytest.mark.parametrize("backend, body, col, message", [
    ("hz", "F[0.25, 3] p", 12, "window bound 0.25 is not a whole number of steps of dt = 0.5"),
    ("hz", "G[1, 2.75] p", 15, "window bound 2.75 is not a whole number of steps of dt = 0.5"),
    ("hj", "F[0.5, 3] p", 12, "window bound 0.5 is not a whole number of steps of the"
                              " time-sample interval 1 s (horizon / (time_samples - 1),"
                              " time_samples = 11)"),
])
def test_a_bound_off_the_backends_step_is_an_error_at_the_bound(backend, body, col, message):
    f = parse(HEAD + f"spec s = {body};\nhorizon 10;\nbackend hj {{ time_samples = 11; }}\n")
    with pytest.raises(CompileError) as err:
        compile_spec(f, backend)
    assert err.value.message == message
    assert (err.value.span.line, err.value.span.col) == (5, col)


def test_discrete_windows_count_steps():
    f = parse("system s { state x in [-5, 5]; input u in [-1, 1]; x+ = x + u; }\n"
              "prop p = x in [0, 1];\nspec s = F[0, 1.5] p;\nhorizon 10;\n")
    with pytest.raises(CompileError, match=r"not a whole number of steps of 1 \(a discrete"):
        compile_spec(f, "hz")


def test_a_bound_past_the_horizon_warns_and_clips():
    compiled = compile_spec(_spec("F[2, 40] p"), "hz")
    (warning,) = compiled.warnings
    assert warning.message == "window bound 40 is past the horizon 10: the window clips there"
    assert (warning.span.line, warning.span.col) == (5, 15)
    assert "window = [2, 10]" in compiled.text("parsed")
    assert "until_for %p, %0 {span = 8}" in compiled.text()


def test_a_whole_horizon_window_is_the_plain_operator():
    plain = compile_spec(_spec("F p"), "hz").text("parsed")
    assert compile_spec(_spec("F[0, 10] p"), "hz").text("parsed") == plain
    assert compile_spec(_spec("F[0,] p"), "hz").text("parsed") == plain


def test_a_bounded_operator_needs_a_horizon():
    with pytest.raises(CompileError) as err:
        compile_spec(_spec("F[0, 1] p", horizon=""), "hz")
    assert err.value.message == "a bounded operator needs the horizon"
