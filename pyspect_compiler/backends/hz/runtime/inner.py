"""A cheap certificate that u = 0 steers a state: an inner polytope of S_{k+1}.

Most steered states need no input (in a closed loop of G p on the double
integrator about 88 % of them): their drift A z + c already lies in S_{k+1}.
For a set without binaries (convex), the convex hull of points of S is inside
S; the points taken are support points (one LP each, in M fixed directions), so
the hull is an inner polytope of S, and a drift inside it needs no solve: u = 0
is feasible and has the least norm. The hull costs M LPs once per set (a support
LP costs about 1.8 steering LPs: 24 directions cost about 43 steering solves and
certify 55-80 % of the states), so it is built only for large batches
(policy.MIN_BATCH) and with more directions for the largest.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from .milp import _factor_system, solve_equality
from .zonotope import HybridZonotope

MAX_DIM = 4            # 3^n - 1 directions: 8, 26, 80; beyond that the hull is not cheap
_FEASIBLE = 0


def directions(n: int, scale: np.ndarray, batch: int) -> np.ndarray:
    """(M, n): in the plane 24 angles, or 96 for a batch of 512 states or more (the
    polygon then certifies about 9 in 10 of the coasting states on G p, 24 angles 6 in
    10); else every nonzero vector of {-1, 0, 1}^n. Each axis is scaled by the state
    box so the points spread over the set's extent."""
    if n == 1:
        unit = np.array([[1.0], [-1.0]])
    elif n == 2:
        angles = np.linspace(0.0, 2 * np.pi, 96 if batch >= 512 else 24, endpoint=False)
        unit = np.column_stack([np.cos(angles), np.sin(angles)])
    else:
        unit = np.array([d for d in itertools.product((-1.0, 0.0, 1.0), repeat=n) if any(d)])
    return unit / scale


def inner_polytope(S: HybridZonotope, scale: np.ndarray, batch: int
                   ) -> tuple[np.ndarray, np.ndarray] | None:
    """(H, h) with {z : H z + h <= 0} inside S, or None when S has binaries, too many
    dimensions, or no full-dimensional hull."""
    if S.ngb or S.n > MAX_DIM or S.known_empty:
        return None
    dirs = directions(S.n, scale, batch)
    key = ("inner_polytope", len(dirs))
    if key not in S.cache:
        S.cache[key] = _build(S, dirs)
    return S.cache[key]


def _build(S: HybridZonotope, dirs: np.ndarray):
    A, b, G, c = _factor_system(S)
    box = np.ones(S.ngc)
    points = []
    for d in dirs:
        res = solve_equality(-(G.T @ d), A, b, -box, box, np.zeros(S.ngc))
        if res.status != _FEASIBLE:
            return None
        points.append(G @ res.x + c)
    points = np.array(points)
    if S.n == 1:
        return np.array([[1.0], [-1.0]]), np.array([-points.max(), points.min()])
    try:
        hull = ConvexHull(points)
    except QhullError:          # a flat set: no interior to certify with
        return None
    return hull.equations[:, :-1], hull.equations[:, -1]


def inside_polytope(polytope: tuple[np.ndarray, np.ndarray], points: np.ndarray) -> np.ndarray:
    """(N,) bool: strictly inside (by 1e-9 of the set's scale), so rounding cannot matter."""
    H, h = polytope
    slack = 1e-9 * (1.0 + np.abs(h))
    return np.all(points @ H.T + h <= -slack, axis=1)
