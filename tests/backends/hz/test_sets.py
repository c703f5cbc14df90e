"""Static sets: constructors, union, intersection and complement against point sampling."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime.milp import contains, is_empty

from .oracles import double_integrator


@pytest.fixture(scope="module")
def ctx():
    return rt.HZContext(double_integrator(), horizon=2.0)


def _box_test(lo, hi):
    return lambda z: bool(np.all(z >= lo) and np.all(z <= hi))


def _samples(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform([-100, -10], [100, 10], size=(n, 2))


# predicates with their exact membership and a signed margin (distance-like) to skip
# points whose answer is decided by the closed boundary
A_LO, A_HI = np.array([-20.0, -5.0]), np.array([30.0, 5.0])


def in_a(z):
    return float(np.max(np.maximum(A_LO - z, z - A_HI)))     # <= 0 inside


def in_h(z):
    return (z[0] + 8.0 * z[1] - 10.0) / 8.0                   # x + 8 v <= 10


def in_k(z):
    return (-z[0] + 20.0 * z[1] - 50.0) / 20.0                # -x + 20 v <= 50


def _check(ctx, hz_set, margin_fn, points, margin=1e-3):
    checked = 0
    for z in points:
        m = margin_fn(z)
        if abs(m) < margin:
            continue
        assert contains(hz_set, z) == (m <= 0), (z, m)
        checked += 1
    assert checked >= 0.9 * len(points)


def test_box_clips_to_the_state_box(ctx):
    b = rt.box(ctx, {"x": (-500, 20)})
    assert np.allclose(b.box[0], [-100, -10]) and np.allclose(b.box[1], [20, 10])
    assert rt.universe(ctx).sizes() == (2, 0, 0)


def test_halfspace_cuts_the_box(ctx):
    h = rt.halfspace(ctx, {"x": 1.0, "v": 8.0}, 10.0)
    assert h.sizes() == (3, 0, 1)
    _check(ctx, h, in_h, _samples(150, 1))


def test_halfspace_that_misses_the_box_is_empty(ctx):
    h = rt.halfspace(ctx, {"x": 1.0}, -150.0)
    assert h.known_empty and is_empty(h)
    assert not contains(h, np.array([-100.0, 0.0]))
    whole = rt.halfspace(ctx, {"x": 1.0}, 150.0)       # contains the whole box
    assert whole.sizes() == (2, 0, 0)


def test_halfspace_with_time_is_a_tube(ctx):
    h = rt.halfspace(ctx, {"x": 1.0, "t": 10.0}, 20.0)   # x + 10 t <= 20, t = k * 0.5
    assert isinstance(h, rt.Tube) and len(h) == ctx.steps + 1
    for k, s in enumerate(h.sets):
        bound = 20.0 - 10.0 * k * 0.5
        assert contains(s, np.array([bound - 0.01, 3.0]))
        assert not contains(s, np.array([bound + 0.01, 3.0]))


def test_empty_is_empty(ctx):
    assert is_empty(rt.empty(ctx)) and not is_empty(rt.universe(ctx))


def test_union_against_sampling(ctx):
    u = rt.union(ctx, rt.box(ctx, {"x": (-20, 30), "v": (-5, 5)}),
                 rt.halfspace(ctx, {"x": 1.0, "v": 8.0}, 10.0),
                 rt.halfspace(ctx, {"x": -1.0, "v": 20.0}, 50.0))
    assert u.ngb == 2                                   # one binary per union
    _check(ctx, u, lambda z: min(in_a(z), in_h(z), in_k(z)), _samples(200, 2))


def test_intersection_against_sampling(ctx):
    s = rt.intersect(ctx, rt.box(ctx, {"x": (-20, 30), "v": (-5, 5)}),
                     rt.halfspace(ctx, {"x": 1.0, "v": 8.0}, 10.0))
    _check(ctx, s, lambda z: max(in_a(z), in_h(z)), _samples(200, 3))


def test_intersection_of_boxes_stays_a_box(ctx):
    s = rt.intersect(ctx, rt.box(ctx, {"x": (-20, 30)}), rt.box(ctx, {"x": (0, 50), "v": (1, 2)}))
    assert s.box is not None and np.allclose(s.box[0], [0, 1]) and np.allclose(s.box[1], [30, 2])


@pytest.mark.parametrize("which", ["box", "halfspace", "cut_box", "union"])
def test_complement_against_sampling(ctx, which):
    a = rt.box(ctx, {"x": (-20, 30), "v": (-5, 5)})
    h = rt.halfspace(ctx, {"x": 1.0, "v": 8.0}, 10.0)
    k = rt.halfspace(ctx, {"x": -1.0, "v": 20.0}, 50.0)
    sets = {"box": (a, in_a), "halfspace": (h, in_h),
            "cut_box": (rt.intersect(ctx, a, h), lambda z: max(in_a(z), in_h(z))),
            "union": (rt.union(ctx, a, k), lambda z: min(in_a(z), in_k(z)))}
    s, margin = sets[which]
    comp = rt.complement(ctx, s)
    _check(ctx, comp, lambda z: -margin(z), _samples(120, 4))


def test_complement_of_empty_and_universe(ctx):
    assert rt.complement(ctx, rt.empty(ctx)) is rt.universe(ctx)
    assert is_empty(rt.complement(ctx, rt.universe(ctx)))


def test_complement_of_a_set_with_a_pinned_factor(ctx):
    """x in [-20, 30] written with a factor forced to 1 by a constraint (no Slater point)."""
    G = np.array([[25.0, 0.0], [0.0, 0.0]])
    Z = rt.HybridZonotope.from_dense(G, np.zeros((2, 0)), np.array([5.0, 0.0]),
                                     np.array([[0.0, 1.0]]), np.zeros((1, 0)), np.array([1.0]))
    flat = rt.intersect(ctx, rt.box(ctx, {"v": (-5, 5)}), Z)
    comp = rt.complement(ctx, flat)
    # flat is the segment x in [-20, 30], v = 0: no interior, so the closure is the box
    assert contains(comp, np.array([0.0, 0.0]))
    full = rt.HybridZonotope.from_dense(np.array([[25.0, 0.0, 0.0], [0.0, 5.0, 0.0]]),
                                        np.zeros((2, 0)), np.array([5.0, 0.0]),
                                        np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 0)),
                                        np.array([1.0]))
    _check(ctx, rt.complement(ctx, full), lambda z: -in_a(z), _samples(100, 5))


def test_minkowski_sum_of_a_union_and_a_box_against_sampling(ctx):
    from pyspect_compiler.backends.hz.runtime.ops import minkowski_sum
    from pyspect_compiler.backends.hz.runtime.zonotope import box_set

    two = rt.union(ctx, box_set(np.array([-3.0, -1.0]), np.array([-2.0, 1.0])),
                   box_set(np.array([2.0, -1.0]), np.array([3.0, 1.0])))
    total = minkowski_sum(two, box_set(np.array([-0.5, -0.5]), np.array([0.5, 0.5])))
    rng = np.random.default_rng(4)
    for z in rng.uniform([-4.5, -2.5], [4.5, 2.5], size=(120, 2)):
        truth = 1.5 <= abs(z[0]) <= 3.5 and abs(z[1]) <= 1.5
        if min(abs(abs(z[0]) - 1.5), abs(abs(z[0]) - 3.5), abs(abs(z[1]) - 1.5)) > 1e-3:
            assert contains(total, z) == truth, z
