"""Logic-fragment lowering, predicate lowering, CSE and DCE, from spec text."""

from ir.spec_helpers import body, compile_formulas, ops_of

LOWER = "nnf,desugar,simplify,lower-logic,lower-predicates,cse,dce"


def test_ltl_ct_until_is_reach_and_always_is_rci():
    c = compile_formulas("hj", s="G (p U q)")
    assert body(c, "lowered").splitlines()[-2:] == [
        "%0 = reach %q, %p : set<exact, temporal>", "%1 = rci %0 : set<exact, temporal>"]


def test_ltl_next_until_always():
    c = compile_formulas("hz", s="X p & (p U q) & G q")
    assert sorted(set(ops_of(c.ir))) == ["always_d", "box", "intersect", "pre", "until_d"]
    assert "pre %p strong=true" in c.text()


def test_weak_next_lowers_to_weak_pre():
    c = compile_formulas("hz", s="!X p")
    assert "= pre %2 strong=false : set<exact, temporal>" in c.text()


def test_eventually_lowers_to_reach_with_universe_constraint():
    c = compile_formulas("hj", s="F p")
    assert body(c, "lowered") == ("%p = box x=[-50, 50] : set<exact, static>\n"
                                  "%0 = universe : set<exact, static>\n"
                                  "%1 = reach %p, %0 : set<exact, temporal>")


def test_lowering_pass_leaves_other_logics_alone():
    c = compile_formulas("hj", passes="nnf,desugar,lower-ltl,lower-predicates", s="G p")
    assert "tl.always" in c.text("lowered")
    assert not c.accepted["s"][0]
    assert "tl.always is a logic-level op that no pass lowered" in c.accepted["s"][1][1]


def test_box_predicate():
    c = compile_formulas("hj", s="p")
    assert body(c) == "%p = box x=[-50, 50] : set<exact, static>"


def test_affine_predicate_is_a_halfspace():
    c = compile_formulas("hj", s="r")
    assert body(c) == "%r = halfspace x - v <= 10 : set<exact, static>"


def test_chain_is_an_intersection_of_halfspaces_and_strict_is_closed():
    c = compile_formulas("hj", s="{0 <= x - 16*t < 40}")
    assert body(c) == ("%0 = halfspace -x + 16*t <= 0 : set<exact, static, varying>\n"
                       "%1 = halfspace x - 16*t <= 40 : set<exact, static, varying>\n"
                       "%2 = intersect %0, %1 : set<exact, static, varying>")


def test_two_sided_chain_on_one_state_is_a_box():
    c = compile_formulas("hj", s="{-2 <= v <= 3}")
    assert body(c) == "%0 = box v=[-2, 3] : set<exact, static>"


def test_complement_of_a_box_is_the_union_of_its_outer_halfspaces():
    c = compile_formulas("hj", s="!p")
    assert body(c) == ("%0 = halfspace x <= -50 : set<exact, static>\n"
                       "%1 = halfspace -x <= -50 : set<exact, static>\n"
                       "%2 = union %0, %1 : set<exact, static>")
    assert "complement" not in ops_of(c.ir)


def test_complement_of_a_halfspace_and_of_a_conjunction():
    c = compile_formulas("hj", s="!r")
    assert body(c) == "%0 = halfspace -x + v <= -10 : set<exact, static>"
    c = compile_formulas("hj", s="!(p & q)")
    assert ops_of(c.ir) == ["halfspace"] * 4 + ["union"]


def test_constant_comparisons_fold():
    c = compile_formulas("hj", s="{0 <= 1} & p")
    assert ops_of(c.ir) == ["box"]
    c = compile_formulas("hj", s="{x - x <= -1}")  # the front end folds plain constants
    assert ops_of(c.ir) == ["empty"]


def test_true_and_false_lower_to_universe_and_empty():
    assert ops_of(compile_formulas("hj", s="true").ir) == ["universe"]
    assert ops_of(compile_formulas("hj", s="false").ir) == ["empty"]


def test_cse_shares_across_specs_and_dce_drops_dead_code():
    c = compile_formulas("hj", a="F p", b="G F p")
    assert ops_of(c.ir) == ["box", "universe", "reach", "rci"]
    assert c.ir.blocks[1].instrs[0].operands[0] == c.ir.blocks[0].root


def test_without_simplify_or_cse_work_is_repeated():
    # simplify hash-conses: G p & G p is G p; without it and CSE, G p is built twice
    c = compile_formulas("hj", passes="nnf,simplify,lower-logic", s="G p & G p")
    assert ops_of(c.ir).count("rci") == 1 and len(c.ir) == 2
    c = compile_formulas("hj", passes="nnf,lower-logic,lower-predicates", s="G p & G p")
    assert ops_of(c.ir).count("rci") == 2  # no simplify, no cse: computed twice
    c = compile_formulas("hj", passes="nnf,lower-logic,lower-predicates,cse", s="G p & G p")
    assert ops_of(c.ir) == ["box", "rci", "intersect"]


def test_spans_point_at_the_spec_text():
    c = compile_formulas("hj", s="p U q")
    reach = next(i for i in c.ir.instrs() if i.op == "reach")
    assert (reach.span.line, reach.span.col) == (12, 12)
