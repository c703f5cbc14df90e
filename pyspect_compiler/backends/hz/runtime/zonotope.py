"""The hybrid zonotope value type with sparse, append-only assembly.

A hybrid zonotope  Z = <Gc, Gb, c, Ac, Ab, b>  is
    { Gc xc + Gb xb + c  |  Ac xc + Ab xb = b,  xc in [-1, 1]^ngc,  xb in {-1, 1}^ngb }.

Backward recursions (pre, until_d, always_d) build the set at step k by adding a
few columns and rows to the set at step k+1. The matrices are therefore stored
as `Blocks`: a tree of placed parts (a leaf of COO triplets, or another `Blocks`
at a row/column offset). A new set references its parent's blocks instead of
copying them, so a step costs only its own new entries, and the sets of a tube
share all their common structure. Matrices are materialized (and cached) only
when a solver or `save` needs them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

_EMPTY_I = np.zeros(0, dtype=np.int64)
_EMPTY_F = np.zeros(0)


class Blocks:
    """A lazily assembled sparse matrix: leaves of COO triplets and placed sub-blocks."""

    __slots__ = ("shape", "parts", "leaf", "_coo")

    def __init__(self, shape: tuple[int, int], parts: tuple = (),
                 leaf: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> None:
        self.shape = shape
        self.parts = parts          # ((row_offset, col_offset, Blocks), ...)
        self.leaf = leaf            # (rows, cols, vals) in local coordinates, or None
        self._coo = leaf if not parts else None

    @staticmethod
    def zeros(shape: tuple[int, int]) -> Blocks:
        return Blocks(shape, leaf=(_EMPTY_I, _EMPTY_I, _EMPTY_F))

    @staticmethod
    def from_dense(mat: np.ndarray, row0: int = 0, col0: int = 0,
                   shape: tuple[int, int] | None = None) -> Blocks:
        """A leaf holding the nonzeros of `mat`, placed at (row0, col0) in `shape`."""
        mat = np.asarray(mat, dtype=float)
        rows, cols = np.nonzero(mat)
        shape = shape or (mat.shape[0] + row0, mat.shape[1] + col0)
        return Blocks(shape, leaf=(rows + row0, cols + col0, mat[rows, cols]))

    @staticmethod
    def from_coo(rows: np.ndarray, cols: np.ndarray, vals: np.ndarray,
                 shape: tuple[int, int]) -> Blocks:
        return Blocks(shape, leaf=(rows, cols, vals))

    @staticmethod
    def stack(shape: tuple[int, int], placed: list[tuple[int, int, Blocks]]) -> Blocks:
        """Place existing blocks (shared, not copied) at offsets inside `shape`."""
        parts = tuple(p for p in placed if p[2].nnz_hint())
        if len(parts) == 1 and parts[0][2].leaf is not None and not parts[0][2].parts:
            r0, c0, blk = parts[0]
            rows, cols, vals = blk.leaf
            return Blocks(shape, leaf=(rows + r0, cols + c0, vals))
        return Blocks(shape, parts=parts) if parts else Blocks.zeros(shape)

    def nnz_hint(self) -> bool:
        """False only when the block certainly holds no entries."""
        return bool(self.parts) or (self.leaf is not None and len(self.leaf[0]) > 0)

    def coo(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """All entries in global coordinates (duplicates are summed by consumers)."""
        if self._coo is None:
            # Collect the leaves and their offsets first, then shift them all in
            # three vectorized passes: a chain of N steps has O(N) leaves, and
            # per-leaf numpy arithmetic would dominate the assembly.
            leaves, row0, col0 = [], [], []
            stack = [(self, 0, 0)]
            while stack:   # iterative: recursions are as deep as the horizon
                blk, r0, c0 = stack.pop()
                leaf = blk._coo if blk._coo is not None else blk.leaf
                if leaf is not None and len(leaf[0]):
                    leaves.append(leaf)
                    row0.append(r0)
                    col0.append(c0)
                if blk._coo is None:
                    for dr, dc, sub in blk.parts:
                        stack.append((sub, r0 + dr, c0 + dc))
            self._coo = _shifted(leaves, row0, col0)
        return self._coo

    def csr(self) -> sp.csr_array:
        rows, cols, vals = self.coo()
        return sp.csr_array(sp.coo_array((vals, (rows, cols)), shape=self.shape))

    def dense(self) -> np.ndarray:
        out = np.zeros(self.shape)
        rows, cols, vals = self.coo()
        np.add.at(out, (rows, cols), vals)
        return out


def _shifted(leaves: list, row0: list, col0: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The leaves' entries concatenated, each shifted by its (row0, col0)."""
    if not leaves:
        return (_EMPTY_I, _EMPTY_I, _EMPTY_F)
    if len(leaves) == 1:
        rows, cols, vals = leaves[0]
        return rows + row0[0], cols + col0[0], vals
    sizes = [len(leaf[0]) for leaf in leaves]
    rows = np.concatenate([leaf[0] for leaf in leaves])
    cols = np.concatenate([leaf[1] for leaf in leaves])
    vals = np.concatenate([leaf[2] for leaf in leaves])
    rows += np.repeat(np.asarray(row0, dtype=rows.dtype), sizes)
    cols += np.repeat(np.asarray(col0, dtype=cols.dtype), sizes)
    return rows, cols, vals


