"""G (C U T) with static C and T: the fused Pre chain equals the unfused construction.

always_until_d(T, C) (the op that the pass fuse-always-until makes of always_d over
until_d of static operands) builds S_N = T, S_k = Pre(S_{k+1}; C ∪ T) instead of
intersecting every until set (with its whole chain) with Pre of the next. The unfused
reference is always_d over the until tube: the general path.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime.milp import contains

from .oracles import double_integrator, lp_feasible, lp_max_ray, stay_lp

SHORT = 10          # steps for the fused/unfused comparison (the unfused set is O(N^2))
FULL = 80           # the paper's horizon for the LP check


def _case(ctx: rt.HZContext, name: str):
    """(target T, constraint C, a state inside Sat_0) for each path of C ∪ T."""
    if name == "eventually":         # F p = true U p: C is the universe
        return rt.box(ctx, {"x": (-50, 50)}), rt.universe(ctx), np.zeros(2)
    if name == "boxes":              # p ⊆ q, both boxes: C ∪ T = C without a union
        return (rt.box(ctx, {"x": (-20, 20), "v": (-3, 3)}), rt.box(ctx, {"v": (-6, 6)}),
                np.zeros(2))
    # p not inside q (q a halfspace): one union
    return rt.box(ctx, {"x": (10, 60)}), rt.halfspace(ctx, {"v": 1.0}, 2.0), np.array([30.0, 0.0])


def _fused_and_unfused(name: str, steps: int = SHORT):
    system = double_integrator()
    ctx = rt.HZContext(system, horizon=steps * system.dt)
    T, C, center = _case(ctx, name)
    fused = rt.always_until_d(ctx, T, C)
    unfused = rt.always_d(ctx, rt.until_d(ctx, T, C))
    return ctx, fused, unfused, center


def _boundary_pairs(Z, center: np.ndarray, hi_box: np.ndarray, rays: int = 8) -> list:
    """Per ray from `center`, a point of Z and one outside it, 1e-3 of the ray apart
    (bisection on Z's membership; the ray ends where it leaves the state box)."""
    points = []
    for theta in np.linspace(0, 2 * np.pi, rays, endpoint=False):
        d = np.array([100 * np.cos(theta), 10 * np.sin(theta)])
        steps = (np.where(d > 0, hi_box - center, -hi_box - center) / np.where(d == 0, 1, d))
        r_max = float(np.min(np.where(d == 0, np.inf, steps)))
        lo, hi = 0.0, r_max
        if contains(Z, center + hi * d):
            continue                 # the whole ray is inside: no boundary to probe
        while hi - lo > 1e-3 * r_max:
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if contains(Z, center + mid * d) else (lo, mid)
        points += [center + lo * d, center + hi * d]
    return points


@pytest.mark.parametrize("name", ["eventually", "boxes", "union"])
def test_fused_equals_unfused_near_the_boundary(name):
    ctx, fused, unfused, center = _fused_and_unfused(name)
    hi_box = ctx.state_box.box[1]
    pairs = _boundary_pairs(fused.sets[0], center, hi_box)
    assert len(pairs) >= 8
    rng = np.random.default_rng(1)
    pts = pairs + list(rng.uniform(-hi_box, hi_box, size=(12, 2)))
    got = [contains(fused.sets[0], z) for z in pts]
    assert got[:len(pairs)] == [True, False] * (len(pairs) // 2)
    assert got == [contains(unfused.sets[0], z) for z in pts]


@pytest.mark.parametrize("name", ["eventually", "union"])
def test_fused_tube_elements_equal_unfused(name):
    """Sat_k for the remaining N - k steps, and Sat_N = T, on both constructions."""
    ctx, fused, unfused, center = _fused_and_unfused(name)
    hi_box = ctx.state_box.box[1]
    rng = np.random.default_rng(2)
    pts = [center, *rng.uniform(-hi_box, hi_box, size=(25, 2))]
    for k in (SHORT - 3, SHORT):
        ours = [contains(fused.sets[k], z) for z in pts]
        assert ours == [contains(unfused.sets[k], z) for z in pts], k
        assert any(ours) and not all(ours)


def test_fused_chain_is_a_plain_pre_chain():
    """G F p: 3 factors and 2 rows per step, no binaries, and no until tube is built."""
    system = double_integrator()
    ctx = rt.HZContext(system, horizon=FULL * system.dt)
    target = rt.box(ctx, {"x": (-50, 50)})
    until = rt.until_d(ctx, target, rt.universe(ctx))
    g = rt.always_until_d(ctx, target, rt.universe(ctx))
    assert g.sets[0].sizes() == (2 + 3 * FULL, 0, 2 * FULL)
    assert g.sets[FULL] is target
    assert not until.is_built  # an until tube that no one reads costs nothing


def test_union_path_adds_one_binary_per_step():
    _ctx, fused, unfused, _center = _fused_and_unfused("union")
    assert fused.sets[0].ngb == SHORT
    assert unfused.sets[0].ngb > 5 * SHORT


def test_always_eventually_80_steps_against_exact_lp():
    """Some u_0..u_79 keeps z_0..z_79 in the box and puts z_80 in p: 0.5 % off its boundary."""
    system = double_integrator()
    ctx = rt.HZContext(system, horizon=FULL * system.dt)
    res = rt.realize(ctx, lambda c: {"r": rt.always_until_d(
        c, rt.box(c, {"x": (-50, 50)}), rt.universe(c))})["r"]
    lo_box, hi_box = system.state_lo, system.state_hi
    p_lo, p_hi = np.array([-50.0, -10.0]), np.array([50.0, 10.0])
    Au, Az, rhs = stay_lp(system, FULL, lambda k: p_lo if k == FULL else lo_box,
                          lambda k: p_hi if k == FULL else hi_box)
    points = []
    for theta in np.linspace(0, 2 * np.pi, 72, endpoint=False):
        d = np.array([100 * np.cos(theta), 10 * np.sin(theta)])
        r = lp_max_ray(Au, Az, rhs, d)
        if r * np.max(np.abs(d) / hi_box) < 0.99:     # the boundary is not the box's
            points += [r * 0.995 * d, r * 1.005 * d]
    assert len(points) >= 36
    expected = [lp_feasible(Au, Az, rhs, z) for z in points]
    assert expected == [True, False] * (len(points) // 2)
    assert [res.contains(z) for z in points] == expected
    assert res.sizes()[1] == 0
