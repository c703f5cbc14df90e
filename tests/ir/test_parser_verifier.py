"""Malformed textual IR is a CompileError at its line and column."""

import pytest

from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.ir.parser import parse_program
from pyspect_compiler.ir.verifier import verify

S, T = "set<exact, static>", "set<exact, temporal>"


def program(*lines, root="%r"):
    body = "\n".join(f"  {line}" for line in lines)
    return f"spec @s logic=ltl backend=hj {{\n{body}\n  return {root}\n}}\n"


def error(text):
    with pytest.raises(CompileError) as info:
        verify(parse_program(text))
    return info.value


def test_use_before_definition():
    e = error(program(f"%r = complement %b : {S}", f"%b = box x=[0, 1] : {S}"))
    assert (e.message, e.span.line, e.span.col) == ("%b is used before it is defined", 2, 19)


def test_bound_twice():
    e = error(program(f"%r = universe : {S}", f"%r = empty : {S}"))
    assert (e.message, e.span.line, e.span.col) == ("%r is bound twice", 3, 3)


def test_unknown_op():
    e = error(program(f"%r = frobnicate : {S}"))
    assert e.message == "unknown op `frobnicate`" and e.span.col == 8


def test_syntax_error_says_what_it_found_and_wanted():
    e = error(program(f"%r = box x=[0, : {S}"))
    assert (e.message, e.span.line, e.span.col) == (
        "malformed IR: unexpected ':'; expected one of '-', a number", 2, 18)


def test_syntax_error_at_the_end_and_on_a_stray_character():
    e = error(f"spec @s logic=ltl backend=hj {{\n  %r = universe : {S}\n")
    assert (e.message, e.span.line, e.span.col) == (
        "malformed IR: unexpected end of the IR; expected one of 'return', a value (%name)",
        3, 1)
    e = error(program(f"%r = universe : {S} ?"))
    assert (e.message, e.span.line, e.span.col) == (
        "malformed IR: unexpected character '?'; expected one of 'return', a value (%name)",
        2, 38)


def test_wrong_arity_is_a_verifier_error():
    e = error(program(f"%b = box x=[0, 1] : {S}", f"%r = intersect %b : {S}"))
    assert e.message == "invalid IR: intersect takes at least 2 operands, got 1"


def test_wrong_kind_is_a_verifier_error():
    e = error(program(f"%b = box x=[0, 1] : {S}", f"%r = always_d %b : {S}"))
    assert e.message == "invalid IR: %r should be temporal"


def test_wrong_time_dependence_is_a_verifier_error():
    e = error(program(f"%r = halfspace x - t <= 1 : {S}"))
    assert e.message == "invalid IR: %r depends on time t, its type says otherwise"


def test_bad_attributes():
    e = error(program(f"%r = halfspace x <= v : {S}"))
    assert e.message == "bad attributes for halfspace"
    e = error(program(f"%b = box x=[0, 1] : {S}", f"%r = pre %b : {T}"))
    assert e.message == "pre needs its attributes (strong)"


def test_unknown_type_field():
    e = error(program("%r = universe : set<exact, sometimes>"))
    assert e.message == "unknown type field `sometimes`"


def test_undefined_root():
    e = error(program(f"%b = universe : {S}", root="%zz"))
    assert e.message == "%zz is used before it is defined"


def test_later_block_may_use_earlier_values():
    later = "spec @t logic=ltl backend=hj {\n  %g = always_d %r : set<exact, temporal>\n"
    text = program(f"%r = universe : {S}") + later + "  return %g\n}\n"
    verify(parse_program(text))


def test_comments_are_ignored():
    verify(parse_program("// a comment\n" + program(f"%r = universe : {S}  // trailing")))
