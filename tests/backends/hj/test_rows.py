"""Stepping on rows wider than the grid (runtime/rows.py) gives the grid's own values.

The extra cells only change how LLVM vectorizes the step: every solve that steps in
place (reach, rci, a time-varying constraint and target, a tube constraint, the windows,
traced params) must give bit for bit what it gives on rows of the grid's width, and no
value in the extra cells, NaN included, may reach a grid cell.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pyspect_compiler.backends.hj import runtime as rt
from pyspect_compiler.backends.hj.runtime.integrators import Buffers
from pyspect_compiler.backends.hj.runtime.rows import Rows, step_width
from pyspect_compiler.dynamics.model import HJSystem

from .systems import double_integrator, integrator_1d


@pytest.mark.parametrize("n, width", [
    (31, 33), (45, 49), (61, 65), (79, 81), (91, 97), (92, 97), (96, 97), (127, 129),
    (97, 97), (33, 33),                  # one cell past whole vectors already
    (11, 11), (15, 15), (101, 101),      # padding would add more than a tenth or 6 cells
    (128, 128), (241, 241), (361, 361),  # long rows keep their width
])
def test_step_width(n, width):
    assert step_width(n) == width == step_width(n, "first")


@pytest.mark.parametrize("n, width", [
    (31, 32), (45, 48), (79, 80), (91, 96), (121, 128), (151, 160), (361, 368), (721, 736),
    (32, 32), (96, 96),                  # whole vectors already
    (57, 57), (101, 101), (113, 113),    # padding would add more than a tenth of the row
    (9, 9),
])
@pytest.mark.parametrize("accuracy", ["eno2", "weno3", "weno5"])
def test_the_wider_stencils_step_on_whole_vectors(n, width, accuracy):
    assert step_width(n, accuracy) == width


def _program(c):
    box, universe, empty = rt.box(c, {"x": (-50.0, 50.0)}), rt.universe(c), rt.empty(c)
    goal = rt.box(c, {"x": (-20.0, 20.0), "v": (-2.0, 2.0)})
    moving = rt.halfspace(c, {"x": 1.0, "t": 1.0}, 60.0)   # x <= 60 - t
    return {
        "G p": rt.rci(c, box),
        "F goal": rt.reach(c, goal, universe),
        "G F goal": rt.rci(c, rt.reach(c, goal, box)),            # a tube as the constraint
        "G moving": rt.rci(c, moving),                            # a function of t
        "moving U goal": rt.reach(c, goal, rt.intersect(c, moving, box)),
        "F[2,4] goal": rt.pre_for(c, rt.until_for(c, goal, universe, 2.0), universe, empty,
                                  2.0, strong=True),
        "G[0,4] p": rt.always_for(c, box, 4.0),
    }


def _context(params=None, accuracy: str = "first") -> rt.HJContext:
    return rt.HJContext(double_integrator(), 8.0, (31, 31), accuracy=accuracy,
                        integrator="rk1" if accuracy == "first" else "rk3", time_samples=5,
                        params=params)


def _solve(params=None, accuracy: str = "first"):
    ctx = _context(params, accuracy)
    return {name: r.tube for name, r in rt.realize(ctx, _program).items()}


def _grid_width_rows(monkeypatch):
    monkeypatch.setattr(rt.HJContext, "rows",
                        property(lambda self: Rows(self.grid.shape[-1], self.grid.shape[-1])))


@pytest.mark.parametrize("params", [None, {"unused": 1.0}])  # with params, traced numbers
def test_wider_rows_give_the_grids_values(monkeypatch, params):
    assert _context(params).steps_in_place and _context(params).rows.width == 33
    wide = _solve(params)
    _grid_width_rows(monkeypatch)
    plain = _solve(params)
    for name in plain:
        np.testing.assert_array_equal(wide[name], plain[name], err_msg=name)


@pytest.mark.parametrize("accuracy", ["eno2", "weno3", "weno5"])
def test_wider_stencils_on_wider_rows_give_the_grids_values(monkeypatch, accuracy):
    """Not in place: the slopes (Grid.slopes) run over the wider rows, their ghost slopes
    written at the grid's end."""
    assert not _context(None, accuracy).steps_in_place
    assert _context(None, accuracy).rows.width == 32
    wide = _solve(None, accuracy)
    _grid_width_rows(monkeypatch)
    plain = _solve(None, accuracy)
    for name in plain:
        np.testing.assert_array_equal(wide[name], plain[name], err_msg=name)


def _turning(open_x: bool) -> HJSystem:
    """x' = cos(h), h' = u: h, the rows' axis, is periodic (its ends wrap); x open or not."""
    return HJSystem(
        state_names=("x", "h"), input_names=("u",), dist_names=(),
        state_lo=np.array([-2.0, -np.pi]), state_hi=np.array([2.0, np.pi]),
        periodic=(False, True), u_lo=np.array([-1.0]), u_hi=np.array([1.0]),
        d_lo=np.zeros(0), d_hi=np.zeros(0), affine=True,
        drift=lambda z: [np.cos(z[1]), 0.0 * z[0]],
        input_gain=lambda z: [[0.0], [1.0]], dist_gain=lambda z: [[], []],
        open_axes=(open_x, False))


