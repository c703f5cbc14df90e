"""Warm-started membership (membership.py) and contains_many against cold solves and
the exact LP over input sequences, on points 0.01 % inside and outside G p's boundary."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime import membership, milp
from pyspect_compiler.backends.hz.runtime.reduce import reduce_exact

from .oracles import double_integrator, lp_feasible, lp_max_ray, stay_lp

STEPS = 80
P_LO, P_HI = np.array([-50.0, -10.0]), np.array([50.0, 10.0])

pytestmark = pytest.mark.skipif(not membership.available(), reason="scipy without its HiGHS core")


@pytest.fixture(scope="module")
def g_p():
    system = double_integrator()
    ctx = rt.HZContext(system, horizon=STEPS * system.dt)
    return reduce_exact(rt.always_d(ctx, rt.box(ctx, {"x": (-50, 50)})).sets[0])


@pytest.fixture(scope="module")
def lp():
    return stay_lp(double_integrator(), STEPS, lambda k: P_LO, lambda k: P_HI)


@pytest.fixture(scope="module")
def near_boundary(lp):
    """Per ray, one point 0.01 % inside and one 0.01 % outside the exact boundary."""
    Au, Az, rhs = lp
    points = []
    for theta in np.linspace(0, 2 * np.pi, 40, endpoint=False):
        direction = np.array([50 * np.cos(theta), 10 * np.sin(theta)])
        r = lp_max_ray(Au, Az, rhs, direction)
        points += [(r * 0.9999) * direction, (r * 1.0001) * direction]
    return np.array(points)


def test_contains_many_agrees_with_the_exact_lp_and_cold_solves(g_p, lp, near_boundary):
    Au, Az, rhs = lp
    expected = np.array([lp_feasible(Au, Az, rhs, z) for z in near_boundary])
    assert expected.sum() == len(near_boundary) // 2
    assert np.array_equal(milp.contains_many(g_p, near_boundary), expected)
    assert np.array_equal([milp._contains_cold(g_p, z) for z in near_boundary], expected)
    fresh = rt.HybridZonotope.from_dense(*g_p.dense().values())   # no cached model
    assert np.array_equal([milp.contains(fresh, z) for z in near_boundary[::-1]],
                          expected[::-1])


def l1_distance(Z, point) -> float:
    """min |point - z|_1 over z in Z, by a cold linprog on the dense matrices."""
    A, b, G, c = (np.asarray(m.todense()) if hasattr(m, "todense") else m
                  for m in milp._factor_system(Z))
    n, nv = G.shape
    eye = np.eye(n)
    A_eq = np.block([[A, np.zeros((A.shape[0], 2 * n))], [G, eye, -eye]])
    res = linprog(np.concatenate([np.zeros(nv), np.ones(2 * n)]), A_eq=A_eq,
                  b_eq=np.concatenate([b, point - c]),
                  bounds=[(-1, 1)] * nv + [(0, None)] * (2 * n), method="highs")
    return float(res.fun)


def test_outside_answers_carry_a_distance_bound_below_the_true_distance(g_p, near_boundary):
    query = membership.MembershipLP(*milp._factor_system(g_p)[:3])
    c = g_p.c
    for z in near_boundary[1::2]:          # the outside points
        assert query.query(z - c) is False
        bound = query._distance_bound(np.asarray(query.highs.getSolution().row_dual), z - c)
        assert 0.0 < bound <= l1_distance(g_p, z) * (1 + 1e-6) + 1e-9
    for z in near_boundary[::2]:
        assert query.query(z - c) is True


def test_an_uncertified_answer_falls_back_to_a_cold_solve(g_p, near_boundary, monkeypatch):
    """A solver answer whose certificate fails is never taken: the cold path decides."""
    monkeypatch.setattr(membership.MembershipLP, "_distance_bound", lambda *a: -np.inf)
    monkeypatch.setattr(membership.MembershipLP, "_inside", lambda *a: False)
    fresh = rt.HybridZonotope.from_dense(*g_p.dense().values())
    cold = [milp._contains_cold(g_p, z) for z in near_boundary[:8]]
    assert [milp.contains(fresh, z) for z in near_boundary[:8]] == cold
    assert fresh.cache["membership"].query(near_boundary[0] - fresh.c) is None


def test_contains_many_on_a_set_with_binaries(g_p):
    """Unions carry binaries (MILP, cold path); the batch gives the per-point answers."""
    system = double_integrator()
    ctx = rt.HZContext(system, horizon=4 * system.dt)
    Z = rt.union(ctx, rt.box(ctx, {"x": (-50, -20)}), rt.box(ctx, {"x": (20, 50)}))
    points = np.array([[-30.0, 0.0], [0.0, 0.0], [30.0, 5.0], [60.0, 0.0], [-20.0, -10.0]])
    assert Z.ngb > 0
    assert milp.contains_many(Z, points).tolist() == [True, False, True, False, True]
