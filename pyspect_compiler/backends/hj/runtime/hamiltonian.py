"""Hamiltonians H(z, p) = min_u max_d p . f(z, u, d) over box inputs, and LF bounds.

The dynamics are time-invariant, so every coefficient is evaluated once on the
grid before tracing, compacted (axes along which it is constant are dropped to
length 1, exact zeros are dropped altogether), and embedded as constants. The
Hamiltonian is then generated for the structure at hand: for the double
integrator it is  p_x v - |p_v|, with nothing else computed.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import jax.numpy as jnp
import numpy as np

from ....dynamics.model import HJSystem
from .grid import Grid

Coefficient = np.ndarray | float | None


@dataclass(frozen=True)
class Hamiltonian:
    """A traced Hamiltonian `evaluate(p)` plus its Lax-Friedrichs bounds.

    `alphas[i]` bounds |dH/dp_i| over the input and disturbance boxes at every
    grid point (broadcastable to the grid); `cfl_rate` is
    max_z sum_i alphas[i](z) / spacing[i], so a stable step is cfl / cfl_rate.
    """

    evaluate: Callable[[Sequence], object]
    alphas: tuple[np.ndarray | float, ...]
    cfl_rate: float
    # the numbers `evaluate` reads (a pytree) and evaluator(data, p) == evaluate(p): a program
    # with `param`s passes data and alphas as arguments, so new values need no recompilation
    data: object = None
    evaluator: Callable[[object, Sequence], object] | None = None

    def with_data(self, data: object, alphas: Sequence) -> Hamiltonian:
        """The same Hamiltonian reading other (e.g. traced) numbers of the same structure."""
        evaluator = self.evaluator
        return Hamiltonian(lambda p: evaluator(data, p), tuple(alphas), self.cfl_rate, data,
                           evaluator)


def build_hamiltonian(system: HJSystem, grid: Grid, dtype: str) -> Hamiltonian:
    if system.affine:
        return _affine(system, grid, dtype)
    return _vertices(system, grid, dtype)


def _affine(system: HJSystem, grid: Grid, dtype: str) -> Hamiltonian:
    zs = grid.mesh()
    n = grid.ndim
    drift = [_compact(c, grid, dtype) for c in system.drift(zs)]
    u_gain = _matrix(system.input_gain, zs, n, len(system.input_names), grid, dtype)
    d_gain = _matrix(system.dist_gain, zs, n, len(system.dist_names), grid, dtype)
    (u_mid, u_signed), (d_mid, d_rad) = signed_boxes(system)
    inputs = _input_terms(u_gain, u_mid, u_signed) + _input_terms(d_gain, d_mid, d_rad)
    u_rad = -u_signed  # the Lax-Friedrichs bounds below need magnitudes

    def evaluator(data, p: Sequence):
        return affine_value(p, *data)

    alphas = []
    for i in range(n):
        # max over the boxes of |f_i| = |f_i at the centres| + sum |g_ij| r_j
        at_centre = _add(drift[i], *[_scale(u_gain[i][j], u_mid[j]) for j in range(len(u_mid))],
                         *[_scale(d_gain[i][k], d_mid[k]) for k in range(len(d_mid))])
        spread = _add(*[_scale(np.abs(g), r) for g, r in zip(u_gain[i], u_rad, strict=True)
                        if g is not None],
                      *[_scale(np.abs(g), r) for g, r in zip(d_gain[i], d_rad, strict=True)
                        if g is not None])
        alphas.append(_add(np.abs(at_centre) if at_centre is not None else None, spread))
    return _finish(evaluator, (drift, inputs), alphas, grid, dtype)


def signed_boxes(system: HJSystem) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """((u_mid, u_rad), (d_mid, d_rad)) with the control's radius negated.

    The control minimises and the disturbance maximises p . f, so over a box
    [mid - |rad|, mid + |rad|] both are `box_optimum` with a signed radius:
        min_u (p.g) u = (p.g) c - |p.g| r,   max_d (p.g) d = (p.g) c + |p.g| r.
    The solver's Hamiltonian and the policy's inputs (policy.py) read this one rule.
    """
    u_mid, u_rad = _center_radius(system.u_lo, system.u_hi)
    d_mid, d_rad = _center_radius(system.d_lo, system.d_hi)
    return (u_mid, -u_rad), (d_mid, d_rad)


def box_optimum(slope, mid: float, rad: float):
    """The w in [mid - |rad|, mid + |rad|] extremizing slope * w (rad < 0: min, > 0: max).

    slope * box_optimum(slope, mid, rad) = mid * slope + rad * |slope|, the term
    `affine_value` adds per input: the policy applies the input the solver assumed.
    """
    return mid + rad * jnp.sign(slope)


def affine_value(p: Sequence, drift: Sequence[Coefficient], inputs: Sequence) -> object:
    """H = p . drift + sum over inputs of slope * box_optimum(slope), slope = p . column.

    `inputs` holds (column, mid, signed radius) per input and disturbance; the
    coefficients are grid arrays for the solver, arrays over states for the policy.
    """
    total = 0.0
    for p_i, f_i in zip(p, drift, strict=True):
        if f_i is not None:
            total = total + p_i * f_i
    for column, mid, rad in inputs:
        slope = dot(p, column)
        if not _is_zero(mid):
            total = total + mid * slope
        if not _is_zero(rad):
            total = total + rad * jnp.abs(slope)
    return total


def vertex_scores(p: Sequence, flows: Sequence) -> list[list]:
    """p . f at every (input vertex, disturbance vertex): H = min over u of max over d."""
    return [[dot(p, f) for f in per_u] for per_u in flows]


def box_vertices(lo, hi) -> list[tuple[float, ...]]:
    """The vertices of a box, in the order vertex_scores' rows and columns use."""
    return list(itertools.product(*zip(lo, hi, strict=True)))


