"""Nonlinear predicates through the CLI: `pyspect ir` shows the expression, hz rejects each
one at its own position with the reason (exit 2), an affine predicate stays affine."""

from __future__ import annotations

import pytest

from pyspect_compiler.cli import main

HEAD = """system di {
  state x in [-6, 6];
  state v in [-6, 6];
  input u in [-1, 1];
  x' = v;
  v' = u;
}
horizon 1;
"""
REASON = "hz takes affine predicates only"


def run(capsys, tmp_path, text, *argv):
    path = tmp_path / "n.spec"
    path.write_text(text)
    code = main([argv[0], str(path), *argv[1:]])
    out = capsys.readouterr()
    return code, out.out, out.out + out.err, str(path)


@pytest.mark.parametrize(("line", "col"), [
    ("prop p = x^2 + v^2 <= 25;\nspec s = G !p;", 10),
    ("prop p = (x - 3)^2/4 + v^2 <= 1;\nspec s = G !p;", 10),
    ("prop p = sqrt(x^2 + v^2) >= 2;\nspec s = G p;", 10),
    ("prop p = abs(v) <= 0.2;\nspec s = F p;", 10),
    ("prop p = x * v <= 1;\nspec s = G p;", 10),
    ("prop p = sin(x) < 0.5;\nspec s = G p;", 10),
    ("prop p = x^2 in [1, 4];\nspec s = G p;", 10),
    ("prop p = 0 <= x <= 1 & x^2 + v^2 >= 1;\nspec s = G p;", 24),
    ("spec s = G !{x^2 + v^2 <= 1};", 14),
])
def test_hz_rejects_every_nonlinear_predicate_at_its_position(capsys, tmp_path, line, col):
    code, _, err, path = run(capsys, tmp_path, HEAD + line, "check", "--backend", "hz")
    assert code == 2
    assert f"{path}:9:{col}: error: spec `s` is rejected for hz" in err
    assert REASON in err
    assert "Traceback" not in err


def test_hz_checks_the_predicate_before_the_system(capsys, tmp_path):
    """A system hz cannot step (nonlinear, here) does not hide the predicate's reason."""
    text = HEAD.replace("x' = v;", "x' = sin(v);") + "prop p = x^2 <= 1;\nspec s = G !p;"
    code, _, err, path = run(capsys, tmp_path, text, "check", "--backend", "hz")
    assert code == 2 and f"{path}:9:10: error" in err and REASON in err


def test_ir_shows_the_expression_and_affine_stays_affine(capsys, tmp_path):
    text = HEAD + "prop disk = x^2 + v^2 <= 25;\nprop half = x + v <= 1;\nspec s = G !disk & half;"
    code, out, _, _ = run(capsys, tmp_path, text, "ir", "--backend", "hj")
    assert code == 0
    assert '= level {expr = "25 - (x ^ 2 + v ^ 2)"} : set<exact, static>' in out
    assert "= halfspace x + v <= 1 : set<exact, static>" in out
    code, out, _, _ = run(capsys, tmp_path, text, "ir", "--backend", "hz", "--stage", "parsed")
    assert '%disk = prop {pred = "x ^ 2 + v ^ 2 <= 25"} : set<exact, static>' in out
    assert "%half = prop x + v <= 1 : set<exact, static>" in out


def test_hz_still_runs_affine_predicates(capsys, tmp_path):
    code, out, _, _ = run(capsys, tmp_path, HEAD + "prop p = -5 <= x + v <= 5;\nspec s = G p;",
                          "check", "--backend", "hz")
    assert code == 0 and "accepted" in out
