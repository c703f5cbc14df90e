"""HJSystem instances built directly (no spec text) and the analytic sets they have."""

from __future__ import annotations

import numpy as np

from pyspect_compiler.dynamics.model import HJSystem

EMPTY = np.zeros(0)


def double_integrator(a_max: float = 1.0) -> HJSystem:
    """x' = v, v' = u, |u| <= a_max on [-100, 100] x [-10, 10] (the paper's example)."""
    return HJSystem(
        state_names=("x", "v"), input_names=("u",), dist_names=(),
        state_lo=np.array([-100.0, -10.0]), state_hi=np.array([100.0, 10.0]),
        periodic=(False, False),
        u_lo=np.array([-a_max]), u_hi=np.array([a_max]), d_lo=EMPTY, d_hi=EMPTY,
        affine=True,
        drift=lambda z: [z[1], 0.0 * z[0]],
        input_gain=lambda z: [[0.0], [1.0]],
        dist_gain=lambda z: [[], []],
    )


def integrator_1d(lo: float = -10.0, hi: float = 10.0, u_max: float = 1.0,
                  d_max: float = 0.0, periodic: bool = False, drift: float = 0.0) -> HJSystem:
    """z' = drift + u + d with |u| <= u_max, |d| <= d_max."""
    dists = ("d",) if d_max else ()
    return HJSystem(
        state_names=("z",), input_names=("u",), dist_names=dists,
        state_lo=np.array([lo]), state_hi=np.array([hi]), periodic=(periodic,),
        u_lo=np.array([-u_max]), u_hi=np.array([u_max]),
        d_lo=np.array([-d_max]) if d_max else EMPTY, d_hi=np.array([d_max]) if d_max else EMPTY,
        affine=True,
        drift=lambda z: [drift + 0.0 * z[0]],
        input_gain=lambda z: [[1.0]],
        dist_gain=lambda z: [[1.0]] if d_max else [[]],
    )


def cubic_input_1d(u_max: float = 1.0) -> HJSystem:
    """z' = u^3, |u| <= u_max: not affine, monotone in u (vertex Hamiltonian)."""
    return HJSystem(
        state_names=("z",), input_names=("u",), dist_names=(),
        state_lo=np.array([-10.0]), state_hi=np.array([10.0]), periodic=(False,),
        u_lo=np.array([-u_max]), u_hi=np.array([u_max]), d_lo=EMPTY, d_hi=EMPTY,
        affine=False,
        flow=lambda zs, us, ds: [0.0 * zs[0] + us[0] ** 3],
    )


def grid_points(ctx) -> list[np.ndarray]:
    return list(np.meshgrid(*ctx.grid.axes, indexing="ij"))


def stays_in_strip(x, v, half_width: float = 50.0, a_max: float = 1.0):
    """Ground truth of G |x| <= w for the double integrator on an infinite horizon."""
    return (np.abs(x) <= half_width) & (np.abs(x + v * np.abs(v) / (2 * a_max)) <= half_width)


def one_cell_outside(inside_fn, x, v, dx: float, dv: float, samples: int = 9):
    """True where no state within one cell (in each axis) of the grid point is in the set."""
    near = np.zeros(x.shape, dtype=bool)
    for sx in np.linspace(-dx, dx, samples):
        for sv in np.linspace(-dv, dv, samples):
            near |= inside_fn(x + sx, v + sv)
    return ~near