def _vertices(system: HJSystem, grid: Grid, dtype: str) -> Hamiltonian:
    """Inputs enter monotonically: the extrema of p . f lie at box vertices."""
    zs = grid.mesh()
    u_vertices = box_vertices(system.u_lo, system.u_hi)
    d_vertices = box_vertices(system.d_lo, system.d_hi)
    flows = [[[_compact(c, grid, dtype) for c in system.flow(zs, list(u), list(d))]
              for d in d_vertices] for u in u_vertices]

    def evaluator(flows, p: Sequence):
        best = None
        for per_u in vertex_scores(p, flows):
            worst = None
            for value in per_u:
                worst = value if worst is None else jnp.maximum(worst, value)
            best = worst if best is None else jnp.minimum(best, worst)
        return best

    alphas = []
    for i in range(grid.ndim):
        bound = None
        for per_u in flows:
            for f in per_u:
                if f[i] is not None:
                    mag = np.abs(f[i])
                    bound = mag if bound is None else np.maximum(bound, mag)
        alphas.append(bound)
    return _finish(evaluator, flows, alphas, grid, dtype)


def _finish(evaluator, data, alphas, grid: Grid, dtype: str) -> Hamiltonian:
    alphas = [_compact(a, grid, dtype) for a in alphas]
    alphas = [0.0 if a is None else a for a in alphas]
    rate = np.zeros(grid.shape)
    for a, h in zip(alphas, grid.spacing, strict=True):
        rate = rate + np.asarray(a, dtype=np.float64) / h
    return Hamiltonian(lambda p: evaluator(data, p), tuple(alphas), float(np.max(rate)), data,
                       evaluator)


def _matrix(fn, zs, n: int, width: int, grid: Grid, dtype: str) -> list[list[Coefficient]]:
    if width == 0 or fn is None:
        return [[] for _ in range(n)]
    rows = fn(zs)
    return [[_compact(c, grid, dtype) for c in row] for row in rows]


def _input_terms(gain, mid: np.ndarray, rad: np.ndarray) -> list:
    terms = []
    for j in range(len(mid)):
        column = [row[j] for row in gain]
        if any(c is not None for c in column) and (mid[j] != 0.0 or rad[j] != 0.0):
            terms.append((column, float(mid[j]), float(rad[j])))
    return terms


def _center_radius(lo, hi) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    return (lo + hi) / 2, (hi - lo) / 2


def dot(p: Sequence, column: Sequence[Coefficient]):
    total = 0.0
    for p_i, c in zip(p, column, strict=True):
        if c is not None:
            total = total + (p_i if _is_one(c) else p_i * c)
    return total


def _is_zero(c: object) -> bool:
    """An exact zero known before tracing (a traced number never counts as one)."""
    return isinstance(c, float | int) and c == 0.0


def _is_one(c: Coefficient) -> bool:
    return isinstance(c, float) and c == 1.0


def _compact(value, grid: Grid, dtype: str) -> Coefficient:
    """None for an exact zero, a float for a constant, else the smallest broadcast array."""
    if value is None:
        return None
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0:
        arr = arr.reshape((1,) * grid.ndim)
    if arr.ndim != grid.ndim or np.broadcast_shapes(arr.shape, grid.shape) != grid.shape:
        raise ValueError(f"dynamics coefficient of shape {arr.shape} "
                         f"does not fit grid {grid.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("dynamics coefficient is not finite on the grid")
    for axis in range(arr.ndim):
        if arr.shape[axis] > 1 and np.all(arr == np.take(arr, [0], axis=axis)):
            arr = np.take(arr, [0], axis=axis)
    if arr.size == 1:
        scalar = float(arr.reshape(()))
        return None if scalar == 0.0 else scalar
    return arr.astype(dtype)


def _scale(c: Coefficient, factor: float) -> Coefficient:
    if c is None or factor == 0.0:
        return None
    return c * factor


def _add(*terms: Coefficient) -> Coefficient:
    present = [t for t in terms if t is not None]
    if not present:
        return None
    total = present[0]
    for t in present[1:]:
        total = total + t
    return total
