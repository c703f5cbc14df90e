"""Set values on the grid, and the HJResult queries and saved file."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hj import runtime as rt

from .systems import double_integrator, grid_points, integrator_1d


@pytest.fixture(scope="module")
def ctx():
    return rt.HJContext(double_integrator(), 10.0, (21, 11), time_samples=6)


def realize(ctx, **sets):
    return rt.realize(ctx, lambda c: {name: make(c) for name, make in sets.items()})


def test_box_is_the_signed_distance_and_leaves_unnamed_states_free(ctx):
    r = realize(ctx, b=lambda c: rt.box(c, {"x": (-50.0, 30.0)}))["b"]
    x, v = grid_points(ctx)
    np.testing.assert_allclose(r.values, np.maximum(-50 - x, x - 30), atol=1e-5)
    assert r.tube is None
    assert r.contains({"x": -50.0, "v": 10.0}) and not r.contains({"x": 31.0, "v": 0.0})


def test_periodic_box_wraps_across_the_seam():
    system = integrator_1d(0.0, 2 * np.pi, periodic=True)
    c = rt.HJContext(system, 1.0, (64,))
    r = realize(c, b=lambda c: rt.box(c, {"z": (6.0, 6.6)}))["b"]  # 6.6 - 2 pi = 0.317
    z = c.grid.axes[0]
    np.testing.assert_array_equal(r.values <= 0, (z >= 6.0) | (z <= 6.6 - 2 * np.pi))


def test_halfspace_is_normalised_and_interpolates_exactly(ctx):
    r = realize(ctx, h=lambda c: rt.halfspace(c, {"x": 3.0, "v": 4.0}, 10.0))["h"]
    x, v = grid_points(ctx)
    np.testing.assert_allclose(r.values, (3 * x + 4 * v - 10) / 5, atol=1e-4)
    # multilinear interpolation reproduces a linear function between grid points
    assert r.value_at({"x": 1.234, "v": -2.5}) == pytest.approx((3 * 1.234 - 10 - 10) / 5, abs=1e-4)
    assert r.value_at([200.0, 0.0]) == float("inf")  # outside the state box


def test_time_varying_halfspace_is_a_tube_over_the_time_samples(ctx):
    r = realize(ctx, h=lambda c: rt.halfspace(c, {"x": 1.0, "t": 2.0}, 0.0))["h"]
    x, _ = grid_points(ctx)
    assert r.tube.shape == (6, 21, 11)
    for k, t in enumerate(ctx.times):
        np.testing.assert_allclose(r.tube[k], (x + 2 * t) / np.sqrt(1.0), atol=1e-4)
    np.testing.assert_allclose(r.at(3.0), x + 6.0, atol=1e-4)  # between samples 2 and 4
    assert r.contains({"x": -7.0, "v": 0.0}, t=3.0) and not r.contains({"x": -5.0, "v": 0}, t=3.0)
    with pytest.raises(ValueError, match="outside the horizon"):
        r.at(11.0)


def test_operations_broadcast_static_sets_against_tubes(ctx):
    out = realize(
        ctx,
        u=lambda c: rt.union(c, rt.box(c, {"x": (-10.0, 10.0)}),
                             rt.halfspace(c, {"x": -1.0, "t": 1.0}, -60.0)),
        i=lambda c: rt.intersect(c, rt.box(c, {"v": (-2.0, 2.0)}), rt.box(c, {"x": (0.0, 5.0)})),
        n=lambda c: rt.complement(c, rt.box(c, {"x": (-10.0, 10.0)})),
        all=rt.universe, none=rt.empty,
        not_all=lambda c: rt.complement(c, rt.universe(c)),
    )
    x, v = grid_points(ctx)
    assert out["u"].tube.shape == (6, 21, 11)
    for k, t in enumerate(ctx.times):  # |x| <= 10, or x >= 60 + t
        np.testing.assert_array_equal(out["u"].tube[k] <= 0, (np.abs(x) <= 10) | (x >= 60 + t))
    np.testing.assert_array_equal(out["i"].values <= 0, (np.abs(v) <= 2) & (x >= 0) & (x <= 5))
    np.testing.assert_array_equal(out["n"].values <= 0, np.abs(x) >= 10)
    assert out["all"].fraction() == 1.0 and out["none"].fraction() == 0.0
    assert out["not_all"].fraction() == 0.0
    assert out["all"].touches_boundary() and not out["i"].touches_boundary()


def test_save_writes_axes_value_times_and_the_tube(ctx, tmp_path):
    out = realize(ctx, s=lambda c: rt.box(c, {"x": (-1.0, 1.0)}),
                  t=lambda c: rt.halfspace(c, {"x": 1.0, "t": 1.0}, 0.0))
    for name, keys in (("s", {"axis_x", "axis_v", "value", "times"}),
                       ("t", {"axis_x", "axis_v", "value", "times", "tube"})):
        out[name].save(tmp_path / f"{name}.npz")
        saved = np.load(tmp_path / f"{name}.npz")
        assert set(saved.files) == keys
        np.testing.assert_array_equal(saved["axis_x"], np.linspace(-100, 100, 21))
        np.testing.assert_array_equal(saved["axis_v"], np.linspace(-10, 10, 11))
        np.testing.assert_array_equal(saved["times"], np.linspace(0, 10, 6).astype(np.float32))
        np.testing.assert_array_equal(saved["value"], out[name].at(0.0))
    np.testing.assert_array_equal(np.load(tmp_path / "t.npz")["tube"], out["t"].tube)


def test_contains_checks_the_state_names(ctx):
    r = realize(ctx, a=rt.universe)["a"]
    with pytest.raises(ValueError, match="missing \\['v'\\]"):
        r.contains({"x": 0.0})
    with pytest.raises(ValueError, match="needs 2 values"):
        r.contains([0.0])


def test_realize_traces_a_program_once(ctx):
    calls = []

    def program(c):
        calls.append(1)
        return {"a": rt.rci(c, rt.box(c, {"x": (-50.0, 50.0)}))}

    first, second = rt.realize(ctx, program)["a"], rt.realize(ctx, program)["a"]
    assert len(calls) == 1
    np.testing.assert_array_equal(first.tube, second.tube)


@pytest.mark.parametrize(("option", "value", "message"), [
    ("accuracy", "weno7", "unknown accuracy 'weno7'"),
    ("integrator", "rk4", "unknown integrator 'rk4'"),
    ("dtype", "float16", "unknown dtype 'float16'"),
    ("cfl", 1.5, "cfl must be in"),
    ("time_samples", 1, "time_samples >= 2"),
])
def test_bad_options_are_rejected(option, value, message):
    with pytest.raises(ValueError, match=message):
        rt.HJContext(double_integrator(), 10.0, (21, 11), **{option: value})


def test_grid_must_match_the_states():
    with pytest.raises(ValueError, match="grid has 1 axes for 2 states"):
        rt.HJContext(double_integrator(), 10.0, (21,))


def test_progress_is_reported_per_time_sample_only_for_big_solves(monkeypatch):
    from pyspect_compiler.backends.hj.runtime import solver

    def program(c):
        stay = rt.rci(c, rt.box(c, {"z": (-5.0, 5.0)}))
        return {"a": stay, "b": rt.reach(c, rt.box(c, {"z": (-1.0, 1.0)}), stay)}

    calls = []
    record = lambda *args: calls.append(args)  # noqa: E731
    small = rt.HJContext(integrator_1d(), 4.0, (41,), time_samples=5, progress=record)
    rt.realize(small, program)
    assert calls == []  # a short solve carries no callback
    monkeypatch.setattr(solver, "PROGRESS_MIN_UPDATES", 0)
    big = rt.HJContext(integrator_1d(), 4.0, (41,), time_samples=5, progress=record)
    out = rt.realize(big, program)
    assert sorted(calls) == [(s, k, 4) for s in (1, 2) for k in (1, 2, 3, 4)]
    np.testing.assert_array_equal(out["a"].tube, rt.realize(small, program)["a"].tube)
