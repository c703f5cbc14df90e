"""Incremental assembly of a hybrid zonotope from existing sets and new rows.

`Builder` hands out factor columns and constraint rows, places existing sets'
constraint blocks by reference, and collects the output map as COO entries.
`add_switchable` embeds a set S whose membership is switched by an affine
expression of binaries ell in {-1, 1}: when ell = 1 the embedded output ranges
over S; when ell = -1 all of S's factors sit at -1 (0 in 0-1 form), S's
constraints read 0 = 0 and the output is exactly 0. (The union of Bird et al.
is the special case of two operands switched by beta and -beta.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .zonotope import Blocks, HybridZonotope, Vec

# an affine expression of binaries: (constant, ((binary column, coefficient), ...))
Switch = tuple[float, tuple[tuple[int, float], ...]]


@dataclass
class Affine:
    """An affine map of the factors into R^n, as COO entries over global columns."""

    gc: tuple[np.ndarray, np.ndarray, np.ndarray]
    gb: tuple[np.ndarray, np.ndarray, np.ndarray]
    c: np.ndarray

    def scaled(self, M: np.ndarray) -> Affine:
        """M @ self for a dense (m x n) matrix M."""
        return Affine(_left_mul(M, self.gc), _left_mul(M, self.gb), M @ self.c)

    def __add__(self, other: Affine) -> Affine:
        return Affine(_cat(self.gc, other.gc), _cat(self.gb, other.gb), self.c + other.c)

    def __neg__(self) -> Affine:
        return Affine((self.gc[0], self.gc[1], -self.gc[2]),
                      (self.gb[0], self.gb[1], -self.gb[2]), -self.c)


def _cat(a: tuple, b: tuple) -> tuple:
    return tuple(np.concatenate([x, y]) for x, y in zip(a, b, strict=True))


def _left_mul(M: np.ndarray, coo: tuple) -> tuple:
    rows, cols, vals = coo
    if len(vals) == 0:
        return coo
    ucols, inv = np.unique(cols, return_inverse=True)
    dense = np.zeros((M.shape[1], len(ucols)))
    np.add.at(dense, (rows, inv), vals)
    prod = M @ dense
    r, k = np.nonzero(prod)
    return r, ucols[k], prod[r, k]


def _shift(coo: tuple, col0: int) -> tuple:
    return coo[0], coo[1] + col0, coo[2]


class Builder:
    """Column/row allocator for one new set; nothing is copied from embedded sets."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.ngc = self.ngb = self.nc = 0
        self.ac: list = []
        self.ab: list = []
        self.b: list[Vec] = []

    def new_cont(self, k: int) -> int:
        self.ngc += k
        return self.ngc - k

    def new_bin(self, k: int) -> int:
        self.ngb += k
        return self.ngb - k

    def embed(self, S: HybridZonotope) -> tuple[int, int]:
        """Reserve S's factors and place its constraints; returns (cont col0, bin col0)."""
        c0, b0 = self.new_cont(S.ngc), self.new_bin(S.ngb)
        self.ac.append((self.nc, c0, S.Ac))
        self.ab.append((self.nc, b0, S.Ab))
        self.b.append(S.b)
        self.nc += S.nc
        return c0, b0

    def output_of(self, S: HybridZonotope, c0: int, b0: int) -> Affine:
        return Affine(_shift(S.Gc.coo(), c0), _shift(S.Gb.coo(), b0), S.c.copy())

    def rows(self, ac: tuple, ab: tuple, rhs: np.ndarray) -> None:
        """Append len(rhs) rows given as COO entries with local row numbers."""
        k = len(rhs)
        self.ac.append((self.nc, 0, Blocks((k, 0), leaf=ac)))
        self.ab.append((self.nc, 0, Blocks((k, 0), leaf=ab)))
        self.b.append(Vec.of(rhs))
        self.nc += k

    def build(self, out: Affine) -> HybridZonotope:
        for parts, width in ((self.ac, self.ngc), (self.ab, self.ngb)):
            for i, (r0, c0, blk) in enumerate(parts):
                if blk.shape[1] == 0:     # row leaves: widen to the final width
                    parts[i] = (r0, c0, Blocks((blk.shape[0], width), blk.parts, blk.leaf))
        n = self.n
        return HybridZonotope(
            Blocks((n, self.ngc), leaf=out.gc), Blocks((n, self.ngb), leaf=out.gb), out.c,
            Blocks.stack((self.nc, self.ngc), self.ac), Blocks.stack((self.nc, self.ngb), self.ab),
            Vec.stack(self.b))


def _switch_terms(vec: np.ndarray, switch: Switch, rows: np.ndarray) -> tuple:
    """COO entries of vec * (binary part of the switch), and vec * its constant."""
    const, terms = switch
    r = np.concatenate([rows for _ in terms]) if terms else np.zeros(0, np.int64)
    cols = np.concatenate([np.full(len(rows), col) for col, _ in terms]) if terms else r
    vals = np.concatenate([vec * coef for _, coef in terms]) if terms else np.zeros(0)
    return (r, cols, vals), vec * const


def add_switchable(bld: Builder, S: HybridZonotope, switch: Switch) -> Affine:
    """Embed S switched by `switch`; returns the switched output map (0 when off)."""
    c0, b0 = bld.embed(S)
    a_sum = np.zeros(S.nc)
    for blk in (S.Ac, S.Ab):
        r, _c, v = blk.coo()
        a_sum += np.bincount(r, weights=v, minlength=S.nc)
    b = S.b.dense()
    if S.nc:   # S.A xi - ell (b + A 1)/2 = (b - A 1)/2: rewrite S's rows in place (additively)
        coo, const = _switch_terms(-(b + a_sum) / 2.0, switch, np.arange(S.nc))
        # S's rows were placed with rhs b; adding the switch terms on those same rows and
        # shifting their rhs: place a correction row block that overlaps them.
        bld.ab.append((bld.nc - S.nc, 0, Blocks((S.nc, 0), leaf=coo)))
        bld.b[-1] = Vec.of((b - a_sum) / 2.0 - const)
    nf = S.ngc + S.ngb
    s0 = bld.new_cont(nf)
    rows = np.arange(nf)
    # slack rows: xi_j + sigma_j - ell = -1
    ac = (np.concatenate([rows[:S.ngc], rows]),
          np.concatenate([c0 + np.arange(S.ngc), s0 + rows]), np.ones(S.ngc + nf))
    sw, const = _switch_terms(-np.ones(nf), switch, rows)
    ab = (np.concatenate([rows[S.ngc:], sw[0]]),
          np.concatenate([b0 + np.arange(S.ngb), sw[1]]), np.concatenate([np.ones(S.ngb), sw[2]]))
    bld.rows(ac, ab, -np.ones(nf) - const)
    g_sum = np.zeros(S.n)
    for blk in (S.Gc, S.Gb):
        r, _c, v = blk.coo()
        g_sum += np.bincount(r, weights=v, minlength=S.n)
    half = (S.c - g_sum) / 2.0
    sw_out, const_out = _switch_terms(half, switch, np.arange(S.n))
    out = bld.output_of(S, c0, b0)
    out.gb = _cat(out.gb, sw_out)
    out.c = (S.c + g_sum) / 2.0 + const_out
    return out
