"""Desugaring into U, G, X, &, | (docs/semantics.md, "Semantics"), keeping NNF."""

from .pass_helpers import S, T, lines, run

LEAVES = f"%a = prop x <= 1 : {S}\n%b = prop v <= 2 : {S}\n"


def desugar(formula: str) -> list[str]:
    return lines(run("desugar,dce", LEAVES + formula), props=False)


def test_eventually_is_true_until():
    assert desugar(f"%9 = tl.eventually %a : {T}") == [
        "%0 = true : set<exact, static>",
        "%1 = tl.until %0, %a : set<exact, temporal>", "return %1"]


def test_implies_is_not_or():
    assert desugar(f"%9 = tl.implies %a, %b : {S}") == [
        "%0 = tl.not %a : set<exact, static>",
        "%1 = tl.or %0, %b : set<exact, static>", "return %1"]


def test_implies_negates_a_temporal_left_side_in_nnf():
    # (a U b) -> a  =  (¬a R ¬b) | a  =  ((¬b U (¬a & ¬b)) | G ¬b) | a
    out = desugar(f"%1 = tl.until %a, %b : {T}\n%9 = tl.implies %1, %a : {T}")
    assert out == [
        "%0 = tl.not %a : set<exact, static>",
        "%1 = tl.not %b : set<exact, static>",
        "%2 = tl.and %0, %1 : set<exact, static>",
        "%3 = tl.until %1, %2 : set<exact, temporal>",
        "%4 = tl.always %1 : set<exact, temporal>",
        "%5 = tl.or %3, %4 : set<exact, temporal>",
        "%6 = tl.or %5, %a : set<exact, temporal>", "return %6"]


def test_iff():
    assert desugar(f"%9 = tl.iff %a, %b : {S}") == [
        "%0 = tl.and %a, %b : set<exact, static>",
        "%1 = tl.not %a : set<exact, static>",
        "%2 = tl.not %b : set<exact, static>",
        "%3 = tl.and %1, %2 : set<exact, static>",
        "%4 = tl.or %0, %3 : set<exact, static>", "return %4"]


def test_weak_until_is_until_or_always():
    assert desugar(f"%9 = tl.weak_until %a, %b : {T}") == [
        "%0 = tl.until %a, %b : set<exact, temporal>",
        "%1 = tl.always %a : set<exact, temporal>",
        "%2 = tl.or %0, %1 : set<exact, temporal>", "return %2"]


def test_release_is_weak_until_of_conjunction():
    # a R b = b W (a & b) = (b U (a & b)) | G b
    assert desugar(f"%9 = tl.release %a, %b : {T}") == [
        "%0 = tl.and %a, %b : set<exact, static>",
        "%1 = tl.until %b, %0 : set<exact, temporal>",
        "%2 = tl.always %b : set<exact, temporal>",
        "%3 = tl.or %1, %2 : set<exact, temporal>", "return %3"]


def test_nothing_sugared_remains():
    body = (f"%1 = tl.eventually %a : {T}\n%2 = tl.release %1, %b : {T}\n"
            f"%3 = tl.iff %2, %a : {T}\n%4 = tl.weak_until %3, %1 : {T}\n"
            f"%9 = tl.implies %4, %b : {T}")
    text = run("nnf,desugar", LEAVES + body)
    for op in ("tl.eventually", "tl.release", "tl.iff", "tl.weak_until", "tl.implies"):
        assert op not in text
    for line in text.splitlines():
        if " tl.not " in line:
            assert line.split("tl.not ")[1].split()[0] in ("%a", "%b")
