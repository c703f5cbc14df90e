"""The paper's results and pyspect's mistakes (docs/semantics.md, "Type rules"), from spec text.

pyspect accepts `(F p) U q` and `G (p -> F q)` and rejects `F (p & q)`; we
must get all of them right, each with its reason.
"""

import pytest

from pyspect_compiler.ir.approx import Approx

from .spec_helpers import compile_formulas, ops_of

E, U, O, X = Approx.EXACT, Approx.UNDER, Approx.OVER, Approx.INVALID


def verdict(backend, formula, **kw):
    compiled = compile_formulas(backend, s=formula, **kw)
    accepted, reasons = compiled.accepted["s"]
    return accepted, compiled.roots["s"][1].approx, " | ".join(reasons), compiled


@pytest.mark.parametrize(("backend", "approx"), [("hj", U), ("hz", E)])
def test_always_p_is_accepted(backend, approx):
    accepted, root, _, _ = verdict(backend, "G p")
    assert accepted and root is approx


@pytest.mark.parametrize(("backend", "approx"), [("hj", U), ("hz", E)])
def test_always_eventually_p_is_accepted_with_tubes(backend, approx):
    accepted, root, _, _ = verdict(backend, "G F p")
    assert accepted and root is approx


def test_always_eventually_p_is_rejected_on_hz_without_tubes():
    accepted, root, _, compiled = verdict("hz", "G F p", options={"tubes": False})
    assert not accepted and root is O
    error = compiled.verdicts["s"].error
    assert error.message == ("spec `s` is rejected for hz: %2 = always_d %1 :"
                             " set<over, temporal, tube=invalid> is not a certificate")
    rendered = error.render().splitlines()
    assert rendered[1:3] == ["    spec s = G F p;", "             ^~~~~"]  # the G of the spec
    assert (error.span.line, error.span.col) == (12, 10)
    assert error.notes[0] == ("because the constraint %1 is final-forcing: the set has its"
                              " direction (over); %1 is read as a tube, which its one set"
                              " computed over a fresh horizon (tubes = false) only"
                              " over-approximates")
    assert "input %1 = until_d %p, %0 : set<exact, temporal, tube=over>" in error.notes
    assert error.hint.startswith("pass --allow-over")


def test_always_p_is_still_accepted_on_hz_without_tubes():
    accepted, root, _, _ = verdict("hz", "G p", options={"tubes": False})
    assert accepted and root is E


def test_next_is_rejected_on_hj_for_lack_of_pre():
    accepted, root, reasons, compiled = verdict("hj", "X p")
    assert not accepted and root is X
    assert "tl.next" in compiled.verdicts["s"].error.message
    assert "X (next) is not in ltl_ct, hj's logic: hj has no pre" in reasons


def test_next_in_ltl_is_rejected_on_hj_by_its_capabilities():
    accepted, _, reasons, compiled = verdict("hj", "X p", logic="ltl")
    assert not accepted and "pre" in ops_of(compiled.ir)
    assert "the hj backend does not implement pre" in reasons


@pytest.mark.parametrize(("backend", "approx"), [("hj", U), ("hz", E)])
def test_eventually_of_a_conjunction_is_accepted(backend, approx):
    accepted, root, _, _ = verdict(backend, "F (p & q)")  # static ∧ static is exact
    assert accepted and root is approx


@pytest.mark.parametrize(("backend", "root_approx"), [("hj", X), ("hz", O)])
def test_until_with_a_temporal_constraint_is_rejected(backend, root_approx):
    accepted, root, reasons, compiled = verdict(backend, "(F p) U q")
    assert not accepted and root is root_approx
    assert "the constraint %1 is temporal: the trace may leave its promise unkept" in reasons
    assert compiled.verdicts["s"].error.span.col == 16  # the U


@pytest.mark.parametrize(("backend", "root_approx"), [("hj", X), ("hz", O)])
def test_always_implies_eventually_is_rejected(backend, root_approx):
    accepted, root, reasons, _ = verdict(backend, "G (p -> F q)")
    assert not accepted and root is root_approx
    assert "is temporal and not final-forcing: the trace can keep postponing it" in reasons


@pytest.mark.parametrize(("backend", "root_approx"), [("hj", X), ("hz", O)])
def test_conjunction_of_eventualities_is_rejected(backend, root_approx):
    accepted, root, reasons, compiled = verdict(backend, "F p & F q")
    assert not accepted and root is root_approx
    assert "intersection of the temporal sets %1, %2 is over (∃u(A∧B) ⊆ ∃uA ∩ ∃uB)" in reasons
    assert compiled.verdicts["s"].error.span.col == 14  # the &


@pytest.mark.parametrize("backend", ["hj", "hz"])
def test_conjunction_of_always_is_accepted_thanks_to_simplify(backend):
    accepted, _, _, compiled = verdict(backend, "G p & G q")
    assert accepted and ops_of(compiled.ir).count("intersect") == 1
    no_simplify = "nnf,desugar,lower-logic,lower-predicates,cse,dce"
    accepted, _, reasons, _ = verdict(backend, "G p & G q", passes=no_simplify)
    assert not accepted and "intersection of the temporal sets" in reasons


@pytest.mark.parametrize("backend", ["hj", "hz"])
def test_disjunction_of_eventualities_is_accepted_thanks_to_simplify(backend):
    accepted, _, _, compiled = verdict(backend, "F p | F q")
    reach = "reach" if backend == "hj" else "until_d"
    assert accepted and ops_of(compiled.ir).count(reach) == 1


def test_disjunction_of_eventualities_inside_always_stays_final_forcing():
    accepted, root, _, _ = verdict("hz", "G (F p | F q)")
    assert accepted and root is E


def test_cse_one_reach_for_a_repeated_eventuality():
    compiled = compile_formulas("hj", s="F p | F p")
    assert ops_of(compiled.ir).count("reach") == 1
    no_simplify = "nnf,desugar,lower-logic,lower-predicates,cse,dce"
    compiled = compile_formulas("hj", passes=no_simplify, s="F p | F p")
    assert ops_of(compiled.ir).count("reach") == 1  # CSE alone merges the two


def test_always_p_on_hz_builds_p_once_across_specs():
    compiled = compile_formulas("hz", safe="G p", recur="G F p")
    assert ops_of(compiled.ir).count("box") == 1
    assert compiled.text().count("box x=[-50, 50]") == 1


def test_disturbance_makes_union_of_tubes_under_on_hj():
    accepted, root, _, compiled = verdict("hj", "F p | G q", disturbance=True)
    assert accepted and root is U
    (union,) = [i for i in compiled.stages["lowered"].instrs() if i.op == "union"]
    assert union.result.type.approx is E  # ideal typing knows no disturbance
    (union,) = [i for i in compiled.ir.instrs() if i.op == "union"]
    assert union.result.type.approx is U


def test_hz_rejects_a_system_with_a_disturbance():
    accepted, _, reasons, compiled = verdict("hz", "G p", disturbance=True)
    assert not accepted
    assert reasons.startswith("the hz backend does not support disturbances yet"
                              " (system `vehicle` declares disturbance `w`)")
    assert compiled.verdicts["s"].error.span.line == 6


def test_reduction_under_makes_hz_under():
    accepted, root, _, _ = verdict("hz", "G F p", options={"reduction": "under"})
    assert accepted and root is U
