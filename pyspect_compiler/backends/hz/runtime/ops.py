"""Exact set operations on hybrid zonotopes (Bird et al.; Scott et al.).

Factor order convention: the result's continuous (and binary) factors are the
first operand's, then the second's, then any new ones; constraint rows likewise.
Existing blocks are placed by reference (see zonotope.Blocks), never copied.
"""

from __future__ import annotations

import numpy as np

from .zonotope import Blocks, HybridZonotope, Vec, empty_set


def _matmul(M: np.ndarray, blk: Blocks) -> Blocks:
    """M @ blk as a new leaf (M is a small dense matrix)."""
    return Blocks.from_dense(np.asarray(M @ blk.csr().toarray()) if blk.shape[1] else
                             np.zeros((M.shape[0], 0)))


def linear_map(Z: HybridZonotope, M: np.ndarray, offset: np.ndarray | None = None
               ) -> HybridZonotope:
    """{M z + offset | z in Z}; the constraints are shared unchanged."""
    M = np.atleast_2d(np.asarray(M, dtype=float))
    if Z.known_empty:
        return empty_set(M.shape[0])
    c = M @ Z.c + (0.0 if offset is None else np.asarray(offset, dtype=float))
    return HybridZonotope(_matmul(M, Z.Gc), _matmul(M, Z.Gb), c, Z.Ac, Z.Ab, Z.b)


def project(Z: HybridZonotope, dims: list[int]) -> HybridZonotope:
    """The projection onto the coordinates `dims` (in that order)."""
    select = np.zeros((len(dims), Z.n))
    select[np.arange(len(dims)), dims] = 1.0
    return linear_map(Z, select)


def _diag_constraints(Z: HybridZonotope, Y: HybridZonotope, extra_rows: int = 0
                      ) -> tuple[list, list, int, int]:
    """Placements of Z's and Y's constraint blocks side by side (block diagonal)."""
    ac = [(0, 0, Z.Ac), (Z.nc, Z.ngc, Y.Ac)]
    ab = [(0, 0, Z.Ab), (Z.nc, Z.ngb, Y.Ab)]
    return ac, ab, Z.nc + Y.nc + extra_rows, Z.nc + Y.nc


def minkowski_sum(Z: HybridZonotope, Y: HybridZonotope) -> HybridZonotope:
    if Z.known_empty or Y.known_empty:
        return empty_set(Z.n)
    ngc, ngb = Z.ngc + Y.ngc, Z.ngb + Y.ngb
    ac, ab, nc, _ = _diag_constraints(Z, Y)
    return HybridZonotope(
        Blocks.stack((Z.n, ngc), [(0, 0, Z.Gc), (0, Z.ngc, Y.Gc)]),
        Blocks.stack((Z.n, ngb), [(0, 0, Z.Gb), (0, Z.ngb, Y.Gb)]),
        Z.c + Y.c, Blocks.stack((nc, ngc), ac), Blocks.stack((nc, ngb), ab),
        Vec.stack([Z.b, Y.b]))


def cartesian_product(Z: HybridZonotope, Y: HybridZonotope) -> HybridZonotope:
    n = Z.n + Y.n
    if Z.known_empty or Y.known_empty:
        return empty_set(n)
    ngc, ngb = Z.ngc + Y.ngc, Z.ngb + Y.ngb
    ac, ab, nc, _ = _diag_constraints(Z, Y)
    box = None
    if Z.box is not None and Y.box is not None:
        box = (np.concatenate([Z.box[0], Y.box[0]]), np.concatenate([Z.box[1], Y.box[1]]))
    return HybridZonotope(
        Blocks.stack((n, ngc), [(0, 0, Z.Gc), (Z.n, Z.ngc, Y.Gc)]),
        Blocks.stack((n, ngb), [(0, 0, Z.Gb), (Z.n, Z.ngb, Y.Gb)]),
        np.concatenate([Z.c, Y.c]), Blocks.stack((nc, ngc), ac), Blocks.stack((nc, ngb), ab),
        Vec.stack([Z.b, Y.b]), box=box)


