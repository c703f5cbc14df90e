"""Spatial schemes, Hamiltonians and the CFL step, checked against their definitions."""

from __future__ import annotations

import itertools

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.backends.hj.runtime.grid import Grid
from pyspect_compiler.backends.hj.runtime.hamiltonian import build_hamiltonian
from pyspect_compiler.backends.hj.runtime.integrators import cfl_substeps
from pyspect_compiler.backends.hj.runtime.schemes import GHOSTS, _weno5_weights, one_sided
from pyspect_compiler.dynamics.model import HJSystem

from .systems import double_integrator


def derivative_errors(scheme: str, n: int) -> tuple[float, float]:
    grid = Grid.over_box(("z",), (0.0,), (2 * np.pi,), (n,), (True,), "float64")
    z = grid.axes[0]
    values = np.sin(z + 0.3)
    left, right = one_sided(scheme, grid.pad(values, 0, GHOSTS[scheme]), grid.spacing[0], 0, n)
    exact = np.cos(z + 0.3)
    return float(np.max(np.abs(left - exact))), float(np.max(np.abs(right - exact)))


@pytest.mark.parametrize(("scheme", "order"), [("first", 1), ("eno2", 2), ("weno3", 2),
                                               ("weno5", 5)])
def test_one_sided_derivatives_converge_at_the_scheme_order(scheme, order):
    with jax.enable_x64(True):
        coarse, fine = derivative_errors(scheme, 64), derivative_errors(scheme, 128)
    for c, f in zip(coarse, fine, strict=True):
        # WENO3 loses an order at the extrema of sin (a known property), hence 2 there
        assert np.log2(c / f) > order - 0.3, (scheme, c, f)


def test_linear_data_gives_the_exact_slope_with_every_scheme():
    grid = Grid.over_box(("z",), (-1.0,), (1.0,), (11,), (False,), "float32")
    for scheme in GHOSTS:
        padded = grid.pad(2.5 * grid.axes[0] + 10.0, 0, GHOSTS[scheme])
        for d in one_sided(scheme, padded, grid.spacing[0], 0, 11):
            np.testing.assert_allclose(d, 2.5, rtol=1e-5)


@pytest.mark.parametrize("scheme", ["weno3", "weno5"])
@pytest.mark.parametrize("scale", [0.0, 2.0 ** -40, 1.0, 3.0, 1e15])
def test_weno_weights_are_finite_and_scale_free_from_flat_to_huge_data(scheme, scale):
    """float32: the weights normalise the smoothness indicators by a power of two and
    divide once for both sides, so a flat V (every indicator zero), kinks (some zero, some
    not) and tiny or huge values give finite derivatives, `scale` times those of V (a
    periodic axis: its ghost cells wrap, where a wall's would not scale with V)."""
    grid = Grid.over_box(("z",), (0.0,), (2 * np.pi,), (48,), (True,), "float32")
    z = grid.axes[0]
    shape = np.abs(np.sin(z)) + 0.3 * np.cos(2 * z)

    def derivatives(values):
        padded = grid.pad(values.astype(np.float32), 0, GHOSTS[scheme])
        return np.asarray(one_sided(scheme, padded, grid.spacing[0], 0, 48))

    unit, scaled = derivatives(shape), derivatives(np.float32(scale) * shape)
    assert np.all(np.isfinite(scaled))
    np.testing.assert_allclose(scaled, np.float32(scale) * unit, rtol=1e-4,
                               atol=1e-5 * scale)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.just(0.0), st.floats(0.0, 1e30),
                          st.floats(0.0, 1e-20)), min_size=3, max_size=3))
def test_a_weno5_denominator_stays_where_one_shared_division_is_safe(raw):
    """The two sides of a point share one reciprocal, of the product of their weight
    denominators: each lies in [4e-14, 16] for any indicators (floored at 1e-30, as
    _weno5 makes them), so the product is a normal float32."""
    b = [np.float32(x) + np.float32(1e-30) for x in raw]
    _, den = _weno5_weights((np.float32(1.0),) * 3, tuple(jnp.asarray(x) for x in b))
    assert 4e-14 <= float(den) <= 16.0, (raw, float(den))


