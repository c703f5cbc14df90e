"""Exact 2-D pictures of hybrid zonotopes: slices projected onto two states.

A leaf (binaries fixed) of a hybrid zonotope is a convex polytope, so its 2-D
projection is a convex polygon, found exactly by support-function refinement:
start from the four axis directions, and for every edge between consecutive
support points ask for the support along the edge's outward normal; a point
beyond the edge is a new vertex, otherwise the edge is final. Each query is
one LP. Used for plots and for hj/hz agreement (point-in-polygon is cheap).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from .milp import _factor_system, feasible_leaves
from .zonotope import HybridZonotope

MAX_LEAVES = 256  # 2^8 binary assignments: beyond that a picture is not worth the LPs
TOL = 1e-7


class _Leaf:
    """One convex piece: factors x in [lo, hi] with A x = b, mapped by (G2, c2) to 2-D."""

    def __init__(self, A, b, G2, c2, lo, hi) -> None:
        self.A, self.b, self.G2, self.c2 = A, b, G2, c2
        self.bounds = np.column_stack([lo, hi])

    def support_point(self, d: np.ndarray) -> np.ndarray | None:
        cost = -(self.G2.T @ d)
        res = linprog(np.asarray(cost).ravel(), A_eq=self.A if self.A.shape[0] else None,
                      b_eq=self.b if self.A.shape[0] else None, bounds=self.bounds,
                      method="highs")
        return None if res.status != 0 else self.G2 @ res.x + self.c2


def _leaves(Z: HybridZonotope, dims: tuple[int, int], fixed: Mapping[int, float]):
    A, b, G, c = _factor_system(Z)  # binaries as 0-1 factors
    G = sp.csr_array(G)
    rows = sorted(fixed)
    if rows:
        A = sp.vstack([A, G[rows]], format="csr")
        b = np.concatenate([b, np.array([fixed[i] for i in rows]) - c[rows]])
    G2 = G[list(dims)].toarray()
    c2 = c[list(dims)]
    ngc, ngb = Z.ngc, Z.ngb
    lo_c, hi_c = -np.ones(ngc), np.ones(ngc)
    if ngb == 0:
        return [_Leaf(A, b, G2, c2, lo_c, hi_c)]
    leaves = []
    for xb in feasible_leaves(Z, limit=MAX_LEAVES):
        w = (xb + 1.0) / 2.0  # the 0-1 value of each binary factor
        leaves.append(_Leaf(A, b, G2, c2, np.concatenate([lo_c, w]), np.concatenate([hi_c, w])))
    return leaves


def _polygon(leaf: _Leaf) -> np.ndarray | None:
    axes = [np.array(d, dtype=float) for d in ((1, 0), (0, 1), (-1, 0), (0, -1))]
    points = [leaf.support_point(d) for d in axes]
    if any(p is None for p in points):
        return None
    hull = _dedupe(points)
    edges = list(range(len(hull)))
    while edges:
        i = edges.pop()
        a, b = hull[i], hull[(i + 1) % len(hull)]
        edge = b - a
        if np.hypot(*edge) < TOL:
            continue
        normal = np.array([edge[1], -edge[0]]) / np.hypot(*edge)  # outward for CCW order
        p = leaf.support_point(normal)
        if p is not None and normal @ (p - a) > TOL * (1 + abs(normal @ a)):
            hull.insert(i + 1, p)
            edges.extend([i, i + 1])
            edges = [e if e <= i else e + 1 for e in edges[:-2]] + [i, i + 1]
    return np.array(hull)


def _dedupe(points: list[np.ndarray]) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    for p in points:
        if not out or np.linalg.norm(p - out[-1]) > TOL:
            out.append(p)
    if len(out) > 1 and np.linalg.norm(out[0] - out[-1]) <= TOL:
        out.pop()
    return out


def slice_polygons(Z: HybridZonotope, dims: tuple[int, int],
                   fixed: Mapping[int, float] | None = None) -> list[np.ndarray]:
    """The set {z in Z : z_i = fixed[i]} projected on `dims`: convex polygons (CCW, k x 2)."""
    if Z.known_empty:
        return []
    polygons = [_polygon(leaf) for leaf in _leaves(Z, dims, dict(fixed or {}))]
    return [p for p in polygons if p is not None and len(p) > 0]


def inside_polygons(polygons: list[np.ndarray], points: np.ndarray) -> np.ndarray:
    """Which 2-D points lie in any of the convex CCW polygons (boundary counts as inside)."""
    inside = np.zeros(len(points), dtype=bool)
    for poly in polygons:
        if len(poly) < 3:
            continue
        ok = np.ones(len(points), dtype=bool)
        for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
            cross = (b[0] - a[0]) * (points[:, 1] - a[1]) - (b[1] - a[1]) * (points[:, 0] - a[0])
            scale = 1e-9 * (1 + np.abs(points).max(axis=1))
            ok &= cross >= -scale * np.hypot(*(b - a))
        inside |= ok
    return inside