@pytest.mark.parametrize("open_x, accuracy", [(False, "first"), (True, "first"),
                                              (False, "weno5"), (True, "weno5")])
def test_a_periodic_row_axis_wraps_at_the_grids_end(monkeypatch, open_x, accuracy):
    def solve():
        ctx = rt.HJContext(_turning(open_x), 2.0, (21, 31), accuracy=accuracy,
                           integrator="rk1", time_samples=3)
        return rt.realize(ctx, lambda c: {
            "G": rt.rci(c, rt.box(c, {"x": (-1.5, 1.5)})),
            "F": rt.reach(c, rt.box(c, {"x": (-0.3, 0.3), "h": (0.0, 1.0)}), rt.universe(c))})

    assert rt.HJContext(_turning(open_x), 2.0, (21, 31),
                        accuracy=accuracy).rows.width == (33 if accuracy == "first" else 32)
    wide = solve()
    _grid_width_rows(monkeypatch)
    plain = solve()
    for name in plain:
        np.testing.assert_array_equal(wide[name].tube, plain[name].tube, err_msg=name)


@pytest.mark.parametrize("accuracy", ["first", "weno5"])  # in place, and not
def test_nothing_reads_the_extra_cells(monkeypatch, accuracy):
    """NaN in every extra cell at the start of each solve changes no grid value."""
    plain = _solve(None, accuracy)
    hold = Buffers.hold

    def hold_nan(self, v):
        held = hold(self, v)
        if self.width == self.shape[-1]:
            return held
        n = self.shape[-1]
        if not self.in_place:
            return held.at[..., n:].set(jnp.nan)
        return tuple(buffer.at[..., n:].set(jnp.nan) for buffer in held)

    monkeypatch.setattr(Buffers, "hold", hold_nan)
    poisoned = _solve(None, accuracy)
    for name in plain:
        assert np.all(np.isfinite(poisoned[name])), name
        np.testing.assert_array_equal(poisoned[name], plain[name], err_msg=name)


def test_widen_pads_only_arrays_along_the_rows():
    rows = Rows(4, 6)
    grid = jnp.arange(8.0).reshape(2, 4)
    np.testing.assert_array_equal(rows.widen(grid), [[0, 1, 2, 3, 3, 3], [4, 5, 6, 7, 7, 7]])
    column = jnp.ones((2, 1))
    assert rows.widen(column) is column and rows.widen(2.5) == 2.5
    tube = jnp.zeros((3, 2, 4))
    assert rows.widen(tube).shape == (3, 2, 6)


@pytest.mark.parametrize("constraint, width", [
    (lambda c: rt.box(c, {"x": (-50.0, 50.0)}), 33),                        # static
    (lambda c: rt.reach(c, rt.box(c, {"x": (-9.0, 9.0)}), rt.universe(c)), 33),  # a tube
    (lambda c: rt.halfspace(c, {"x": 1.0, "t": 1.0}, 60.0), 31),            # a function of t
])
def test_which_solves_step_on_wider_rows(monkeypatch, constraint, width):
    """A function of t would be padded inside every step (rows.py): grid rows for it."""
    widths = []
    init = Buffers.__init__

    def recording(self, in_place, shape, width=None):
        init(self, in_place, shape, width)
        widths.append(self.width)

    monkeypatch.setattr(Buffers, "__init__", recording)
    rt.realize(_context(), lambda c: {"G": rt.rci(c, constraint(c))})
    assert widths[-1] == width


def test_only_float32_2d_grids_step_on_wider_rows():
    def width(system, grid, **options):
        return rt.HJContext(system, 1.0, grid, integrator="rk1", **options).rows.width

    assert width(double_integrator(), (31, 31), accuracy="first") == 33
    assert width(double_integrator(), (31, 31), accuracy="weno5") == 32
    with jax.enable_x64(True):  # else the float64 context turns x64 on for every later test
        assert width(double_integrator(), (31, 31), accuracy="first", dtype="float64") == 31
    assert width(integrator_1d(), (31,), accuracy="first") == 31


@given(st.integers(min_value=3, max_value=4096))
def test_a_wider_row_is_one_cell_past_whole_vectors_and_a_few_cells_more(n):
    width = step_width(n)
    assert width == n or (width % 16 == 1 and 0 < width - n <= min(6, n // 10) and n < 128)


@given(st.integers(min_value=3, max_value=4096), st.sampled_from(["eno2", "weno3", "weno5"]))
def test_a_wider_stencils_row_is_whole_vectors_at_most_a_tenth_wider(n, accuracy):
    width = step_width(n, accuracy)
    assert width == n or (width % 16 == 0 and 0 < width - n <= n // 10)
    assert width > n or n % 16 == 0 or n + (-n) % 16 - n > n // 10
