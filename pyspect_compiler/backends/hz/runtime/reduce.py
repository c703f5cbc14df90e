"""Size reductions. `reduce_exact` keeps the set exactly equal; `reduce_under`
returns a subset and is used only when the user asks for it (it makes the ops
it touches under-approximations).

Exact steps:
- factors with no entry anywhere are dropped (they change nothing);
- all-zero rows with b = 0 are dropped (an all-zero row with b != 0: empty set);
- implied bounds: if row i gives |xi_j| <= (|b_i| + sum_{l != j} |a_il|) / |a_ij| <= 1
  with every other factor of row i in its box, xi_j's box is redundant, so xi_j is
  solved from row i and substituted: one factor and one row fewer. Pairs (i, j) are
  taken in batches where no chosen factor appears in another chosen row, so every
  bound used is implied by factors that keep their boxes (no circular argument).

Eliminations often form a chain (on G F p each one exposes the next implied
bound), so a round would remove a single factor and rebuild every matrix.
Small systems are therefore reduced on dense arrays one elimination at a time,
rechecking only the rows an elimination changed; large ones take the sparse
rounds.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .zonotope import Blocks, HybridZonotope, Vec, empty_set


def _unpack(Z: HybridZonotope):
    A = sp.hstack([Z.Ac.csr(), Z.Ab.csr()], format="csc")
    G = sp.hstack([Z.Gc.csr(), Z.Gb.csr()], format="csc")
    return A, G, Z.b.dense().copy(), Z.c.copy()


def _pack(A, G, b, c, ngc: int, box=None) -> HybridZonotope:
    A, G = sp.csc_array(A), sp.csc_array(G)
    def blk(M):
        coo = sp.coo_array(M)
        return Blocks.from_coo(coo.row.astype(np.int64), coo.col.astype(np.int64),
                               coo.data.astype(float), coo.shape)
    return HybridZonotope(blk(G[:, :ngc]), blk(G[:, ngc:]), c, blk(A[:, :ngc]), blk(A[:, ngc:]),
                          Vec.of(b), box=box)


def _implied(row_abs: np.ndarray, b_row: np.ndarray, row_sum: np.ndarray) -> np.ndarray:
    """Entries |a_ij| of row i whose factor's box [-1, 1] row i implies (see the docstring)."""
    return ((np.abs(b_row) + row_sum - row_abs <= row_abs)
            & (row_abs > 1e-12 * np.maximum(row_sum, 1.0)))


def _pick_pairs(A: sp.csr_array, b: np.ndarray, ngc: int) -> list[tuple[int, int]]:
    absA = abs(A)
    row_sum = np.asarray(absA.sum(axis=1)).reshape(-1)
    coo = sp.coo_array(absA)
    ok = (coo.col < ngc) & _implied(coo.data, b[coo.row], row_sum[coo.row])
    cand_rows, cand_cols = coo.row[ok], coo.col[ok]
    if len(cand_rows) == 0:
        return []
    Acsc, Acsr = sp.csc_array(A), sp.csr_array(A)
    blocked_rows, blocked_cols, pairs, used_rows = set(), set(), [], set()
    order = np.argsort(-coo.data[ok] / np.maximum(row_sum[cand_rows], 1e-300))
    for i, j in zip(cand_rows[order], cand_cols[order], strict=True):
        if i in used_rows or i in blocked_rows or j in blocked_cols:
            continue
        pairs.append((int(i), int(j)))
        used_rows.add(i)
        blocked_rows.update(Acsc.indices[Acsc.indptr[j]:Acsc.indptr[j + 1]].tolist())
        blocked_cols.update(Acsr.indices[Acsr.indptr[i]:Acsr.indptr[i + 1]].tolist())
    return pairs


