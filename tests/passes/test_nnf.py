"""NNF: negation only on predicates, by the dualities of docs/semantics.md, "Semantics"."""

import pytest

from .pass_helpers import S, T, lines, run

LEAVES = f"""
%a = prop x <= 1 : {S}
%b = prop v <= 2 : {S}
"""


def nnf(formula_lines: str) -> list[str]:
    return lines(run("nnf,dce", LEAVES + formula_lines))


@pytest.mark.parametrize(("op", "dual"), [("tl.eventually", "tl.always"),
                                          ("tl.always", "tl.eventually")])
def test_not_eventually_is_always_not(op, dual):
    out = nnf(f"%1 = {op} %a : {T}\n%9 = tl.not %1 : {T}")
    assert out == ["%a = prop x <= 1 : set<exact, static>",
                   "%0 = tl.not %a : set<exact, static>",
                   f"%1 = {dual} %0 : set<exact, temporal>", "return %1"]


def test_not_until_is_release_of_negations():
    out = nnf(f"%2 = tl.until %a, %b : {T}\n%9 = tl.not %2 : {T}")
    assert out[-2:] == ["%2 = tl.release %0, %1 : set<exact, temporal>", "return %2"]
    assert out[2:4] == ["%0 = tl.not %a : set<exact, static>",
                        "%1 = tl.not %b : set<exact, static>"]


def test_not_release_is_until_of_negations():
    out = nnf(f"%2 = tl.release %a, %b : {T}\n%9 = tl.not %2 : {T}")
    assert out[2:] == ["%0 = tl.not %a : set<exact, static>",
                       "%1 = tl.not %b : set<exact, static>",
                       "%2 = tl.until %0, %1 : set<exact, temporal>", "return %2"]


def test_not_weak_until():
    # ¬(a W b) = ¬b U (¬a & ¬b)
    out = nnf(f"%2 = tl.weak_until %a, %b : {T}\n%9 = tl.not %2 : {T}")
    text = "\n".join(out)
    na = next(line.split()[0] for line in out if line.endswith("tl.not %a : set<exact, static>"))
    nb = next(line.split()[0] for line in out if line.endswith("tl.not %b : set<exact, static>"))
    assert f"= tl.and {na}, {nb} : set<exact, static>" in text
    assert f"= tl.until {nb}, " in text


def test_not_next_is_weak_next_of_not_and_back():
    out = nnf(f"%3 = tl.next %a strong=true : {T}\n%9 = tl.not %3 : {T}")
    assert out[-2] == "%1 = tl.next %0 strong=false : set<exact, temporal>"
    out = nnf(f"%3 = tl.next %a strong=false : {T}\n%9 = tl.not %3 : {T}")
    assert out[-2] == "%1 = tl.next %0 strong=true : set<exact, temporal>"


def test_double_negation_cancels():
    out = nnf(f"%6 = tl.not %a : {S}\n%9 = tl.not %6 : {S}")
    assert out == ["%a = prop x <= 1 : set<exact, static>", "return %a"]


def test_not_implies_and_iff():
    out = nnf(f"%7 = tl.implies %a, %b : {S}\n%9 = tl.not %7 : {S}")
    assert out[-2:] == ["%1 = tl.and %a, %0 : set<exact, static>", "return %1"]
    out = nnf(f"%7 = tl.iff %a, %b : {S}\n%9 = tl.not %7 : {S}")
    text = "\n".join(out)
    assert text.count("tl.and") == 2 and text.count("tl.or") == 1 and "tl.iff" not in text


def test_not_true_is_false_and_de_morgan():
    out = nnf(f"%8 = true : {S}\n%9 = tl.not %8 : {S}")
    assert out[-2:] == ["%0 = false : set<exact, static>", "return %0"]
    out = nnf(f"%11 = tl.and %a, %b : {S}\n%9 = tl.not %11 : {S}")
    assert out[2:] == ["%0 = tl.not %a : set<exact, static>",
                       "%1 = tl.not %b : set<exact, static>",
                       "%2 = tl.or %0, %1 : set<exact, static>", "return %2"]


def test_negation_stays_only_on_predicates():
    body = (f"%1 = tl.eventually %a : {T}\n%2 = tl.until %1, %b : {T}\n"
            f"%12 = tl.always %2 : {T}\n%9 = tl.not %12 : {T}")
    out = nnf(body)
    for line in out:
        if " tl.not " in line:
            operand = line.split("tl.not ")[1].split()[0]
            assert operand in ("%a", "%b")


def test_shared_negation_is_built_once():
    body = (f"%1 = tl.eventually %a : {T}\n%4 = tl.not %1 : {T}\n%5 = tl.not %1 : {T}\n"
            f"%9 = tl.and %4, %5 : {T}")
    out = nnf(body)
    assert sum(" tl.always " in line for line in out) == 1
