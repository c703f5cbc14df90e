"""Malformed input of any kind raises CompileError, never another exception."""

from __future__ import annotations

from pathlib import Path

from hypothesis import example, given, settings
from hypothesis import strategies as st

from pyspect_compiler import CompileError, parse

REPO = Path(__file__).resolve().parents[2]
VALID = [p.read_text(encoding="utf-8") for p in sorted((REPO / "specs").glob("*.spec"))]
TOKENS = ["(", ")", "{", "}", "[", "]", ";", ",", "=", "'", "+", "-", "*", "/", "^", "<", "<=",
          "->", "<->", "&", "|", "!", "G", "F", "X", "U", "R", "W", "in", "t", "pi", "x", "p",
          "prop", "spec", "const", "system", "state", "input", "logic", "ltl_ct", "backend",
          "hj", "grid", "1", "0.5", "1e999", "\"s", "/*", "//", "\n", "é", "□", "\x00"]


def parse_or_compile_error(text: str) -> None:
    try:
        parse(text, "fuzz.spec")
    except CompileError as err:
        assert err.span.file == "fuzz.spec"
        err.render()  # rendering must not fail either


@settings(max_examples=80, deadline=None)
@given(st.text(max_size=200))
@example("(" * 5000 + "p" + ")" * 5000)
@example("spec s = " + "!" * 3000 + "p;")
def test_random_text_raises_only_compile_error(text):
    parse_or_compile_error(text)


@settings(max_examples=40, deadline=None)
@given(st.binary(max_size=200))
def test_random_bytes_raise_only_compile_error(data):
    parse_or_compile_error(data.decode("utf-8", errors="replace"))


@settings(max_examples=120, deadline=None)
@given(st.sampled_from(VALID), st.lists(st.tuples(st.integers(0, 10_000),
                                                  st.integers(0, 3), st.sampled_from(TOKENS)),
                                        min_size=1, max_size=4))
def test_mutated_valid_specs_raise_only_compile_error(spec, edits):
    text = spec
    for position, delete, token in edits:
        at = position % (len(text) + 1)
        text = text[:at] + token + text[at + delete:]
    parse_or_compile_error(text)