def _eliminate(A, G, b, c, pairs):
    rows = np.array([i for i, _ in pairs])
    cols = np.array([j for _, j in pairs])
    A = sp.csc_array(A)
    piv = A[rows, cols]
    A_rows = sp.csr_array(A[rows, :])
    SA = sp.csc_array(A[:, cols]) @ sp.diags_array(1.0 / piv)
    SG = sp.csc_array(G[:, cols]) @ sp.diags_array(1.0 / piv)
    A_new = A - SA @ A_rows
    G_new = G - SG @ A_rows
    b_new = b - SA @ b[rows]
    c_new = c + SG @ b[rows]
    keep_r = np.setdiff1d(np.arange(A.shape[0]), rows)
    keep_c = np.setdiff1d(np.arange(A.shape[1]), cols)
    return (sp.csc_array(A_new)[keep_r][:, keep_c], sp.csc_array(G_new)[:, keep_c],
            b_new[keep_r], c_new, len(cols))


# Dense rounds up to this many entries of [A; G] (8 MB): far above G F p's 162 x 242.
DENSE_MAX_ENTRIES = 1_000_000


def reduce_exact(Z: HybridZonotope, rounds: int = 20, precheck: bool = True) -> HybridZonotope:
    """An equal set with no more factors or rows (Z itself when nothing can go).

    `precheck` first runs the first pass's tests on the raw entries, which is much
    cheaper than building the matrices when there is nothing to remove."""
    if Z.known_empty or Z.box is not None or (precheck and _nothing_to_remove(Z)):
        return Z
    if (Z.nc + Z.n) * (Z.ngc + Z.ngb) <= DENSE_MAX_ENTRIES:
        return _reduce_dense(Z)
    A, G, b, c = _unpack(Z)
    ngc = Z.ngc
    for _ in range(rounds):
        A, G, b, ngc, empty = _drop_unused(A, G, b, ngc)
        if empty:
            return empty_set(Z.n)
        pairs = _pick_pairs(sp.csr_array(A), b, ngc)
        if not pairs:
            break
        A, G, b, c, removed = _eliminate(A, G, b, c, pairs)
        ngc -= removed
    A, G, b, ngc, empty = _drop_unused(A, G, b, ngc)
    if empty:
        return empty_set(Z.n)
    return _pack(A, G, b, c, ngc)


def _reduce_dense(Z: HybridZonotope) -> HybridZonotope:
    """The same eliminations one at a time on dense arrays, driven by a worklist.

    Eliminating (i, j) changes only the rows with an entry in column j, so only
    those rows can gain an implied bound: they are (re)checked, nothing else.
    One elimination at a time is the plain argument of the module docstring
    (every bound used is implied by the current system), so no batch rule is needed.
    """
    A = np.hstack([Z.Ac.dense(), Z.Ab.dense()])
    G = np.hstack([Z.Gc.dense(), Z.Gb.dense()])
    b, c, ngc = Z.b.dense().copy(), Z.c.copy(), Z.ngc
    row_sum = np.abs(A).sum(axis=1)
    absA = np.abs(A)
    has_candidate = (_implied(absA[:, :ngc], b[:, None], row_sum[:, None])).any(axis=1)
    work = list(np.nonzero(has_candidate)[0][::-1])
    while work:
        i = work.pop()
        j = _best_implied(A[i, :ngc], b[i], row_sum[i])
        if j is None:
            continue
        touched = np.nonzero(A[:, j])[0]
        touched = touched[touched != i]
        cols = np.nonzero(A[i])[0]
        factor = A[i, cols] / A[i, j]
        shift = b[i] / A[i, j]
        b[touched] -= A[touched, j] * shift
        c += G[:, j] * shift
        A[np.ix_(touched, cols)] -= np.outer(A[touched, j], factor)
        G[:, cols] -= np.outer(G[:, j], factor)
        A[i], b[i], A[:, j], G[:, j] = 0.0, 0.0, 0.0, 0.0
        row_sum[touched] = np.abs(A[touched]).sum(axis=1)
        work.extend(touched.tolist())
    nonzero_rows = np.any(A != 0, axis=1)
    if np.any(np.abs(b[~nonzero_rows]) > 1e-12):
        return empty_set(Z.n)
    used = np.any(A != 0, axis=0) | np.any(G != 0, axis=0)
    ngc = int(np.sum(used[:ngc]))
    A, G, b = A[nonzero_rows][:, used], G[:, used], b[nonzero_rows]
    return _pack(sp.csc_array(A), sp.csc_array(G), b, c, ngc)