def generalized_intersection(Z: HybridZonotope, Y: HybridZonotope,
                             R: np.ndarray | None = None) -> HybridZonotope:
    """{z in Z | R z in Y}  (R = identity: the plain intersection)."""
    if Z.known_empty or Y.known_empty:
        return empty_set(Z.n)
    R = np.eye(Z.n) if R is None else np.atleast_2d(np.asarray(R, dtype=float))
    ngc, ngb = Z.ngc + Y.ngc, Z.ngb + Y.ngb
    ac, ab, nc, row = _diag_constraints(Z, Y, extra_rows=Y.n)
    ac.append((row, 0, _matmul(R, Z.Gc)))
    ac.append((row, Z.ngc, _matmul(-np.eye(Y.n), Y.Gc)))
    ab.append((row, 0, _matmul(R, Z.Gb)))
    ab.append((row, Z.ngb, _matmul(-np.eye(Y.n), Y.Gb)))
    return HybridZonotope(
        Blocks.stack((Z.n, ngc), [(0, 0, Z.Gc)]), Blocks.stack((Z.n, ngb), [(0, 0, Z.Gb)]),
        Z.c, Blocks.stack((nc, ngc), ac), Blocks.stack((nc, ngb), ab),
        Vec.stack([Z.b, Y.b, Vec.of(Y.c - R @ Z.c)]))


def intersection(Z: HybridZonotope, Y: HybridZonotope) -> HybridZonotope:
    """Z ∩ Y; two boxes intersect to a box, and an empty operand gives the empty set."""
    if Z.known_empty or Y.known_empty:
        return empty_set(Z.n)
    if Z.box is not None and Y.box is not None:
        from .zonotope import box_set
        return box_set(np.maximum(Z.box[0], Y.box[0]), np.minimum(Z.box[1], Y.box[1]))
    if Y.box is not None and _box_contains_relaxation(Y.box, Z):
        return Z
    if Z.box is not None and _box_contains_relaxation(Z.box, Y):
        return Y
    return generalized_intersection(Z, Y)


def interval_hull(Z: HybridZonotope) -> tuple[np.ndarray, np.ndarray]:
    """A box containing Z, from the generators alone (constraints ignored)."""
    radius = np.abs(Z.Gc.csr()).sum(axis=1) + np.abs(Z.Gb.csr()).sum(axis=1)
    radius = np.asarray(radius).reshape(-1)
    return Z.c - radius, Z.c + radius


def _box_contains_relaxation(box: tuple[np.ndarray, np.ndarray], Z: HybridZonotope) -> bool:
    lo, hi = interval_hull(Z)
    return bool(np.all(lo >= box[0]) and np.all(hi <= box[1]))


def halfspace_intersection(Z: HybridZonotope, h: np.ndarray, f: float) -> HybridZonotope:
    """Z ∩ {z | h·z <= f}: one slack factor and one row; empty when the halfspace misses Z.

    The slack s = h·z - f ranges over [lo - f, 0] where lo bounds h·z below on Z
    (from the generators), so the slack's box never cuts the set.
    """
    h = np.asarray(h, dtype=float)
    if Z.known_empty:
        return Z
    gc = np.asarray(Z.Gc.csr().T @ h).reshape(-1)
    gb = np.asarray(Z.Gb.csr().T @ h).reshape(-1)
    center = float(h @ Z.c)
    radius = float(np.abs(gc).sum() + np.abs(gb).sum())
    lo, hi = center - radius, center + radius
    if f >= hi:
        return Z
    if f < lo:
        return empty_set(Z.n)
    half = (f - lo) / 2.0          # slack (f - h·z) = half * (1 + xi_s), in [0, f - lo]
    ngc, nc = Z.ngc + 1, Z.nc + 1
    row = Blocks.from_coo(np.zeros(len(gc) + 1, dtype=np.int64),
                          np.arange(len(gc) + 1), np.append(gc, half), (1, ngc))
    rowb = Blocks.from_dense(gb.reshape(1, -1))
    return HybridZonotope(
        Blocks.stack((Z.n, ngc), [(0, 0, Z.Gc)]), Z.Gb, Z.c,
        Blocks.stack((nc, ngc), [(0, 0, Z.Ac), (Z.nc, 0, row)]),
        Blocks.stack((nc, Z.ngb), [(0, 0, Z.Ab), (Z.nc, 0, rowb)]),
        Vec.stack([Z.b, Vec.of(np.array([f - center - half]))]))


