"""Soundness corners found in review: each rule with the spec that shows it."""

from __future__ import annotations

import pytest

from pyspect_compiler.compiler import compile_spec
from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.ir.approx import Approx
from pyspect_compiler.ir.ops import OPS, Operand, RuleContext

from .spec_helpers import PROPS, compile_formulas, spec_text


def test_fresh_horizon_sets_of_time_varying_inputs_stand_for_no_tube():
    # tubes = false: G d over a fresh horizon is Sat_0(G d) (x >= 5 s from ITS t = 0);
    # read as the tube of F's target at step k it would need x >= 5 (t_k + s): unrelated.
    props = PROPS + "prop d = x - 5*t >= 0;\n"
    text = spec_text({"s": "F (G d)", "g": "G d"}, props=props)
    compiled = compile_spec(text, "hz", options={"tubes": False})
    accepted, reasons = compiled.accepted["s"]
    assert not accepted
    assert "it depends on t, so its one set does not stand for its tube" in " ".join(reasons)
    assert compiled.accepted["g"][0]  # at t = 0 itself G d is still exact
    with_tubes = compile_spec(text, "hz")
    assert with_tubes.accepted["s"][0]


@pytest.mark.parametrize(("pred", "op"), [("1 < 1", "empty"), ("1 <= 1", "universe"),
                                          ("2 > 2", "empty"), ("x - x < 0", "empty"),
                                          ("x - x <= 0", "universe")])
def test_constant_comparisons_fold_with_their_strictness(pred, op):
    compiled = compile_formulas("hz", s=f"{{{pred}}}")
    (instr,) = list(compiled.ir.instrs())
    assert instr.op == op


def test_negating_a_set_without_interior_is_refused_at_the_predicate():
    text = spec_text({"s": "G !z"}, props=PROPS + "prop z = x in [0, 0];\n")
    with pytest.raises(CompileError) as info:
        compile_spec(text, "hz")
    err = info.value
    assert err.message == ("cannot negate a predicate without interior: its closed complement"
                           " would be the whole state box")
    assert (err.span.line, err.span.col) == (12, 10)


def test_reach_with_both_a_temporal_constraint_and_a_disturbed_temporal_target_is_invalid():
    # over (the constraint's promise may stay unkept) joined with under (no hedging): invalid
    t = Operand("%t", Approx.EXACT, True, False)
    c = Operand("%c", Approx.EXACT, True, False)
    approx, why = OPS["until_d"].rule((t, c), {}, RuleContext(disturbance=True))
    assert approx is Approx.INVALID
    assert "the constraint %c is temporal" in why and "the target %t is temporal" in why


def test_a_rejection_points_at_its_own_spec_when_cse_shared_the_culprit():
    compiled = compile_formulas("hz", a="(F p) U q", b="r | (F p) U q")
    errors = {name: v.error for name, v in compiled.verdicts.items()}
    assert (errors["a"].span.line, errors["a"].span.col) == (12, 16)  # the U of spec a
    assert (errors["b"].span.line, errors["b"].span.col) == (13, 1)   # spec b's declaration
    assert errors["b"].notes[-1].endswith(":12:16 (computed once)")
