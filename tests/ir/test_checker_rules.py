"""One test per row of the table in docs/semantics.md, "Type rules", on hand-written IR.

Each program is typed from scratch by the checker under a context: the
backend's inherent direction per op, a disturbance flag, tubes.
"""

import pytest

from pyspect_compiler.ir.approx import Approx
from pyspect_compiler.ir.checker import check, retype
from pyspect_compiler.ir.parser import parse_program
from pyspect_compiler.ir.typing import TypingContext, Unsupported

E, U, O, X = Approx.EXACT, Approx.UNDER, Approx.OVER, Approx.INVALID
S, T = "set<exact, static>", "set<exact, temporal>"  # types as written; the checker re-derives


def typed(body: str, directions=None, disturbance=False, tubes=True, logic="ltl"):
    """Types of every value of a one-spec program under the given context."""
    text = f"spec @s logic={logic} backend=test {{\n{body}\n  return %r\n}}\n"
    ctx = TypingContext("test", directions or {}, disturbance, tubes)
    program, _ = retype(parse_program(text), ctx)
    return {i.result.name: i.result.type for i in program.instrs()}


LEAVES = f"""
  %b = box x=[0, 1] : {S}
  %h = halfspace x - v <= 2 : {S}
  %u = universe : {S}
  %e = empty : {S}
  %p = prop x in [0, 1] : {S}
  %r = union %b, %h, %u, %e, %p : {S}"""


def test_row_leaves_are_exact():
    types = typed(LEAVES)
    assert {n: t.approx for n, t in types.items()} == dict.fromkeys("bhuepr", E)
    assert all(not t.temporal for t in types.values())


def test_row_complement_of_a_static_set_is_exact():
    types = typed(f"  %b = box x=[0, 1] : {S}\n  %r = complement %b : {S}")
    assert types["r"].approx is E and types["r"].kind == "static"


def test_row_complement_flips_under_and_over():
    # an under-approximated static input (a backend whose box is under) becomes over
    types = typed(f"  %b = box x=[0, 1] : {S}\n  %r = complement %b : {S}", {"box": U})
    assert types["b"].approx is U and types["r"].approx is O


def test_row_complement_of_a_temporal_set_is_rejected():
    text = (f"spec @s logic=ltl backend=test {{\n  %b = box x=[0, 1] : {S}\n"
            f"  %a = always_d %b : {T}\n  %r = complement %a : {T}\n  return %r\n}}\n")
    program, verdicts = check(parse_program(text), TypingContext("test"))
    assert program.roots()["s"].type.approx is X
    error = verdicts["s"].error
    assert "complement of the temporal set %a is not computable" in " ".join(error.notes)
    assert "nnf" in " ".join(error.notes)


INTERSECT = f"""
  %b = box x=[0, 1] : {S}
  %c = box v=[0, 1] : {S}
  %f = until_d %b, %c : {T}
  %g = always_d %c : {T}
  %st = intersect %b, %c : {S}
  %sf = intersect %b, %f : {T}
  %ff = intersect %f, %g : {T}
  %r = intersect %b, %c, %f, %g : {T}"""


def test_row_intersect_static_and_static_is_exact():
    assert typed(INTERSECT)["st"].approx is E


def test_row_intersect_static_and_temporal_is_exact():
    assert typed(INTERSECT)["sf"].approx is E


def test_row_intersect_temporal_and_temporal_is_over():
    types = typed(INTERSECT)
    assert types["ff"].approx is O
    assert types["r"].approx is O  # n-ary: two of four temporal


def test_row_intersect_joins_inputs_under_with_over_is_invalid():
    # under-approximated dynamic ops: one temporal input keeps under, two give under ⊕ over
    types = typed(INTERSECT, {"until_d": U, "always_d": U})
    assert types["sf"].approx is U
    assert types["ff"].approx is X


UNION = f"""
  %b = box x=[0, 1] : {S}
  %c = box v=[0, 1] : {S}
  %f = until_d %b, %c : {T}
  %g = always_d %c : {T}
  %one = union %b, %f : {T}
  %r = union %f, %g : {T}"""


def test_row_union_joins_inputs():
    types = typed(UNION, {"until_d": U})
    assert types["one"].approx is U and types["r"].approx is U
    assert typed(UNION)["r"].approx is E


def test_row_union_of_temporal_sets_under_a_disturbance_is_under():
    types = typed(UNION, disturbance=True)
    assert types["r"].approx is U
    assert types["one"].approx is E  # one temporal input: no hedging lost


def test_row_union_under_disturbance_with_an_over_input_is_invalid():
    assert typed(UNION, {"always_d": O}, disturbance=True)["r"].approx is X


REACH = f"""
  %b = box x=[0, 1] : {S}
  %c = box v=[0, 1] : {S}
  %f = until_d %b, %c : {T}
  %stat = until_d %b, %c : {T}
  %ttar = until_d %f, %c : {T}
  %r = until_d %b, %f : {T}"""


@pytest.mark.parametrize("op", ["until_d", "reach"])
def test_row_reach_with_static_constraint_joins_backend_target_constraint(op):
    body = REACH.replace("until_d", op)
    assert typed(body, {op: U})["stat"].approx is U
    assert typed(body)["stat"].approx is E
    assert typed(body, {op: U})["ttar"].approx is U  # temporal target, no disturbance


