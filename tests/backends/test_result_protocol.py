"""Both backends' results implement the result protocol (backends/result.py) that run,
compare and the plots use: every member, with a signature that takes the protocol's
arguments, answering consistently with the result's own queries."""

from __future__ import annotations

import inspect
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.backends.result import GridPlane, GridView, Polygons, Report, SetResult

DI = str(Path(__file__).resolve().parents[2] / "specs" / "double_integrator.spec")
SMALL_HJ = {"grid": (41, 41), "accuracy": "first", "integrator": "rk1", "time_samples": 11}


@pytest.fixture(scope="module")
def results() -> dict[str, SetResult]:
    hj = compile_spec(DI, backend="hj", spec="safe", options=SMALL_HJ).run()["safe"]
    hz = compile_spec(DI, backend="hz", spec="safe").run()["safe"]
    return {"hj": hj, "hz": hz}


def protocol_members() -> dict[str, object]:
    """name -> the protocol's function (or None for a data member)."""
    members = {name: None for name in SetResult.__annotations__}
    members.update({name: f for name, f in vars(SetResult).items()
                    if inspect.isfunction(f) and not name.startswith("_")})
    return members


def test_the_protocol_has_what_commands_and_plots_need():
    assert set(protocol_members()) == {"draws_over_time", "contains", "inside", "fraction",
                                       "report", "save", "grid_view", "plane", "time_samples",
                                       "policy"}


@pytest.mark.parametrize("backend", ["hj", "hz"])
def test_every_member_is_implemented_with_a_compatible_signature(results, backend):
    result = results[backend]
    assert isinstance(result, SetResult)
    for name, spec in protocol_members().items():
        impl = getattr(result, name)
        if spec is None:
            assert isinstance(impl, bool), name
            continue
        params = list(inspect.signature(spec).parameters.values())[1:]  # without self
        positional = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
        keyword = [p.name for p in params if p.kind is p.KEYWORD_ONLY]
        signature = inspect.signature(impl)
        signature.bind(*positional, **{k: None for k in keyword})  # as positional arguments
        signature.bind(**{k: None for k in positional + keyword})  # and by name
        assert all(p.default is not p.empty for p in signature.parameters.values()
                   if p.name not in positional), name  # nothing else is required


def boundary_sample() -> np.ndarray:
    rng = np.random.default_rng(3)
    return np.column_stack([rng.uniform(-60, 60, 40), rng.uniform(-10, 10, 40)])


@pytest.mark.parametrize("backend", ["hj", "hz"])
def test_inside_agrees_with_contains(results, backend):
    result, points = results[backend], boundary_sample()
    inside = result.inside(points)
    assert inside.dtype == bool and 5 < inside.sum() < 35
    assert inside.tolist() == [result.contains(p) for p in points]


def test_reports_carry_each_backends_size(results):
    hj, hz = results["hj"].report(), results["hz"].report()
    assert isinstance(hj, Report) and isinstance(hz, Report)
    # G p reaches the faces v = +-10 of the grid (|x| small, the vehicle can still brake)
    assert hj.fields == {"fraction": results["hj"].fraction(), "touches_boundary": True}
    assert (hj.lines, hj.brief) == ((), f"{hj.fields['fraction']:.4f} of grid")
    assert hj.warnings == ("warning: the set touches the grid boundary; values there are"
                           " extrapolated",)
    assert hz.fields == {"n_gc": 242, "n_gb": 0, "n_c": 160}
    assert hz.lines == ("size: 242 continuous generators, 0 binary generators, 160 constraints",)
    assert hz.brief == "242 gc / 0 gb / 160 c" and hz.warnings == ()


def test_grid_views_and_fractions(results):
    hj, hz = results["hj"], results["hz"]
    view = hj.grid_view(0.0)
    assert isinstance(view, GridView) and view.points().shape == (41 * 41, 2)
    assert float(np.mean(view.inside())) == hj.fraction() == hj.fraction(grid_shape=(41, 41))
    with pytest.raises(ValueError, match="counts its own grid"):
        hj.fraction(grid_shape=(11, 11))
    assert hz.grid_view(0.0) is None
    with pytest.raises(ValueError, match="no grid of its own"):
        hz.fraction()
    axes = [np.linspace(-100, 100, 11), np.linspace(-10, 10, 11)]
    points = GridView(tuple(axes), np.zeros((11, 11))).points()
    assert hz.fraction(grid_shape=(11, 11)) == pytest.approx(np.mean(hz.inside(points)))


def test_planes_and_time_samples(results):
    hj, hz = results["hj"], results["hz"]
    grid = hj.plane(0.0, (0, 1), {})
    assert isinstance(grid, GridPlane) and grid.values.shape == (41, 41)
    np.testing.assert_array_equal(grid.values, hj.at(0.0))
    np.testing.assert_array_equal(hj.plane(0.0, (1, 0), {}).values, hj.at(0.0).T)
    polygons = hz.plane(0.0, (0, 1), {})
    assert isinstance(polygons, Polygons) and polygons.polygons
    assert all(abs(p[:, 0]).max() <= 50 + 1e-6 for p in polygons.polygons)  # inside p
    np.testing.assert_allclose(hj.time_samples(), np.linspace(0, 40, 11))
    np.testing.assert_allclose(hz.time_samples(), np.arange(81) * 0.5)
    assert hj.draws_over_time and not hz.draws_over_time


def test_the_protocol_module_imports_neither_jax_nor_scipy():
    code = ("import sys, pyspect_compiler.backends.result; "
            "print(sorted(m for m in ('jax', 'scipy') if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"