def _best_implied(row: np.ndarray, b_i: float, row_sum: float) -> int | None:
    """The continuous factor with the largest entry whose box row i implies, if any."""
    absr = np.abs(row)
    ok = _implied(absr, b_i, row_sum)
    if not ok.any():
        return None
    return int(np.argmax(np.where(ok, absr, -1.0)))


def _summed(blk: Blocks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A block's COO entries with duplicates summed and zeros dropped."""
    rows, cols, vals = blk.coo()
    keys, inv = np.unique(rows * max(blk.shape[1], 1) + cols, return_inverse=True)
    vals = np.bincount(inv.reshape(-1), weights=vals, minlength=len(keys))
    nz = vals != 0
    width = max(blk.shape[1], 1)
    return keys[nz] // width, keys[nz] % width, vals[nz]


def _nothing_to_remove(Z: HybridZonotope) -> bool:
    """True when one pass of reduce_exact would find no unused factor, no zero row and
    no implied bound: the same tests on the raw entries, without building the matrices."""
    (rc, cc, vc), (rb, cb, vb) = _summed(Z.Ac), _summed(Z.Ab)
    nc, ngc, ngb = Z.nc, Z.ngc, Z.ngb
    rows_used = np.bincount(np.concatenate([rc, rb]), minlength=nc) > 0
    used_c = np.bincount(cc, minlength=ngc) > 0
    used_b = np.bincount(cb, minlength=ngb) > 0
    used_c[_summed(Z.Gc)[1]] = True
    used_b[_summed(Z.Gb)[1]] = True
    if not (rows_used.all() and used_c.all() and used_b.all()):
        return False
    abs_c = np.abs(vc)
    row_sum = np.bincount(rc, weights=abs_c, minlength=nc) + \
        np.bincount(rb, weights=np.abs(vb), minlength=nc)
    b = Z.b.dense()
    return not _implied(abs_c, b[rc], row_sum[rc]).any()


def _drop_unused(A, G, b, ngc):
    A, G = sp.csc_array(A), sp.csc_array(G)
    A.eliminate_zeros()
    G.eliminate_zeros()
    row_nnz = np.diff(sp.csr_array(A).indptr)
    zero_rows = row_nnz == 0
    if np.any(np.abs(b[zero_rows]) > 1e-12):
        return A, G, b, ngc, True
    used = (np.diff(A.indptr) + np.diff(G.indptr)) > 0
    keep_c = np.nonzero(used)[0]
    keep_r = np.nonzero(~zero_rows)[0]
    ngc_new = int(np.sum(used[:ngc]))
    return A[keep_r][:, keep_c], G[:, keep_c], b[keep_r], ngc_new, False


def reduce_under(Z: HybridZonotope, max_generators: int) -> HybridZonotope:
    """A subset with at most `max_generators` continuous factors: the factors with the
    smallest columns in [Gc; Ac] are fixed at 0 (every such point is in Z)."""
    if Z.ngc <= max_generators:
        return Z
    A, G, b, c = _unpack(Z)
    norms = np.asarray(np.sqrt(abs(sp.vstack([G[:, :Z.ngc], A[:, :Z.ngc]])).power(2).sum(axis=0)))
    drop = np.argsort(norms.reshape(-1))[:Z.ngc - max_generators]
    keep = np.setdiff1d(np.arange(A.shape[1]), drop)
    return _pack(A[:, keep], G[:, keep], b, c, Z.ngc - len(drop))