def _row_sums(blk: Blocks) -> np.ndarray:
    rows, _cols, vals = blk.coo()
    return np.bincount(rows, weights=vals, minlength=blk.shape[0]).astype(float)


def union(Z: HybridZonotope, Y: HybridZonotope) -> HybridZonotope:
    """Z ∪ Y with one new binary beta (beta = 1 selects Z, beta = -1 selects Y).

    In 0-1 factors theta = (1 + xi)/2 the inactive operand's factors are forced to
    0 by theta <= lambda (one slack factor and one row per factor of each
    operand); its constraints then read 0 = 0 and it contributes nothing.
    Operands' blocks are placed by reference; only the slack rows are new.
    """
    if Z.known_empty:
        return Y
    if Y.known_empty:
        return Z
    n = Z.n
    g1 = _row_sums(Z.Gc) + _row_sums(Z.Gb)
    g2 = _row_sums(Y.Gc) + _row_sums(Y.Gb)
    a1 = _row_sums(Z.Ac) + _row_sums(Z.Ab)
    a2 = _row_sums(Y.Ac) + _row_sums(Y.Ab)
    b1, b2 = Z.b.dense(), Y.b.dense()
    center = (Z.c + Y.c + g1 + g2) / 2.0
    beta_gen = ((Z.c - g1) - (Y.c - g2)) / 2.0
    nf1, nf2 = Z.ngc + Z.ngb, Y.ngc + Y.ngb
    n_slack = nf1 + nf2
    ngc = Z.ngc + Y.ngc + n_slack
    ngb = Z.ngb + Y.ngb + 1
    nc0 = Z.nc + Y.nc
    nc = nc0 + n_slack
    beta = ngb - 1
    # slack rows (xi_j + sigma_j -/+ beta = -1): factor j of either operand, in order
    srow = nc0 + np.arange(n_slack)
    fc = np.concatenate([np.arange(Z.ngc), Z.ngc + np.arange(Y.ngc)])       # continuous
    fb = np.concatenate([np.arange(Z.ngb), Z.ngb + np.arange(Y.ngb)])       # binary
    is_c = np.concatenate([np.ones(Z.ngc, bool), np.zeros(Z.ngb, bool),
                           np.ones(Y.ngc, bool), np.zeros(Y.ngb, bool)])
    sign = np.concatenate([np.ones(nf1), -np.ones(nf2)])
    slack_cols = Z.ngc + Y.ngc + np.arange(n_slack)
    ac_rows = np.concatenate([srow[is_c], srow])
    ac_cols = np.concatenate([fc, slack_cols])
    ac_new = Blocks.from_coo(ac_rows, ac_cols, np.ones(len(ac_rows)), (nc, ngc))
    ab_rows = np.concatenate([srow[~is_c], np.arange(nc0), srow])
    ab_cols = np.concatenate([fb, np.full(nc0 + n_slack, beta)])
    ab_vals = np.concatenate([np.ones(len(fb)), -(b1 + a1) / 2.0, (b2 + a2) / 2.0, -sign])
    ab_new = Blocks.from_coo(ab_rows, ab_cols, ab_vals, (nc, ngb))
    gb_beta = Blocks.from_dense(beta_gen.reshape(-1, 1), 0, beta, (n, ngb))
    return HybridZonotope(
        Blocks.stack((n, ngc), [(0, 0, Z.Gc), (0, Z.ngc, Y.Gc)]),
        Blocks.stack((n, ngb), [(0, 0, Z.Gb), (0, Z.ngb, Y.Gb), (0, 0, gb_beta)]),
        center,
        Blocks.stack((nc, ngc), [(0, 0, Z.Ac), (Z.nc, Z.ngc, Y.Ac), (0, 0, ac_new)]),
        Blocks.stack((nc, ngb), [(0, 0, Z.Ab), (Z.nc, Z.ngb, Y.Ab), (0, 0, ab_new)]),
        Vec.stack([Vec.of((b1 - a1) / 2.0), Vec.of((b2 - a2) / 2.0),
                   Vec.of(-np.ones(n_slack))]))
