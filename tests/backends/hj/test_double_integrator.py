"""The paper's double integrator: G p against the analytic set, reach-avoid and
G F p against hj_reachability (oracle), on the same grid, scheme and horizon."""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np
import pytest

from pyspect_compiler.backends.hj import runtime as rt

from . import oracle
from .systems import double_integrator, grid_points, one_cell_outside, stays_in_strip

HORIZON = 40.0


def strip(ctx):
    return rt.box(ctx, {"x": (-50.0, 50.0)})


@pytest.fixture(scope="module")
def always_strip():
    ctx = rt.HJContext(double_integrator(), HORIZON, (91, 91), accuracy="weno5")
    return ctx, rt.realize(ctx, lambda c: {"safe": rt.rci(c, strip(c))})["safe"]


def test_always_p_is_sound_against_the_analytic_set(always_strip):
    ctx, safe = always_strip
    x, v = grid_points(ctx)
    dx, dv = ctx.grid.spacing
    clearly_unsafe = one_cell_outside(stays_in_strip, x, v, dx, dv)
    assert clearly_unsafe.sum() > 1000  # the check has something to check
    assert not np.any((safe.values <= 0) & clearly_unsafe)


def test_always_p_agrees_with_the_analytic_set(always_strip):
    ctx, safe = always_strip
    x, v = grid_points(ctx)
    agreement = np.mean((safe.values <= 0) == stays_in_strip(x, v))
    assert agreement >= 0.98
    assert abs(safe.fraction() - 0.417) < 0.01


def test_always_p_shrinks_toward_t0_and_is_p_at_the_horizon(always_strip):
    ctx, safe = always_strip
    x, _ = grid_points(ctx)
    np.testing.assert_array_equal(safe.at(HORIZON) <= 0, np.abs(x) <= 50)
    fractions = [safe.fraction(t) for t in ctx.times]
    assert all(a <= b + 1e-12 for a, b in zip(fractions, fractions[1:], strict=False))
    assert safe.contains({"x": 0.0, "v": 0.0}) and not safe.contains({"x": 40.0, "v": 8.0})


def test_reach_avoid_matches_hj_reachability():
    horizon, samples, shape = 6.0, 13, (61, 61)
    ctx = rt.HJContext(double_integrator(), horizon, shape, accuracy="weno5", integrator="rk3",
                       time_samples=samples)

    def program(c):
        target = rt.box(c, {"x": (-10.0, 10.0), "v": (-2.0, 2.0)})
        obstacle = rt.box(c, {"x": (-45.0, -30.0), "v": (1.0, 5.0)})
        return {"target": target, "avoid": rt.complement(c, obstacle),
                "reach": rt.reach(c, target, rt.complement(c, obstacle))}

    ours = rt.realize(ctx, program)
    target, avoid = ours["target"].values, ours["avoid"].values
    peer = oracle.solve_backward(
        oracle.grid((-100, -10), (100, 10), shape), "weno5", horizon, samples, target,
        lambda _, v: jnp.minimum(jnp.maximum(v, avoid), target))
    for k in range(samples):
        agreement = np.mean((ours["reach"].tube[k] <= 0) == (peer[k] <= 0))
        assert agreement >= 0.99, (k, agreement)
    # the obstacle matters: part of the obstacle's shadow is excluded
    x, v = grid_points(ctx)
    shadow = (x > -60) & (x < -45) & (v > 1) & (v < 5)
    assert np.any(ours["reach"].values[shadow] > 0)


def test_always_eventually_p_matches_an_extended_grid_solve_with_the_box_as_constraint():
    """hj_reachability on a grid 6 cells wider than the box, with the box as an obstacle,
    computes the semantics our solver gets from the box constraint (docs/semantics.md,
    "The box is the universe")."""
    shape, margin = (61, 61), 6
    ctx = rt.HJContext(double_integrator(), HORIZON, shape, accuracy="weno5")

    def program(c):
        reach = rt.reach(c, strip(c), rt.universe(c))
        return {"reach": reach, "recur": rt.rci(c, reach)}

    ours = rt.realize(ctx, program)
    dx, dv = ctx.grid.spacing
    wide = oracle.grid((-100 - margin * dx, -10 - margin * dv),
                       (100 + margin * dx, 10 + margin * dv),
                       (shape[0] + 2 * margin, shape[1] + 2 * margin))
    x, v = wide.states[..., 0], wide.states[..., 1]
    # our box wall (zero on the faces, one largest cell of value per cell), with a hair
    # of slack that keeps the faces inside despite float32 rounding of the wide grid
    outside_box = jnp.maximum(jnp.abs(x) - 100, (jnp.abs(v) - 10) * (dx / dv)) - 1e-4
    p = jnp.maximum(jnp.abs(x) - 50 - 1e-4, outside_box)
    reach = oracle.solve_backward(wide, "weno5", HORIZON, 41, p,
                                  lambda _, w: jnp.minimum(jnp.maximum(w, outside_box), p))
    recur = oracle.solve_backward(
        wide, "weno5", HORIZON, 41, p,
        lambda tau, w: jnp.maximum(jnp.maximum(w, outside_box),
                                   oracle.interpolate_tube(reach, HORIZON, tau)))
    inner = (slice(None), slice(margin, -margin), slice(margin, -margin))
    for name, peer in (("reach", reach[inner]), ("recur", recur[inner])):
        for k in range(0, 41, 5):
            agreement = np.mean((ours[name].tube[k] <= 0) == (peer[k] <= 0))
            assert agreement >= 0.99, (name, k, agreement)


def test_always_eventually_p_at_t0_is_the_box_viability_kernel():
    """With 40 s to go every state that can stop inside the box reaches the strip in time
    (the slowest, x = 50, v = 10, needs 24.1 s), so Sat_0(G F p) is {|x + v|v|/2| <= 100}:
    smaller than the paper's full box near the edges, where trajectories leave the grid."""
    ctx = rt.HJContext(double_integrator(), HORIZON, (61, 61), accuracy="weno5")
    recur = rt.realize(ctx, lambda c: {"r": rt.rci(c, rt.reach(c, strip(c), rt.universe(c)))})["r"]
    x, v = grid_points(ctx)
    dx, dv = ctx.grid.spacing
    kernel = stays_in_strip(x, v, half_width=100.0)
    assert np.mean((recur.values <= 0) == kernel) >= 0.98
    in_kernel = lambda a, b: stays_in_strip(a, b, half_width=100.0)  # noqa: E731
    assert not np.any((recur.values <= 0) & one_cell_outside(in_kernel, x, v, dx, dv))
    assert not recur.contains({"x": 95.0, "v": 9.0})  # must leave the box to stop
    assert recur.touches_boundary()