@pytest.mark.parametrize("op", ["until_d", "reach"])
def test_row_reach_with_temporal_constraint_is_over(op):
    body = REACH.replace("until_d", op)
    assert typed(body)["r"].approx is O
    assert typed(body, {op: U})["r"].approx is X


@pytest.mark.parametrize("op", ["until_d", "reach"])
def test_row_reach_over_temporal_target_under_disturbance_is_under(op):
    body = REACH.replace("until_d", op)
    types = typed(body, disturbance=True)
    assert types["ttar"].approx is U
    assert types["stat"].approx is E


INVARIANT = f"""
  %b = box x=[0, 1] : {S}
  %c = box v=[0, 1] : {S}
  %f = until_d %b, %c : {T}
  %ff = union %b, %f : {T}
  %stat = always_d %c : {T}
  %forcing = always_d %f : {T}
  %forcing2 = always_d %stat : {T}
  %r = always_d %ff : {T}"""


@pytest.mark.parametrize("op", ["always_d", "rci"])
def test_row_invariant_of_a_static_set_has_the_backend_direction(op):
    body = INVARIANT.replace("always_d", op)
    assert typed(body, {op: U})["stat"].approx is U
    assert typed(body)["stat"].approx is E


@pytest.mark.parametrize("op", ["always_d", "rci"])
def test_row_invariant_of_a_final_forcing_set_joins_it(op):
    body = INVARIANT.replace("always_d", op)
    assert typed(body)["forcing"].approx is E  # G F b, G (c U b): exact constructions
    assert typed(body)["forcing2"].approx is E  # G G c
    assert typed(body, {op: U, "until_d": U})["forcing"].approx is U


@pytest.mark.parametrize("op", ["always_d", "rci"])
def test_row_invariant_of_a_temporal_non_forcing_set_is_over(op):
    body = INVARIANT.replace("always_d", op)
    assert typed(body)["r"].approx is O  # G (b | F b)-shaped: a union is not final-forcing
    assert typed(body, {op: U})["r"].approx is X


def test_row_pre_joins_backend_and_target():
    body = f"  %b = box x=[0, 1] : {S}\n  %r = pre %b strong=true : {T}"
    assert typed(body)["r"].approx is E
    assert typed(body, {"pre": U})["r"].approx is U
    over = (f"  %b = box x=[0, 1] : {S}\n  %o = complement %b : {S}\n"
            f"  %r = pre %o strong=false : {T}")
    assert typed(over, {"box": U, "pre": U})["r"].approx is X  # under pre of an over target


TUBES = f"""
  %b = box x=[0, 1] : {S}
  %u = universe : {S}
  %g = always_d %b : {T}
  %f = until_d %b, %u : {T}
  %x = pre %b strong=true : {T}
  %w = pre %b strong=false : {T}
  %gf = always_d %f : {T}
  %gg = always_d %g : {T}
  %r = intersect %b, %f : {T}"""


def test_tubes_false_one_set_stands_for_its_tube():
    types = typed(TUBES, tubes=False)
    assert types["g"].approx is E and types["g"].tube is U  # a longer G is stronger
    assert types["f"].approx is E and types["f"].tube is O  # more time for F and U
    assert types["x"].tube is O  # a strong next cannot be false at the last step
    assert types["w"].tube is U
    assert types["gf"].approx is O  # G F p: the paper's rejection on hz
    assert types["gg"].approx is U
    assert types["r"].approx is E and types["r"].tube is O  # set ops carry the tube along


def test_tubes_true_tubes_are_the_sets():
    types = typed(TUBES)
    assert all(t.tube is None for t in types.values())
    assert types["gf"].approx is E


def test_unsupported_op_is_invalid_with_the_backend_reason():
    body = f"  %b = box x=[0, 1] : {S}\n  %r = pre %b strong=true : {T}"
    types = typed(body, {"pre": Unsupported("no predecessor here")})
    assert types["r"].approx is X


def test_time_dependence_is_inferred():
    body = f"  %h = halfspace x - 16*t <= 40 : {S}\n  %c = box x=[0, 1] : {S}\n" \
           f"  %r = until_d %c, %h : {T}"
    types = typed(body)
    assert types["h"].varying and not types["c"].varying and types["r"].varying


ROOT = f"""spec @s logic=ltl backend=test {{
  %b = box x=[0, 1] : {S}
  %c = box v=[0, 1] : {S}
  %f = until_d %b, %c : {T}
  %r = until_d %b, %f : {T}
  return %r
}}
"""


def test_root_over_is_rejected_unless_allow_over():
    _, verdicts = check(parse_program(ROOT), TypingContext("test"))
    assert not verdicts["s"].accepted
    _, verdicts = check(parse_program(ROOT), TypingContext("test"), allow_over=True)
    assert verdicts["s"].accepted and "--allow-over" in verdicts["s"].warning


def test_root_invalid_is_rejected_even_with_allow_over():
    ctx = TypingContext("test", {"until_d": U})
    _, verdicts = check(parse_program(ROOT), ctx, allow_over=True)
    assert not verdicts["s"].accepted
    assert verdicts["s"].error.message == ("spec `s` is rejected for test: %r = until_d %b, %f"
                                           " : set<invalid, temporal> is not a certificate")
