"""Every operator on hand-made discrete traces, with its first failing time and subformula.

Words: one token per sample (see traces.py): `p`, `q`, `pq`, `-` (neither),
`o` (outside the box). Expected: True (satisfied) or (time, subformula).
"""

from __future__ import annotations

import pytest

from .traces import check

CASES = [
    # G: every sample, the box included
    ("G p", "p p p", True),
    ("G p", "p - p", (1, "p")),
    ("G p", "p p -", (2, "p")),
    ("G p", "p o p", (1, "p")),                 # leaving the box falsifies G
    ("G true", "- - o", (2, "true")),
    # F: until the target, in the box on the way; the last sample counts
    ("F p", "- - p", True),
    ("F p", "p - -", True),
    ("F p", "- - -", (2, "F p")),               # never reached: the horizon
    ("F p", "- o p", (1, "F p")),               # left the box before reaching p
    ("F p", "- - o", (2, "F p")),               # `o` has a >= 1, but outside the box
    # U: psi at some k', phi before it (not at k')
    ("p U q", "p p q", True),
    ("p U q", "p p pq", True),
    ("p U q", "q -", True),
    ("p U q", "p p p", (2, "p U q")),           # psi never came
    ("p U q", "p - q", (1, "p")),               # phi broke first
    ("p U q", "p o q", (1, "p")),
    ("p U q", "p oq", (1, "p")),                # q's inequality holds, outside the box
    # R: q up to and including the release by p & q; G q without one
    ("p R q", "q q q", True),
    ("p R q", "q pq -", True),
    ("p R q", "pq - -", True),
    ("p R q", "q - pq", (1, "q")),
    ("p R q", "q q -", (2, "q")),               # q fails at the horizon, never released
    ("p R q", "p q q", (0, "q")),               # p alone does not release
    # W: like U, but phi forever also satisfies
    ("p W q", "p p p", True),
    ("p W q", "p q -", True),
    ("p W q", "p - -", (1, "p")),
    ("p W q", "p p o", (2, "p")),
    # X: strong next, false at the last step
    ("X p", "- p", True),
    ("X p", "p -", (1, "p")),
    ("X X p", "p p", (1, "X p")),               # the inner X has no next step
    ("X p", "o p", (0, "X p")),                 # X needs the box now
    ("p & X q", "p -", (1, "q")),
    # !X: the weak next of !p, true at the last step
    ("!X p", "- -", True),
    ("!X X p", "- p", True),
    ("!X p", "- p", (1, "!p")),
    ("!X p", "o -", (0, "!X p")),
    # ->, <->
    ("p -> F q", "- - -", True),
    ("p -> F q", "p - q", True),
    ("p -> F q", "p - -", (2, "F q")),          # lost when F q runs out, not when p held
    ("G (p -> X q)", "p q p q p", (4, "p -> X q")),  # X q ends with the trace
    ("p <-> q", "pq pq", True),
    ("p <-> q", "- -", True),
    ("p <-> q", "p p", (0, "p <-> q")),           # both sides lost at once: the <-> itself
    ("G p <-> F q", "p - -", True),          # both false
    ("G p <-> F q", "p pq -", (2, "p")),        # F q holds, so G p must: fails at 2
    # &, |: the first failing conjunct; the last failing disjunct
    ("G p & F q", "p p p", (2, "F q")),
    ("G p & F q", "p - -", (1, "p")),
    ("F q & G p", "p - -", (1, "p")),
    ("G p | G q", "pq p -", (2, "p")),
    ("G p | G q", "pq q -", (2, "q")),
    ("G p | G q", "pq - -", (1, "G p | G q")),
    ("p | q", "- -", (0, "p | q")),
    # the time is when the failure is decided, whatever follows
    ("p U G true", "- o", (1, "p U G true")),   # p failed at 0, but G true might have held
    ("p U X q", "- - q", (1, "p U X q")),       # ... until q fails at 1
    ("p U X q", "- q -", True),
    ("G F p", "- - -", (2, "F p")),
    ("G (F q | X p)", "- - - -", (3, "F q")),   # decided at 3 from every sample: the first
    ("(p & X X q) U q", "p q - -", (2, "q")),   # only p's failure at 0 is a witness: q came at 1
    ("G (p | X X q)", "p - - -", (3, "q")),     # at 1: !p, and q fails at 3
    # !: dualities with the box as universe, not the Boolean complement of traces
    ("!G p", "p - p", True),
    ("!G p", "p p p", (2, "!G p")),
    ("!G p", "p o p", (1, "!G p")),             # leaving the box is not `F !p`
    ("!F p", "- - -", True),
    ("!F p", "- p -", (1, "!p")),
    ("!F p", "- o -", (1, "!p")),
    ("!(p U q)", "p p p", True),                # !p R !q: !q throughout
    ("!(p U q)", "p - q", True),                # released by !p & !q at 1
    ("!(p U q)", "p q -", (1, "!q")),
    ("!(p R q)", "q - -", True),                # !p U !q
    ("!(p R q)", "q q q", (2, "!(p R q)")),
    ("!(p W q)", "p - -", True),                # !q U (!p & !q)
    ("!(p W q)", "p p p", (2, "!(p W q)")),
    ("!(p W q)", "p q -", (1, "!q")),
    ("!(p | q)", "- p", True),
    ("!(p | q)", "p -", (0, "!p")),
    ("!(p & q)", "pq pq", (0, "!(p & q)")),
    ("!!G p", "p -", (1, "p")),
    ("!(p -> q)", "p -", True),
    ("!(p -> q)", "q q", (0, "p")),
    ("!(p <-> q)", "p -", True),
    ("!(p <-> q)", "pq pq", (0, "!(p <-> q)")),
    ("!(!p | q)", "- -", (0, "p")),             # a cancelled `!` names its operand
    ("false", "p p", (0, "false")),
    ("!false", "- -", True),
    ("!false", "o -", (0, "!false")),             # the complement of false is the box
    ("!true", "p p", (0, "!true")),
    ("{a in [0, 10]} U q", "p o", (1, "{a in [0, 10]}")),
]