def test_ghost_cells_outside_the_box_are_outside_every_set():
    grid = Grid.over_box(("z",), (-1.0,), (1.0,), (11,), (False,), "float32")
    padded = np.asarray(grid.pad(np.full(11, -3.0, dtype=np.float32), 0, 3))
    np.testing.assert_allclose(padded[:3], [0.6, 0.4, 0.2], rtol=1e-6)  # k cells out: k * 0.2
    np.testing.assert_allclose(padded[-3:], [0.2, 0.4, 0.6], rtol=1e-6)
    periodic = Grid.over_box(("z",), (0.0,), (1.0,), (4,), (True,), "float32")
    np.testing.assert_array_equal(periodic.pad(np.arange(4.0), 0, 2), [2, 3, 0, 1, 2, 3, 0, 1])


def two_input_system() -> HJSystem:
    """z1' = z2 + z1 u1 - d, z2' = u1 + 2 u2 + z1 d; u in [-1, 2] x [0, 1], d in [-0.5, 0.5]."""
    return HJSystem(
        state_names=("a", "b"), input_names=("u1", "u2"), dist_names=("d",),
        state_lo=np.array([-2.0, -2.0]), state_hi=np.array([2.0, 2.0]), periodic=(False, False),
        u_lo=np.array([-1.0, 0.0]), u_hi=np.array([2.0, 1.0]),
        d_lo=np.array([-0.5]), d_hi=np.array([0.5]), affine=True,
        drift=lambda z: [z[1] + 0 * z[0], 0 * z[0] + 0 * z[1]],
        input_gain=lambda z: [[z[0] + 0 * z[1], 0.0], [1.0, 2.0]],
        dist_gain=lambda z: [[-1.0], [z[0] + 0 * z[1]]],
        flow=lambda zs, us, ds: [zs[1] + zs[0] * us[0] - ds[0], us[0] + 2 * us[1] + zs[0] * ds[0]],
    )


def brute_force(system: HJSystem, zs, p):
    best = None
    for u in itertools.product(*zip(system.u_lo, system.u_hi, strict=True)):
        worst = None
        for d in itertools.product(*zip(system.d_lo, system.d_hi, strict=True)):
            f = system.flow(zs, u, d)
            value = sum(pi * fi for pi, fi in zip(p, f, strict=True))
            worst = value if worst is None else np.maximum(worst, value)
        best = worst if best is None else np.minimum(best, worst)
    return best


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_closed_form_hamiltonian_is_min_over_u_of_max_over_d(seed):
    system = two_input_system()
    grid = Grid.over_box(system.state_names, system.state_lo, system.state_hi, (9, 7),
                         system.periodic, "float64")
    zs = np.meshgrid(*grid.axes, indexing="ij")
    p = list(np.random.default_rng(seed).normal(size=(2, 9, 7)))
    affine = build_hamiltonian(system, grid, "float64")
    vertices = build_hamiltonian(
        HJSystem(**{**system.__dict__, "affine": False}), grid, "float64")
    expected = brute_force(system, zs, p)
    np.testing.assert_allclose(np.asarray(affine.evaluate(p)), expected, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(np.asarray(vertices.evaluate(p)), expected, rtol=1e-5, atol=1e-5)


def test_lax_friedrichs_bounds_are_the_largest_speeds():
    system = two_input_system()
    grid = Grid.over_box(system.state_names, system.state_lo, system.state_hi, (9, 7),
                         system.periodic, "float64")
    a, b = np.meshgrid(*grid.axes, indexing="ij")
    ham = build_hamiltonian(system, grid, "float64")
    # |z2 + z1 u1 - d| <= |z2 + z1/2| + 1.5 |z1| + 0.5;  |u1 + 2 u2 + z1 d| <= 2.5 + 1.5 + 0.5|z1|
    np.testing.assert_allclose(np.broadcast_to(ham.alphas[0], a.shape),
                               np.abs(b + a / 2) + 1.5 * np.abs(a) + 0.5)
    np.testing.assert_allclose(np.broadcast_to(ham.alphas[1], a.shape), 4.0 + 0.5 * np.abs(a))


def test_double_integrator_hamiltonian_is_compact_and_its_step_cfl_stable():
    system = double_integrator()
    grid = Grid.over_box(system.state_names, system.state_lo, system.state_hi, (91, 91),
                         system.periodic, "float32")
    ham = build_hamiltonian(system, grid, "float32")
    assert ham.alphas[0].shape == (1, 91) and ham.alphas[1] == 1.0  # |v| per column, 1
    dx, dv = grid.spacing
    assert ham.cfl_rate == pytest.approx(10 / dx + 1 / dv, rel=1e-6)
    steps, dt = cfl_substeps(1.0, ham.cfl_rate, 0.75)
    assert steps * dt == pytest.approx(1.0) and dt <= 0.75 / ham.cfl_rate < 1.0 / (steps - 1)
