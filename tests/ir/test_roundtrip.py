"""print -> parse gives an equal program, for random well-typed programs."""

from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.frontend import ast as A
from pyspect_compiler.ir.affine import Affine, Chain, Interval
from pyspect_compiler.ir.approx import Approx
from pyspect_compiler.ir.builder import Builder
from pyspect_compiler.ir.level import is_expr, predicate_term
from pyspect_compiler.ir.ops import OPS
from pyspect_compiler.ir.parser import parse_program
from pyspect_compiler.ir.printer import format_program
from pyspect_compiler.ir.typing import TypingContext
from pyspect_compiler.ir.verifier import verify

from .spec_helpers import assert_round_trip

NAMES = ("x", "v", "θ", "ψ_1", "t")
numbers = st.one_of(st.integers(-100, 100).map(float),
                    st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False))
nonzero = numbers.filter(lambda c: c != 0)
coeffs = st.lists(st.tuples(st.sampled_from(NAMES), nonzero), min_size=1, max_size=3,
                  unique_by=lambda vc: vc[0]).map(tuple)
affines = st.builds(Affine, coeffs, numbers)
predicates = st.one_of(
    st.builds(lambda e, a, b: Interval(e, min(a, b), max(a, b)), affines, numbers, numbers),
    st.integers(1, 3).flatmap(lambda n: st.builds(
        Chain, st.lists(affines, min_size=n + 1, max_size=n + 1).map(tuple),
        st.lists(st.sampled_from(["<", "<=", ">", ">="]), min_size=n, max_size=n).map(tuple))))
def expressions(depth: int = 2):
    """Resolved nonlinear expressions (every subtree has a variable, as resolution leaves)."""
    leaves = st.sampled_from([A.Var(n, "time" if n == "t" else "state") for n in NAMES])
    if depth == 0:
        return leaves
    sub = expressions(depth - 1)
    return st.one_of(
        leaves,
        st.builds(A.BinOp, st.sampled_from(["+", "-", "*", "/"]), sub,
                  st.one_of(sub, numbers.map(A.Num))),
        st.builds(lambda e, n: A.BinOp("^", e, A.Num(float(n))), sub, st.integers(2, 3)),
        st.builds(lambda f, e: A.Call(f, (e,)), st.sampled_from(["sqrt", "abs", "cos"]), sub),
        st.builds(A.Neg, sub))


# a term stays an expression only when it is not affine (the builder keeps affine forms)
nonlinear_chains = st.builds(lambda e, op, c: Chain((e, Affine((), c)), (op,)),
                             expressions().filter(lambda e: is_expr(predicate_term(e))),
                             st.sampled_from(["<", "<=", ">", ">="]), numbers)
bounds = st.lists(st.tuples(st.sampled_from(NAMES[:3]), numbers, numbers), max_size=3,
                  unique_by=lambda b: b[0]).map(
    lambda bs: tuple((n, min(a, b), max(a, b)) for n, a, b in bs))
# attribute values of the ops with operands, by kind (X's strong, a window, a span)
INNER_ATTRS = {
    "bool": st.booleans(),
    "float": numbers.map(abs),
    "interval": st.tuples(numbers, numbers).map(lambda ab: (min(ab), max(ab))),
}
LEAF_ATTRS = {
    "box": bounds.map(lambda b: (("bounds", b),)),
    "halfspace": st.builds(lambda c, b: (("coeffs", c), ("bound", b)), coeffs, numbers),
    "prop": st.one_of(predicates, nonlinear_chains).map(lambda p: (("pred", p),)),
    "level": expressions().map(lambda e: (("expr", e),)),
    "universe": st.just(()), "empty": st.just(()), "true": st.just(()), "false": st.just(()),
}
INNER = [name for name, op in OPS.items() if op.operands]
contexts = st.builds(TypingContext, st.just("test"),
                     st.dictionaries(st.sampled_from(list(OPS)),
                                     st.sampled_from([Approx.EXACT, Approx.UNDER, Approx.OVER])),
                     st.booleans(), st.booleans())


@st.composite
def programs(draw):
    b = Builder(draw(contexts))
    values = []
    for k in range(draw(st.integers(1, 3))):
        b.begin_block(f"s{k}", draw(st.sampled_from(["ltl", "ltl_ct"])), "test")
        for _ in range(draw(st.integers(1, 8))):
            if not values or draw(st.booleans()):
                op = draw(st.sampled_from(sorted(LEAF_ATTRS)))
                hint = draw(st.sampled_from([None, "p", "goal", "φ_0"]))
                values.append(b.emit(op, (), draw(LEAF_ATTRS[op]), hint=hint))
                continue
            op = draw(st.sampled_from(INNER))
            n = draw(st.integers(2, 4)) if OPS[op].nary else len(OPS[op].operands)
            operands = tuple(draw(st.sampled_from(values)) for _ in range(n))
            attrs = tuple((key, draw(INNER_ATTRS[kind])) for key, kind in OPS[op].attrs)
            values.append(b.emit(op, operands, attrs))
        b.end_block(draw(st.sampled_from(values)))
    return b.program()


@settings(max_examples=60, deadline=None)
@given(programs())
def test_print_parse_round_trip(program):
    verify(program)
    assert_round_trip(program)


@settings(max_examples=30, deadline=None)
@given(programs())
def test_printing_is_a_fixed_point(program):
    text = format_program(program)
    assert format_program(parse_program(text)) == text
