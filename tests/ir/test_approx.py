"""The approximation algebra of docs/semantics.md ("Type rules"): join and flip."""

import itertools

import pytest

from pyspect_compiler.ir.approx import Approx, flip, join
from pyspect_compiler.ir.types import SetType

E, U, O, X = Approx.EXACT, Approx.UNDER, Approx.OVER, Approx.INVALID


@pytest.mark.parametrize("x", list(Approx))
def test_exact_is_the_identity_of_join(x):
    assert join(E, x) == x and join(x, E) == x


@pytest.mark.parametrize("x", list(Approx))
def test_join_is_idempotent(x):
    assert join(x, x) == x


def test_under_join_over_is_invalid():
    assert join(U, O) == X and join(O, U) == X


@pytest.mark.parametrize("x", list(Approx))
def test_invalid_absorbs(x):
    assert join(X, x) == X and join(x, X) == X


def test_join_is_commutative_and_associative():
    for a, b, c in itertools.product(Approx, repeat=3):
        assert join(a, b) == join(b, a)
        assert join(join(a, b), c) == join(a, join(b, c)) == join(a, b, c)


def test_flip_swaps_under_and_over_only():
    assert (flip(U), flip(O), flip(E), flip(X)) == (O, U, E, X)


def test_only_exact_and_under_certify():
    assert [a for a in Approx if a.certifies] == [E, U]


def test_type_text():
    assert str(SetType(E, "static")) == "set<exact, static>"
    assert str(SetType(U, "temporal", True)) == "set<under, temporal, varying>"
    assert str(SetType(E, "temporal", tube=O)) == "set<exact, temporal, tube=over>"
    assert SetType(E, "temporal", tube=E) == SetType(E, "temporal")  # tube equal: not kept
