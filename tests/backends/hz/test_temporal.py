"""pre (X, strong and weak) and until_d (U, F) against exact LPs over input sequences."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime.milp import contains, is_empty
from pyspect_compiler.dynamics.model import LinearSystem

from .oracles import double_integrator, lp_feasible, lp_max_ray, unrolled


def small_system() -> LinearSystem:
    """x+ = x + v, v+ = v + u (dt = 1), x in [-5, 5], v in [-2, 2], |u| <= 1."""
    return LinearSystem(("x", "v"), ("u",), np.array([[1.0, 1.0], [0.0, 1.0]]),
                        np.array([[0.0], [1.0]]), np.array([0.0, 0.0]),
                        np.array([-5.0, -2.0]), np.array([5.0, 2.0]),
                        np.array([-1.0]), np.array([1.0]), 1.0)


def reach_at(system, steps, j, z0, sets_lo, sets_hi) -> bool:
    """Exact LP: some u_0..u_{j-1} keeps z_i in [lo_i, hi_i] for i = 0..j (the last: the target)."""
    if j == 0:
        return bool(np.all(z0 >= sets_lo(0)) and np.all(z0 <= sets_hi(0)))
    Phi, Gamma, kappa = unrolled(system, j)
    rows_u, rhs = [], []
    for i in range(j + 1):
        rows_u += [Gamma[i], -Gamma[i]]
        rhs += [sets_hi(i) - kappa[i] - Phi[i] @ z0, -(sets_lo(i) - kappa[i] - Phi[i] @ z0)]
    Au = np.vstack(rows_u)
    return lp_feasible(Au, np.zeros((Au.shape[0], 2)), np.concatenate(rhs), np.zeros(2))


def grid(system, m=13):
    xs = np.linspace(system.state_lo[0], system.state_hi[0], m) + 0.0123
    vs = np.linspace(system.state_lo[1], system.state_hi[1], m) - 0.0071
    return [np.array([x, v]) for x in xs for v in vs
            if system.state_lo[0] <= x <= system.state_hi[0]
            and system.state_lo[1] <= v <= system.state_hi[1]]


@pytest.mark.parametrize("strong", [True, False])
def test_pre_of_pre_against_lp(strong):
    system = small_system()
    ctx = rt.HZContext(system, horizon=3.0)
    lo_box, hi_box = system.state_lo, system.state_hi
    t_lo, t_hi = np.array([1.0, -2.0]), np.array([2.0, 0.0])
    res = rt.realize(ctx, lambda c: {
        "xx": rt.pre(c, rt.pre(c, rt.box(c, {"x": (1, 2), "v": (-2, 0)}), strong), strong)})["xx"]
    N = ctx.steps
    last = (lambda z: False) if strong else (lambda z: True)
    for z in grid(system):
        # Sat_k(X X p): k <= N - 2 exact two-step reach, then the boundary cases
        assert res.contains(z, t=0.0) == reach_at(
            system, 2, 2, z, lambda i: t_lo if i == 2 else lo_box,
            lambda i: t_hi if i == 2 else hi_box)
        assert res.contains(z, t=float(N)) == last(z)
        one_step = reach_at(system, 1, 1, z, lambda i: lo_box, lambda i: hi_box)
        assert res.contains(z, t=float(N - 1)) == (False if strong else one_step)


def test_strong_next_is_empty_at_the_last_step():
    ctx = rt.HZContext(small_system(), horizon=2.0)
    tube = rt.pre(ctx, rt.universe(ctx), strong=True)
    assert is_empty(tube.sets[-1]) and not is_empty(tube.sets[0])
    weak = rt.pre(ctx, rt.empty(ctx), strong=False)
    assert is_empty(weak.sets[0]) and weak.sets[-1] is rt.universe(ctx)


def test_until_against_lp():
    """q U p: some j <= N reaches p at step j with q at steps 0..j-1 (and the box)."""
    system = small_system()
    ctx = rt.HZContext(system, horizon=4.0)
    p_lo, p_hi = np.array([3.0, -2.0]), np.array([5.0, 2.0])
    q_lo, q_hi = np.array([-5.0, -1.0]), np.array([5.0, 1.5])
    res = rt.realize(ctx, lambda c: {"u": rt.until_d(
        c, rt.box(c, {"x": (3, 5)}), rt.box(c, {"v": (-1, 1.5)}))})["u"]
    N = ctx.steps
    for k in (0, 2, N):
        for z in grid(system, 11):
            expected = any(reach_at(system, N - k, j, z,
                                    lambda i, j=j: p_lo if i == j else q_lo,
                                    lambda i, j=j: p_hi if i == j else q_hi)
                           for j in range(N - k + 1))
            assert res.contains(z, t=float(k)) == expected, (k, z)


def test_eventually_with_a_time_varying_target():
    """F (x >= 4 - t): the target tube grows with time."""
    system = small_system()
    ctx = rt.HZContext(system, horizon=3.0)
    target = rt.halfspace(ctx, {"x": -1.0, "t": -1.0}, -4.0)
    res = rt.realize(ctx, lambda c: {"f": rt.until_d(c, target, rt.universe(c))})["f"]
    for z in grid(system, 11):
        expected = any(reach_at(system, 3, j, z,
                                lambda i, j=j: np.array([4.0 - j, -2.0]) if i == j
                                else system.state_lo,
                                lambda i, j=j: system.state_hi)
                       for j in range(4))
        assert res.contains(z) == expected, z


def test_always_eventually_against_lp():
    """G F p with tubes: some input keeps the trajectory in the box and ends in p at N."""
    system = double_integrator()
    steps = 12
    ctx = rt.HZContext(system, horizon=steps * system.dt)
    res = rt.realize(ctx, lambda c: {"r": rt.always_d(
        c, rt.until_d(c, rt.box(c, {"x": (-50, 50)}), rt.universe(c)))})["r"]
    lo_box, hi_box = system.state_lo, system.state_hi
    p_lo, p_hi = np.array([-50.0, -10.0]), np.array([50.0, 10.0])
    Phi, Gamma, kappa = unrolled(system, steps)
    rows_u, rows_z, rhs = [], [], []
    for i in range(steps + 1):
        lo, hi = (p_lo, p_hi) if i == steps else (lo_box, hi_box)
        rows_u += [Gamma[i], -Gamma[i]]
        rows_z += [Phi[i], -Phi[i]]
        rhs += [hi - kappa[i], -(lo - kappa[i])]
    Au, Az, b = np.vstack(rows_u), np.vstack(rows_z), np.concatenate(rhs)
    points = []
    for theta in np.linspace(0, 2 * np.pi, 24, endpoint=False):
        d = np.array([100 * np.cos(theta), 10 * np.sin(theta)])
        r = min(lp_max_ray(Au, Az, b, d), 1.0 / np.max(np.abs(d) / hi_box))
        points += [r * 0.99 * d, r * 1.01 * d]
    points = [z for z in points if np.all(np.abs(z) <= hi_box)]
    assert len(points) >= 30
    for z in points:
        assert res.contains(z) == lp_feasible(Au, Az, b, z), z


def test_tubes_false_gives_one_set_per_operator():
    system = small_system()
    ctx = rt.HZContext(system, horizon=3.0, tubes=False)
    f = rt.until_d(ctx, rt.box(ctx, {"x": (3, 5)}), rt.universe(ctx))
    assert isinstance(f, rt.HybridZonotope)
    # G over the k=0 set of F (a fresh horizon): G (F p) is computed on a static set
    gf = rt.always_d(ctx, f)
    assert isinstance(gf, rt.HybridZonotope)
    assert contains(gf, np.array([3.5, 0.0]))


def test_static_operands_broadcast_over_tubes():
    """p & F q is a tube: the static p is intersected with F q at every step."""
    system = small_system()
    ctx = rt.HZContext(system, horizon=2.0)
    p = rt.box(ctx, {"v": (-1, 1)})
    f = rt.until_d(ctx, rt.box(ctx, {"x": (3, 5)}), rt.universe(ctx))
    both = rt.intersect(ctx, p, f)
    either = rt.union(ctx, p, f)
    assert isinstance(both, rt.Tube) and len(both) == ctx.steps + 1
    for k in range(ctx.steps + 1):
        for z in grid(system, 9):
            in_p = bool(-1 <= z[1] <= 1)
            in_f = contains(f.sets[k], z)
            assert contains(both.sets[k], z) == (in_p and in_f)
            assert contains(either.sets[k], z) == (in_p or in_f)


def test_result_api_by_name_and_time():
    system = small_system()
    ctx = rt.HZContext(system, horizon=2.0)
    res = rt.realize(ctx, lambda c: {"g": rt.always_d(c, rt.box(c, {"x": (-1, 1)}))})["g"]
    assert res.contains({"x": 0.0, "v": 0.0})
    assert not res.contains({"x": 0.5, "v": 1.0})          # x leaves [-1, 1] next step
    assert res.contains({"x": 0.5, "v": 1.0}, t=2.0)       # at t = N dt only p is asked
    assert res.at(2) is res.at(2.0)
    with pytest.raises(ValueError, match="outside 0..2"):
        res.at(3)
    with pytest.raises(ValueError, match="missing v"):
        res.contains({"x": 0.0})
    # 5 x 5 grid of the box: x in {-5, -2.5, 0, 2.5, 5}; only x = 0 rows can stay, and
    # from (0, v) with v in {-2, -1, 0, 1, 2} exactly |v| <= 1 can brake in time
    assert res.fraction((5, 5)) == pytest.approx(3 / 25)
