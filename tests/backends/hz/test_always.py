"""G p (always_d of a box) on the double integrator, dt = 0.5, 80 steps."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime.milp import contains

from .oracles import double_integrator, lp_feasible, lp_max_ray, stay_lp, zonoopt_always

STEPS = 80
P_LO, P_HI = np.array([-50.0, -10.0]), np.array([50.0, 10.0])


@pytest.fixture(scope="module")
def system():
    return double_integrator()


@pytest.fixture(scope="module")
def g_p(system):
    ctx = rt.HZContext(system, horizon=STEPS * system.dt)
    res = rt.realize(ctx, lambda c: {"safe": rt.always_d(c, rt.box(c, {"x": (-50, 50)}))})
    return ctx, res["safe"]


@pytest.fixture(scope="module")
def lp(system):
    return stay_lp(system, STEPS, lambda k: P_LO, lambda k: P_HI)


@pytest.fixture(scope="module")
def boundary_points(lp):
    """Two points per ray (0.2 % inside and outside the exact boundary), 100 rays."""
    Au, Az, rhs = lp
    points = []
    for theta in np.linspace(0, 2 * np.pi, 100, endpoint=False):
        direction = np.array([50 * np.cos(theta), 10 * np.sin(theta)])
        r = lp_max_ray(Au, Az, rhs, direction)
        points += [(r * 0.998) * direction, (r * 1.002) * direction]
    return np.array(points)


def test_sizes_meet_the_goal(g_p):
    ctx, res = g_p
    assert ctx.steps == STEPS
    n_gc, n_gb, n_c = res.sizes()
    assert n_gc <= 242 and n_c <= 160 and n_gb == 0
    assert len(res.tube) == STEPS + 1
    assert res.at(STEPS).sizes() == (2, 0, 0)      # Sat_N = p itself


def test_membership_matches_exact_lp_near_boundary(g_p, lp, boundary_points):
    _ctx, res = g_p
    Au, Az, rhs = lp
    expected = [lp_feasible(Au, Az, rhs, z) for z in boundary_points]
    got = [res.contains(z) for z in boundary_points]
    assert sum(expected) == len(boundary_points) // 2      # half inside, half outside
    assert got == expected


def test_tube_element_matches_shorter_horizon_lp(system, g_p):
    """Sat_k is the set for the remaining N - k steps."""
    _ctx, res = g_p
    Au, Az, rhs = stay_lp(system, 10, lambda k: P_LO, lambda k: P_HI)
    rng = np.random.default_rng(0)
    pts = rng.uniform([-50, -10], [50, 10], size=(40, 2))
    assert [res.contains(z, t=(STEPS - 10) * system.dt) for z in pts] == \
        [lp_feasible(Au, Az, rhs, z) for z in pts]


def test_zonoopt_gives_the_same_answers(system, g_p, boundary_points):
    zo_set = zonoopt_always(system, STEPS, P_LO, P_HI)
    _ctx, res = g_p
    # zonoopt's containment may report false positives within its tolerance: compare
    # on points 2 % off the boundary, where both answers are unambiguous.
    pts = np.concatenate([boundary_points[0::2] * (0.98 / 0.998),
                          boundary_points[1::2] * (1.02 / 1.002)])
    ours = [res.contains(z) for z in pts]
    theirs = [bool(zo_set.contains_point(z)) for z in pts]
    assert ours == theirs
    assert sum(ours) == len(pts) // 2


def test_tubes_false_returns_one_set(system):
    ctx = rt.HZContext(system, horizon=5.0, tubes=False)
    res = rt.realize(ctx, lambda c: {"safe": rt.always_d(c, rt.box(c, {"x": (-50, 50)}))})
    assert res["safe"].tube is None
    assert res["safe"].sizes() == (2 + 3 * 10, 0, 2 * 10)


def test_save_writes_dense_matrices(g_p, tmp_path):
    _ctx, res = g_p
    path = tmp_path / "gp.npz"
    res.save(str(path))
    data = np.load(path)
    n_gc, n_gb, n_c = res.sizes()
    assert data["Gc"].shape == (2, n_gc) and data["Gb"].shape == (2, n_gb)
    assert data["Ac"].shape == (n_c, n_gc) and data["Ab"].shape == (n_c, n_gb)
    assert data["c"].shape == (2,) and data["b"].shape == (n_c,)
    loaded = rt.HybridZonotope.from_dense(*(data[k] for k in ("Gc", "Gb", "c", "Ac", "Ab", "b")))
    for z in ([0.0, 0.0], [45.0, 5.0], [-30.0, 6.0]):
        assert contains(loaded, np.array(z)) == res.contains(z)