@pytest.mark.parametrize(("formula", "word", "expected"), CASES,
                         ids=[f"{f} on {w}" for f, w, _ in CASES])
def test_operator_on_trace(formula: str, word: str, expected) -> None:
    verdict = check(formula, word)
    if expected is True:
        assert verdict.satisfied and verdict.time is None and verdict.subformula is None
        return
    assert not verdict.satisfied
    assert (verdict.time, verdict.subformula) == expected


def text_at(span) -> str:
    return span.source_line()[span.col - 1:span.end_col - 1]


def test_the_span_is_the_failing_subformula_in_the_file() -> None:
    verdict = check("F (q U p) & G p", "p - p")
    line = verdict.span.source_line()
    assert (verdict.time, verdict.subformula) == (1, "p")
    assert line == "spec s = F (q U p) & G p;"
    assert verdict.span.col == line.index("G p") + 3  # the p of G p, not the one in q U p
    assert text_at(verdict.span) == "p"


def test_a_failing_until_spans_its_whole_text() -> None:
    verdict = check("G p & (q U p)", "- - -")
    assert (verdict.time, verdict.subformula) == (0, "p")
    verdict = check("p | G (q U p)", "q q q")
    assert (verdict.time, verdict.subformula) == (2, "q U p")
    assert text_at(verdict.span) == "q U p"


def test_a_negated_predicate_reached_through_an_operator_has_the_span_of_the_predicate() -> None:
    verdict = check("!(q | p)", "p -")
    assert verdict.subformula == "!p"
    assert text_at(verdict.span) == "p"
    assert verdict.span.col == verdict.span.source_line().index("p)") + 1
