"""Per-state LPs/MILPs over a set's factors whose matrix is shared and only the
right-hand side moves with the state: the solver side of the hz policy.

For a set S = <G, c, A, b> (binaries as 0-1 integers w, `milp._factor_system`)
and extra variables y (n_extra of them, with bounds) entering through E (n × n_extra):

    G ξ + E y = r_i,   A ξ = b,   ξc in [-1, 1],  w in {0, 1},  y in [y_lo, y_hi]

one problem per row r_i of a batch. With E = -B and r = A z + c_sys - c this is
"A z + B u + c_sys in S" (steering); with E empty and r = z - c it is membership;
with E = [I, -I] and a cost on y it is the 1-norm distance from z to S. The
matrix, bounds and integrality are built once per (S, E); a batch only
stacks right-hand sides, one solve per state (scipy has no batched MILP, and a
block-diagonal problem of several states solves slower than the states apart).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .milp import _factor_system, bounds, solve_equality
from .zonotope import HybridZonotope

_FEASIBLE = 0


class PinnedImage:
    """The problems  G ξ + E y = r,  A ξ = b  over one set S, for many right-hand sides r."""

    def __init__(self, S: HybridZonotope, extra: np.ndarray, extra_lo: np.ndarray,
                 extra_hi: np.ndarray) -> None:
        A, b, G, c = _factor_system(S)
        extra = np.asarray(extra, dtype=float).reshape(S.n, -1)
        self.n_extra = extra.shape[1]
        zeros = sp.csr_array((A.shape[0], self.n_extra))
        self.matrix = sp.vstack([sp.hstack([sp.csr_array(extra), G]), sp.hstack([zeros, A])],
                                format="csr")
        self.offset = c                       # r is measured from S's (0-1 shifted) centre
        self.b = b
        self.lo = np.concatenate([extra_lo, -np.ones(S.ngc), np.zeros(S.ngb)])
        self.hi = np.concatenate([extra_hi, np.ones(S.ngc + S.ngb)])
        self.integrality = np.concatenate([np.zeros(self.n_extra + S.ngc), np.ones(S.ngb)])

    def solve(self, rhs: np.ndarray, cost: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Minimize cost·y for each row of rhs (N, n): (y (N, n_extra), feasible (N,) bool).

        rows of y are NaN where the problem is infeasible. `cost` is (n_extra,) for all
        states or (N, n_extra), one per state."""
        rhs = np.atleast_2d(np.asarray(rhs, dtype=float))
        costs = np.broadcast_to(np.asarray(cost, dtype=float), (len(rhs), self.n_extra))
        pad = np.zeros(len(self.lo) - self.n_extra)
        y = np.full((len(rhs), self.n_extra), np.nan)
        feasible = np.zeros(len(rhs), dtype=bool)
        for i, top in enumerate(rhs - self.offset):
            res = solve_equality(np.concatenate([costs[i], pad]), self.matrix,
                                 np.concatenate([top, self.b]), self.lo, self.hi,
                                 self.integrality)
            if res.status == _FEASIBLE:
                feasible[i] = True
                y[i] = res.x[:self.n_extra]
        return y, feasible


def membership(S: HybridZonotope, points: np.ndarray) -> np.ndarray:
    """(N,) bool: each point of (N, n) in S (exact up to the solver's ~1e-7 tolerance)."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    if S.known_empty:
        return np.zeros(len(points), dtype=bool)
    if S.box is not None:
        return within(points, *S.box)
    problem = S.cache.get("pinned_membership")
    if problem is None:
        problem = S.cache["pinned_membership"] = PinnedImage(S, np.zeros((S.n, 0)),
                                                             np.zeros(0), np.zeros(0))
    out = _in_bounding_box(S, points)
    if out.any():
        out[out] = problem.solve(points[out], np.zeros(0))[1]
    return out


def _in_bounding_box(S: HybridZonotope, points: np.ndarray) -> np.ndarray:
    """A cheap necessary test: inside S's tightest box (2 n LPs, once per set).

    An infeasible point costs a solver two tries (milp.solve_equality), so for a
    batch of at least 2 n points the box pays for itself; smaller batches use it
    only once some earlier batch computed it."""
    if "bounds" not in S.cache:
        if len(points) < 2 * S.n:
            return np.ones(len(points), dtype=bool)
        S.cache["bounds"] = bounds(S)
    return within(points, *S.cache["bounds"])


def within(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(N,) bool: inside the box [lo, hi] up to the LP solvers' feasibility tolerance.

    The same tolerance as a membership LP: a least-norm input rides the boundary,
    so steered states land on it up to rounding (~1e-13), and a box test without
    slack would call them outside while the LP of the same set calls them inside."""
    slack = 1e-7 * (1.0 + np.abs(lo) + np.abs(hi))
    return np.all((points >= lo - slack) & (points <= hi + slack), axis=1)


def distance(S: HybridZonotope, points: np.ndarray) -> np.ndarray:
    """(N,) float: min ‖z - y‖₁ over y in S (0 inside; +inf when S is empty)."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    if S.known_empty:
        return np.full(len(points), np.inf)
    if S.box is not None:
        lo, hi = S.box
        return np.sum(np.maximum(lo - points, 0) + np.maximum(points - hi, 0), axis=1)
    problem = S.cache.get("pinned_distance")
    if problem is None:
        n = S.n
        # z - (G ξ + c) = e+ - e-  <=>  G ξ + e+ - e- = z - c, e± >= 0
        problem = S.cache["pinned_distance"] = PinnedImage(
            S, np.hstack([np.eye(n), -np.eye(n)]), np.zeros(2 * n), np.full(2 * n, np.inf))
    e, feasible = problem.solve(points, np.ones(2 * S.n))
    return np.where(feasible, np.sum(e, axis=1), np.inf)
