"""Exact reduction keeps the set; the under-approximating one returns a subset."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime.milp import contains
from pyspect_compiler.backends.hz.runtime.reduce import reduce_exact, reduce_under

from .oracles import double_integrator


@pytest.fixture(scope="module")
def ctx():
    return rt.HZContext(double_integrator(), horizon=3.0)


def _points(seed: int, n: int = 60) -> np.ndarray:
    return np.random.default_rng(seed).uniform([-100, -10], [100, 10], size=(n, 2))


def test_redundant_box_factor_is_eliminated(ctx):
    """x <= 50 cuts the box: the x factor's box is implied by the slack, so one factor
    and the row go and the set is the box [-100, 50] x [-10, 10] again."""
    s = rt.halfspace(ctx, {"x": 1.0}, 50.0)
    assert s.sizes() == (3, 0, 1)
    r = reduce_exact(s)
    assert r.sizes() == (2, 0, 0)
    for z in _points(0):
        assert contains(r, z) == (z[0] <= 50.0)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_exact_reduction_keeps_membership(ctx, seed):
    rng = np.random.default_rng(seed)
    parts = []
    for _ in range(2):
        h = {"x": float(rng.uniform(-1, 1)), "v": float(rng.uniform(-10, 10))}
        parts.append(rt.intersect(ctx, rt.halfspace(ctx, h, float(rng.uniform(-20, 20))),
                                  rt.box(ctx, {"x": (float(rng.uniform(-90, 0)),
                                                     float(rng.uniform(0, 90)))})))
    s = rt.union(ctx, *parts)
    g = rt.always_d(ctx, s).sets[0]
    for Z in (s, g):
        r = reduce_exact(Z)
        assert r.ngc <= Z.ngc and r.nc <= Z.nc
        assert [contains(r, z) for z in _points(seed)] == [contains(Z, z) for z in _points(seed)]


def test_exact_reduction_detects_an_inconsistent_zero_row(ctx):
    Z = rt.HybridZonotope.from_dense(np.eye(2), np.zeros((2, 0)), np.zeros(2),
                                     np.zeros((1, 2)), np.zeros((1, 0)), np.array([1.0]))
    assert reduce_exact(Z).known_empty


def test_under_reduction_is_a_subset(ctx):
    """16 of G p's 20 factors: with its 12 constraint rows that leaves the 4 degrees of
    freedom of a set with interior (at 13 or fewer the subset has none and the sample
    below would be empty: a subset, but a vacuous check)."""
    g = rt.always_d(ctx, rt.box(ctx, {"x": (-50, 50)})).sets[0]
    assert g.sizes() == (20, 0, 12)
    r = reduce_under(g, max_generators=16)
    assert r.ngc == 16
    points = _points(7, 300)
    inside = [z for z in points if contains(r, z)]
    in_exact = [z for z in points if contains(g, z)]
    assert len(inside) >= 0.5 * len(in_exact) > 50  # a real subset, not an empty one
    assert all(contains(g, z) for z in inside)


def test_context_rejects_unknown_reduction():
    with pytest.raises(ValueError, match="reduction must be one of"):
        rt.HZContext(double_integrator(), 1.0, reduction="fast")
    with pytest.raises(ValueError, match="needs max_generators"):
        rt.HZContext(double_integrator(), 1.0, reduction="under")


def _precheck_cases(ctx):
    box = rt.box(ctx, {"x": (-50, 50)})
    until = rt.until_d(ctx, box, rt.halfspace(ctx, {"v": 1.0}, 2.0))
    yield "G p", rt.always_d(ctx, box).sets[0]
    yield "G F p", rt.always_until_d(ctx, box, rt.universe(ctx)).sets[0]  # the fused chain
    yield "q U p", until.sets[0]
    yield "halfspace", rt.halfspace(ctx, {"x": 1.0}, 50.0)
    yield "union", rt.union(ctx, box, rt.halfspace(ctx, {"x": 1.0, "v": 3.0}, 20.0))
    G = np.array([[1.0, 0.0, 2.0], [0.0, 1.0, 0.0]])   # factor 2 is in the map only
    yield "free factor", rt.HybridZonotope.from_dense(
        G, np.zeros((2, 0)), np.zeros(2), np.array([[1.0, 1.0, 0.0]]), np.zeros((1, 0)),
        np.array([0.5]))
    yield "unused factor", rt.HybridZonotope.from_dense(
        np.eye(2, 3), np.zeros((2, 0)), np.zeros(2), np.array([[1.0, 1.0, 0.0]]),
        np.zeros((1, 0)), np.array([0.5]))
    yield "zero row", rt.HybridZonotope.from_dense(
        np.eye(2), np.zeros((2, 0)), np.zeros(2), np.zeros((1, 2)), np.zeros((1, 0)),
        np.array([0.0]))


def test_precheck_skips_exactly_the_sets_the_full_pass_leaves_alone(ctx):
    """reduce_exact returns the set itself iff the full reduction removes nothing."""
    skipped = {}
    for name, Z in _precheck_cases(ctx):
        full = reduce_exact(Z, precheck=False)
        quick = reduce_exact(Z)
        skipped[name] = quick is Z
        assert skipped[name] == (full.sizes() == Z.sizes()), name
        if not skipped[name]:
            assert quick.sizes() == full.sizes(), name
    # the implied bounds found by hand: G p's rows bind; x0 + x1 = 0.5 implies neither
    # box, 3 x0 + x1 = 0.5 implies |x0| <= 1/2; x <= 50 implies the x factor's box.
    # q U p: the one box a row implies is a binary's (its last row reads xi_b = 1), and
    # binaries are never solved for; union: no row implies any box (`removable` below).
    assert skipped == {"G p": True, "G F p": False, "q U p": True, "halfspace": False,
                       "union": True, "free factor": True, "unused factor": False,
                       "zero row": False}


def removable(Z) -> bool:
    """The docstring's rules read off the dense matrices: an all-zero row, a factor that
    appears nowhere, or a continuous factor j whose box row i implies
    (|b_i| + sum_{l != j} |a_il| <= |a_ij|)."""
    d = Z.dense()
    A, G, b = np.hstack([d["Ac"], d["Ab"]]), np.hstack([d["Gc"], d["Gb"]]), d["b"]
    if np.any(np.abs(A).sum(axis=1) == 0) or np.any(np.abs(A).sum(0) + np.abs(G).sum(0) == 0):
        return True
    row_abs = np.abs(A[:, :Z.ngc])
    others = np.abs(b)[:, None] + np.abs(A).sum(axis=1)[:, None] - row_abs
    return bool(np.any((row_abs > 0) & (others <= row_abs)))


def test_precheck_agrees_with_the_rules_read_off_the_dense_matrices(ctx):
    for name, Z in _precheck_cases(ctx):
        assert (reduce_exact(Z) is Z) == (not removable(Z)), name


def _reduction_cases():
    system = double_integrator()
    ctx80 = rt.HZContext(system, horizon=80 * system.dt)
    box = rt.box(ctx80, {"x": (-50, 50)})
    yield "G F p", rt.always_until_d(ctx80, box, rt.universe(ctx80)).sets[0]  # the fused chain
    yield "G p", rt.always_d(ctx80, box).sets[0]
    ctx6 = rt.HZContext(system, horizon=3.0)
    halves = rt.union(ctx6, rt.box(ctx6, {"x": (-60, 10)}), rt.halfspace(ctx6, {"x": 1.0,
                                                                               "v": 4.0}, 30.0))
    yield "G (p | h)", rt.always_d(ctx6, halves).sets[0]


@pytest.mark.parametrize("name, Z", list(_reduction_cases()), ids=lambda v: v
                         if isinstance(v, str) else "")
def test_dense_worklist_reduction_equals_the_sparse_rounds(name, Z, monkeypatch):
    """The dense one-at-a-time path gives the sizes and the set of the sparse rounds."""
    from pyspect_compiler.backends.hz.runtime import reduce as reduce_module
    from pyspect_compiler.backends.hz.runtime.milp import contains_many

    dense = reduce_exact(Z)
    monkeypatch.setattr(reduce_module, "DENSE_MAX_ENTRIES", 0)
    sparse = reduce_exact(Z)
    assert dense.sizes() == sparse.sizes()
    if name == "G F p":
        assert dense.sizes() == (233, 0, 151)    # 9 chained eliminations
    rng = np.random.default_rng(3)
    v = rng.uniform(-10, 10, 150)
    edge = np.column_stack([rng.choice([-1.0, 1.0], 150) * 100 - v * np.abs(v) / 2
                            + rng.uniform(-3, 3, 150), v]).clip([-100, -10], [100, 10])
    points = np.vstack([_points(5, 150), edge])
    if Z.ngb:
        points = points[::10]     # MILPs: a few points
    assert np.array_equal(contains_many(dense, points), contains_many(sparse, points))
    assert np.array_equal(contains_many(dense, points), contains_many(Z, points))
