"""hj_system: control-affine (Dubins), monotone-vertex (bicycle), and the rejections."""

from __future__ import annotations

import jax
import numpy as np
import pytest

from pyspect_compiler.diagnostics import CompileError, Span

from .exprs import FILE, col, equation_span, system
from .hj import hj_system

L = 2.5
BICYCLE = dict(
    states={"x": (-10, 10), "y": (-10, 10), "theta": (-np.pi, np.pi), "v": (-2, 5)},
    equations={"x": "v*cos(theta)", "y": "v*sin(theta)", "theta": "v*tan(delta)/L",
               "v": "a"},
    inputs={"delta": (-0.3, 0.3), "a": (-1, 1)}, consts={"L": L}, periodic=("theta",))


def bicycle_numpy(x, y, theta, v, delta, a):
    return [v * np.cos(theta), v * np.sin(theta), v * np.tan(delta) / L, a + 0 * x]


def random_states(rng, sys, n):
    return [rng.uniform(s.lo, s.hi, n) for s in sys.states]


def test_bicycle_is_accepted_as_monotone_and_flow_matches_numpy() -> None:
    sys = system(**BICYCLE)
    model = hj_system(sys)
    assert not model.affine and model.drift is None and model.input_gain is None
    assert model.state_names == ("x", "y", "theta", "v")
    assert model.input_names == ("delta", "a") and model.dist_names == ()
    assert model.periodic == (False, False, True, False)
    np.testing.assert_allclose(model.state_lo, [-10, -10, -np.pi, -2])
    np.testing.assert_allclose(model.u_hi, [0.3, 1])
    rng = np.random.default_rng(3)
    zs = random_states(rng, sys, 300)
    us = [rng.uniform(-0.3, 0.3, 300), 0.5]
    got = model.flow(zs, us, [])
    for g, ref in zip(got, bicycle_numpy(*zs, *us), strict=True):
        assert g.shape == (300,)
        np.testing.assert_allclose(np.asarray(g), ref, rtol=1e-5, atol=1e-5)


def test_bicycle_optimum_over_the_input_box_is_at_a_vertex() -> None:
    # the property the acceptance stands for, checked by brute force in numpy
    rng = np.random.default_rng(4)
    zs = random_states(rng, system(**BICYCLE), 200)
    p = rng.normal(size=(4, 200))
    delta, a = np.meshgrid(np.linspace(-0.3, 0.3, 41), np.linspace(-1, 1, 41))
    def best(inputs):
        return np.max([np.sum(p * np.array(bicycle_numpy(*zs, d, u)), axis=0)
                       for d, u in inputs], axis=0)

    dense = best(zip(delta.ravel(), a.ravel(), strict=True))
    vertices = best([(d, u) for d in (-0.3, 0.3) for u in (-1, 1)])
    np.testing.assert_allclose(dense, vertices, rtol=1e-12)


DUBINS = dict(
    states={"x": (-5, 5), "y": (-5, 5), "theta": (-np.pi, np.pi)},
    equations={"x": "V*cos(theta) + b", "y": "V*sin(theta)", "theta": "w"},
    inputs={"w": (-1, 1)}, dists={"b": (-0.2, 0.2)}, consts={"V": 1.5}, periodic=("theta",))


def _sparse_grid(model, n=(4, 5, 6)):
    axes = [np.linspace(lo, hi, k) for lo, hi, k in zip(model.state_lo, model.state_hi, n,
                                                         strict=True)]
    return np.meshgrid(*axes, indexing="ij", sparse=True), (4, 5, 6)


def test_dubins_is_affine_with_drift_and_gains_matching_numpy() -> None:
    model = hj_system(system(**DUBINS))
    assert model.affine
    zs, shape = _sparse_grid(model)
    x, y, theta = zs
    drift = model.drift(zs)
    gain = model.input_gain(zs)
    dist = model.dist_gain(zs)
    expected_drift = [1.5 * np.cos(theta) + 0 * x + 0 * y, 1.5 * np.sin(theta) + 0 * x + 0 * y,
                      np.zeros(shape)]
    for got, ref in zip(drift, expected_drift, strict=True):
        assert got.shape == shape  # a constant 0 still comes back grid-shaped
        np.testing.assert_allclose(np.asarray(got), ref, rtol=1e-6, atol=1e-6)
    assert [len(row) for row in gain] == [1, 1, 1] and [len(row) for row in dist] == [1, 1, 1]
    for got, ref in zip([g[0] for g in gain] + [d[0] for d in dist], [0, 0, 1, 1, 0, 0],
                        strict=True):
        assert got.shape == shape
        np.testing.assert_array_equal(np.asarray(got), np.full(shape, ref))
    np.testing.assert_allclose(model.d_lo, [-0.2])


