"""1-D problems whose satisfaction sets are known in closed form."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hj import runtime as rt

from .systems import cubic_input_1d, integrator_1d


def assert_interval(values, axis, lo, hi, cells=1.5, period=None):
    """Inside (V <= 0) exactly on [lo, hi] (modulo `period`), except within `cells` grid
    cells of its ends."""
    shifts = np.array([0.0] if period is None else [-period, 0.0, period])[:, None]
    z = axis[None, :] + shifts
    truly = np.any((z >= lo) & (z <= hi), axis=0)
    distance = np.min(np.minimum(np.abs(z - lo), np.abs(z - hi)), axis=0)
    clear = distance > cells * (axis[1] - axis[0])
    assert clear.sum() > 0.8 * len(axis)
    np.testing.assert_array_equal((values <= 0)[clear], truly[clear])


@pytest.mark.parametrize("accuracy", ["first", "eno2", "weno3", "weno5"])
def test_reaching_a_moving_interval(accuracy):
    """z' = u, |u| <= 1; target [c(t) - 1, c(t) + 1] with c(t) = -4 + t/2, horizon 4:
    Sat_t(F target) = [t - 7, 3 - t] (the target outruns nobody, so the tube is exact)."""
    ctx = rt.HJContext(integrator_1d(), 4.0, (201,), accuracy=accuracy,
                       integrator="rk1" if accuracy == "first" else "rk3", time_samples=9)

    def program(c):
        target = rt.intersect(c, rt.halfspace(c, {"z": 1.0, "t": -0.5}, -3.0),
                              rt.halfspace(c, {"z": -1.0, "t": 0.5}, 5.0))
        return {"target": target, "reach": rt.reach(c, target, rt.universe(c))}

    result = rt.realize(ctx, program)
    assert result["target"].tube.shape == (9, 201)
    axis = ctx.grid.axes[0]
    for k, t in enumerate(ctx.times):
        assert_interval(result["target"].tube[k], axis, -5 + t / 2, -3 + t / 2, cells=0.01)
        assert_interval(result["reach"].tube[k], axis, t - 7, 3 - t)


def test_periodic_axis_wraps():
    """theta' = 1 + u, |u| <= 1/2 on [0, 2 pi): within 2 s every displacement in [0, 3]
    is possible, so Sat_0(F [0.2, 0.6]) is [0.2 - 3, 0.6] modulo 2 pi (across 0)."""
    two_pi = 2 * np.pi
    system = integrator_1d(0.0, two_pi, u_max=0.5, periodic=True, drift=1.0)
    ctx = rt.HJContext(system, 2.0, (180,), accuracy="weno5", time_samples=5)
    result = rt.realize(ctx, lambda c: {"r": rt.reach(c, rt.box(c, {"z": (0.2, 0.6)}),
                                                       rt.universe(c))})["r"]
    assert_interval(result.values, ctx.grid.axes[0], 0.2 - 3.0, 0.6, period=two_pi)
    assert result.contains([two_pi - 1.0]) and result.contains([two_pi + 0.3])
    assert not result.contains([1.0])
    assert not result.touches_boundary()  # a periodic axis has no boundary


def test_disturbance_opposes_the_control():
    """z' = u + d, |u| <= 1, |d| <= 1/2: the net authority is 1/2, so in 4 s
    Sat_0(F [-1, 1]) = [-3, 3] and Sat_0(G [-5, 5]) is all of [-5, 5]."""
    ctx = rt.HJContext(integrator_1d(d_max=0.5), 4.0, (201,), accuracy="weno5", time_samples=5)
    result = rt.realize(ctx, lambda c: {
        "reach": rt.reach(c, rt.box(c, {"z": (-1.0, 1.0)}), rt.universe(c)),
        "stay": rt.rci(c, rt.box(c, {"z": (-5.0, 5.0)}))})
    axis = ctx.grid.axes[0]
    assert_interval(result["reach"].values, axis, -3.0, 3.0)
    assert_interval(result["stay"].values, axis, -5.0, 5.0)


def test_disturbance_stronger_than_the_control_wins():
    """|u| <= 1/2 against |d| <= 1: nothing outside the target can be steered into it,
    and a strip is not kept: Sat_0(G [-5, 5]) shrinks by (1 - 1/2) * 4 = 2 on each side."""
    system = integrator_1d(u_max=0.5, d_max=1.0)
    ctx = rt.HJContext(system, 4.0, (201,), accuracy="weno5", time_samples=5)
    result = rt.realize(ctx, lambda c: {
        "reach": rt.reach(c, rt.box(c, {"z": (-1.0, 1.0)}), rt.universe(c)),
        "stay": rt.rci(c, rt.box(c, {"z": (-5.0, 5.0)}))})
    axis = ctx.grid.axes[0]
    assert_interval(result["reach"].values, axis, -1.0, 1.0)
    assert_interval(result["stay"].values, axis, -3.0, 3.0)


def test_vertex_hamiltonian_of_a_monotone_system_matches_the_affine_one():
    """z' = u^3 with |u| <= 1 reaches exactly like z' = u (extremes at the vertices)."""
    program = lambda c: {"r": rt.reach(c, rt.box(c, {"z": (-1.0, 1.0)}), rt.universe(c))}  # noqa: E731
    results = []
    for system in (cubic_input_1d(), integrator_1d()):
        ctx = rt.HJContext(system, 4.0, (201,), accuracy="weno5", time_samples=5)
        results.append(rt.realize(ctx, program)["r"])
    np.testing.assert_allclose(results[0].tube, results[1].tube, atol=1e-5)
    assert_interval(results[0].values, ctx.grid.axes[0], -5.0, 5.0)


def test_three_dimensional_product_of_independent_systems():
    """x' = v, v' = u1 and y' = u2 are independent, so G (p_x & p_y) in 3-D is the
    intersection of the 2-D and 1-D answers (checks the n-D stencils and Hamiltonian)."""
    from pyspect_compiler.dynamics.model import HJSystem

    from .systems import double_integrator

    planar, line = double_integrator(), integrator_1d(u_max=0.5)
    both = HJSystem(
        state_names=("x", "v", "y"), input_names=("u1", "u2"), dist_names=(),
        state_lo=np.array([-100.0, -10.0, -10.0]), state_hi=np.array([100.0, 10.0, 10.0]),
        periodic=(False, False, False),
        u_lo=np.array([-1.0, -0.5]), u_hi=np.array([1.0, 0.5]), d_lo=np.zeros(0), d_hi=np.zeros(0),
        affine=True,
        drift=lambda z: [z[1], 0.0, 0.0],
        input_gain=lambda z: [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        dist_gain=lambda z: [[], [], []],
    )
    options = {"accuracy": "weno5", "time_samples": 5}
    ctx3 = rt.HJContext(both, 8.0, (41, 21, 21), **options)
    ctx2 = rt.HJContext(planar, 8.0, (41, 21), **options)
    ctx1 = rt.HJContext(line, 8.0, (21,), **options)
    three = rt.realize(ctx3, lambda c: {"r": rt.rci(c, rt.box(c, {"x": (-50.0, 50.0),
                                                                  "y": (-4.0, 4.0)}))})["r"]
    two = rt.realize(ctx2, lambda c: {"r": rt.rci(c, rt.box(c, {"x": (-50.0, 50.0)}))})["r"]
    one = rt.realize(ctx1, lambda c: {"r": rt.rci(c, rt.box(c, {"z": (-4.0, 4.0)}))})["r"]
    product = np.maximum(two.tube[:, :, :, None], one.tube[:, None, None, :])
    assert np.mean((three.tube <= 0) == (product <= 0)) >= 0.995
    assert three.fraction() == pytest.approx(two.fraction() * one.fraction(), abs=0.01)


def test_the_compiled_model_of_the_paper_spec_runs_like_the_hand_built_one():
    """specs/double_integrator.spec through the front end and dynamics.hj_system gives the
    same value function as the HJSystem built by hand (the runtime's input contract)."""
    from pathlib import Path

    from dynamics.hj import hj_system

    from pyspect_compiler.frontend import parse_file

    from .systems import double_integrator

    spec = Path(__file__).resolve().parents[3] / "specs" / "double_integrator.spec"
    program = lambda c: {"safe": rt.rci(c, rt.box(c, {"x": (-50.0, 50.0)}))}  # noqa: E731
    values = []
    for model in (hj_system(parse_file(spec).system), double_integrator()):
        ctx = rt.HJContext(model, 40.0, (31, 31), accuracy="first", integrator="rk1")
        values.append(rt.realize(ctx, program)["safe"].tube)
    np.testing.assert_allclose(values[0], values[1], atol=1e-4)