class Vec:
    """A lazily assembled dense vector: placed parts, shared between sets like `Blocks`."""

    __slots__ = ("size", "parts", "_dense")

    def __init__(self, size: int, parts: tuple = (), dense: np.ndarray | None = None) -> None:
        self.size = size
        self.parts = parts      # ((offset, Vec), ...)
        self._dense = dense

    @staticmethod
    def of(values: np.ndarray) -> Vec:
        values = np.asarray(values, dtype=float).reshape(-1)
        return Vec(len(values), dense=values)

    @staticmethod
    def stack(placed: list[Vec]) -> Vec:
        parts, offset = [], 0
        for v in placed:
            if v.size:
                parts.append((offset, v))
                offset += v.size
        return Vec(offset, parts=tuple(parts)) if offset else Vec.of(_EMPTY_F)

    def dense(self) -> np.ndarray:
        if self._dense is None:
            out = np.zeros(self.size)
            stack = [(self, 0)]
            while stack:
                v, off = stack.pop()
                if v._dense is not None:
                    out[off:off + v.size] = v._dense
                else:
                    for o, sub in v.parts:
                        stack.append((sub, off + o))
            self._dense = out
        return self._dense


@dataclass(eq=False)
class HybridZonotope:
    """<Gc, Gb, c, Ac, Ab, b> in R^n; binaries take values in {-1, 1}.

    `box` is (lo, hi) when the set is known to be exactly that axis-aligned box
    (no constraints); `known_empty` marks the canonical empty set. Both only
    enable shortcuts; every operation is also correct without them.
    """

    Gc: Blocks
    Gb: Blocks
    c: np.ndarray
    Ac: Blocks
    Ab: Blocks
    b: Vec
    box: tuple[np.ndarray, np.ndarray] | None = None
    known_empty: bool = False
    cache: dict = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        return len(self.c)

    @property
    def ngc(self) -> int:
        return self.Gc.shape[1]

    @property
    def ngb(self) -> int:
        return self.Gb.shape[1]

    @property
    def nc(self) -> int:
        return self.b.size

    def sizes(self) -> tuple[int, int, int]:
        return (self.ngc, self.ngb, self.nc)

    def dense(self) -> dict[str, np.ndarray]:
        """The six matrices, dense, under the names of the saved file format."""
        return {"Gc": self.Gc.dense(), "Gb": self.Gb.dense(), "c": self.c.copy(),
                "Ac": self.Ac.dense(), "Ab": self.Ab.dense(), "b": self.b.dense().copy()}

    @staticmethod
    def from_dense(Gc: np.ndarray, Gb: np.ndarray, c: np.ndarray, Ac: np.ndarray,
                   Ab: np.ndarray, b: np.ndarray) -> HybridZonotope:
        n = len(c)
        Gc = np.asarray(Gc, dtype=float).reshape(n, -1)
        Gb = np.asarray(Gb, dtype=float).reshape(n, -1)
        b = np.asarray(b, dtype=float).reshape(-1)
        Ac = np.asarray(Ac, dtype=float).reshape(len(b), Gc.shape[1])
        Ab = np.asarray(Ab, dtype=float).reshape(len(b), Gb.shape[1])
        return HybridZonotope(Blocks.from_dense(Gc), Blocks.from_dense(Gb),
                              np.asarray(c, dtype=float).copy(), Blocks.from_dense(Ac),
                              Blocks.from_dense(Ab), Vec.of(b))


def box_set(lo: np.ndarray, hi: np.ndarray) -> HybridZonotope:
    """The axis-aligned box [lo, hi]; degenerate axes get no generator."""
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if np.any(hi < lo):
        return empty_set(len(lo))
    n = len(lo)
    half = (hi - lo) / 2.0
    axes = np.nonzero(half > 0)[0]
    Gc = Blocks.from_coo(axes, np.arange(len(axes)), half[axes], (n, len(axes)))
    return HybridZonotope(Gc, Blocks.zeros((n, 0)), (hi + lo) / 2.0,
                          Blocks.zeros((0, len(axes))), Blocks.zeros((0, 0)), Vec.of(_EMPTY_F),
                          box=(lo.copy(), hi.copy()))


def empty_set(n: int) -> HybridZonotope:
    """The canonical empty set: one infeasible constraint 0 = 1 over no factors."""
    return HybridZonotope(Blocks.zeros((n, 0)), Blocks.zeros((n, 0)), np.zeros(n),
                          Blocks.zeros((1, 0)), Blocks.zeros((1, 0)), Vec.of(np.ones(1)),
                          known_empty=True)