def test_dubins_flow_equals_drift_plus_gains_and_runs_under_jit() -> None:
    model = hj_system(system(**DUBINS))
    zs, _ = _sparse_grid(model)
    flow = jax.jit(lambda zs, u, d: model.flow(zs, [u], [d]))(zs, 0.7, -0.1)
    drift, gain, dist = model.drift(zs), model.input_gain(zs), model.dist_gain(zs)
    for i in range(3):
        expected = drift[i] + gain[i][0] * 0.7 + dist[i][0] * -0.1
        np.testing.assert_allclose(np.asarray(flow[i]), np.asarray(expected), atol=1e-6)


def test_same_nonlinear_function_in_two_equations_is_accepted() -> None:
    sys = system(states={"x": (-1, 1), "y": (-1, 1)},
                 equations={"x": "u^3 + x", "y": "-2*u^3*y + tan(d) + d"},
                 inputs={"u": (-1, 1)}, dists={"d": (-0.5, 0.5)})
    model = hj_system(sys)
    assert not model.affine
    out = model.flow([np.float32(0.5), np.float32(-0.25)], [0.5], [0.1])
    np.testing.assert_allclose([float(o) for o in out],
                               [0.125 + 0.5, -2 * 0.125 * -0.25 + np.tan(0.1) + 0.1], rtol=1e-6)


NO_CLOSED_FORM = "the optimal input has no closed form"


def _rejection(states, equations, inputs, dists=None):
    with pytest.raises(CompileError) as info:
        hj_system(system(states=states, equations=equations, inputs=inputs, dists=dists))
    assert info.value.hint.startswith("HJ needs dynamics that are control-affine")
    return info.value


def test_non_monotone_input_is_rejected_at_the_term() -> None:
    text = "x + sin(u)"
    err = _rejection({"x": (-1, 1)}, {"x": text}, {"u": (-2, 2)})
    assert err.message == ("the input 'u' on [-2, 2] enters through sin(u), which is not "
                           f"monotone in it for every state; {NO_CLOSED_FORM}")
    assert err.span == col(text, "sin(u)")
    # and indeed the optimum is inside the box: p = 1 at any x picks u = pi/2
    us = np.linspace(-2, 2, 401)
    assert np.sin(us).max() > max(np.sin(-2), np.sin(2)) + 0.05


def test_tan_across_its_pole_is_rejected() -> None:
    text = "v*tan(delta)"
    err = _rejection({"v": (0, 1)}, {"v": text}, {"delta": (-2, 2)})
    assert err.message.startswith("the input 'delta' on [-2, 2] enters through tan(delta)")
    assert err.span == col(text, "tan(delta)")


def test_input_whose_monotonicity_depends_on_the_state_range_is_rejected() -> None:
    text = "sin(theta + u)"
    err = _rejection({"theta": (-3, 3)}, {"theta": text}, {"u": (-0.1, 0.1)})
    assert err.span == col(text, text)


def test_input_mixed_with_disturbance_is_rejected() -> None:
    text = "x + u*d"
    err = _rejection({"x": (-1, 1)}, {"x": text}, {"u": (-1, 1)}, {"d": (-0.1, 0.1)})
    assert err.message == ("the input 'u' on [-1, 1] and the disturbance 'd' on [-0.1, 0.1] "
                           f"enter jointly through u*d; {NO_CLOSED_FORM}")
    assert err.span == col(text, "u*d")


def test_input_through_different_functions_in_two_equations_is_rejected() -> None:
    err = _rejection({"x": (-1, 1), "y": (-1, 1)}, {"x": "u^3", "y": "x + u"}, {"u": (-1, 1)})
    assert err.message == ("the input 'u' on [-1, 1] enters two equations through different "
                           f"functions, u^3 and u; {NO_CLOSED_FORM}")


def test_discrete_time_system_is_rejected() -> None:
    sys = system(states={"x": (-1, 1)}, equations={"x": "x + u"}, inputs={"u": (-1, 1)},
                 kind="+")
    with pytest.raises(CompileError) as info:
        hj_system(sys)
    assert info.value.message == "HJ needs continuous-time dynamics"
    assert info.value.span == equation_span(0)


def test_time_varying_dynamics_are_rejected() -> None:
    text = "u*sin(t)"
    with pytest.raises(CompileError) as info:
        hj_system(system(states={"x": (-1, 1)}, equations={"x": text}, inputs={"u": (-1, 1)}))
    assert info.value.message == "the dynamics of 'x' depend on the time 't'"
    assert info.value.span == Span(FILE, 1, 7, 1, 8)
