"""Complement inside the state box X, exact up to the boundary (closed sets).

For a constrained zonotope Z = {G xi + c | A xi = b, |xi| <= 1} let
    t*(z) = min { t | G xi + c = z, A xi = b, |xi_j| <= t }.
Z = {t* <= 1}, and X minus Z has closure {z in X | t*(z) >= 1} (when some
feasible xi has |xi| < 1 everywhere, which we arrange by substituting factors
that are constant on Z). "t*(z) >= 1" is existential through the KKT system of
that LP: primal/dual feasibility are linear and each complementarity pair gets
one binary, with the big-M constants taken from a computed bound
T >= max_{z in X} t*(z) (interval arithmetic on a pseudo-inverse solution), so
the result is a hybrid zonotope. A hybrid zonotope is the union of its leaves
(feasible binary assignments), so its complement is the intersection of its
leaves' complements.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
from scipy.optimize import linprog

from .milp import feasible_leaves
from .ops import intersection
from .zonotope import HybridZonotope, empty_set

_TOL = 1e-9


def complement_in_box(Z: HybridZonotope, X: HybridZonotope) -> HybridZonotope:
    if Z.known_empty:
        return X
    Gc, Gb, c = Z.Gc.dense(), Z.Gb.dense(), Z.c
    Ac, Ab, b = Z.Ac.dense(), Z.Ab.dense(), Z.b.dense()
    result = X
    for xb in feasible_leaves(Z):
        leaf = _cz_complement(Gc, c + Gb @ xb, Ac, b - Ab @ xb, X)
        result = intersection(result, leaf)
        if result.known_empty:
            break
    return result


def _slater_form(G: np.ndarray, c: np.ndarray, A: np.ndarray, b: np.ndarray):
    """Substitute factors that are constant on the feasible set; None when it is empty."""
    for _ in range(G.shape[1] + 1):
        ng = G.shape[1]
        if A.shape[0] == 0 or ng == 0:
            return G, c, A, b
        # min t s.t. A xi = b, |xi| <= t  (variables xi, t)
        eye = np.eye(ng)
        A_ub = np.block([[eye, -np.ones((ng, 1))], [-eye, -np.ones((ng, 1))]])
        res = linprog(np.r_[np.zeros(ng), 1.0], A_ub=A_ub, b_ub=np.zeros(2 * ng),
                      A_eq=np.hstack([A, np.zeros((A.shape[0], 1))]), b_eq=b,
                      bounds=[(-1, 1)] * ng + [(0, 1)], method="highs")
        if res.status != 0:
            return None
        if res.fun < 1 - 1e-7:
            return G, c, A, b
        fixed = []
        for j in range(ng):
            e = eye[j]
            lo = linprog(e, A_eq=A, b_eq=b, bounds=(-1, 1), method="highs").fun
            hi = -linprog(-e, A_eq=A, b_eq=b, bounds=(-1, 1), method="highs").fun
            if hi - lo < 1e-9:
                fixed.append((j, (hi + lo) / 2))
        if not fixed:      # numerically borderline: treat as Slater (t0 = 1 within tolerance)
            return G, c, A, b
        idx = [j for j, _ in fixed]
        vals = np.array([v for _, v in fixed])
        keep = np.setdiff1d(np.arange(ng), idx)
        c = c + G[:, idx] @ vals
        b = b - A[:, idx] @ vals
        G, A = G[:, keep], A[:, keep]
    return G, c, A, b


def _independent_rows(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if A.shape[0] == 0:
        return A, b
    _q, r, piv = la.qr(A.T, pivoting=True, mode="economic")
    diag = np.abs(np.diag(r))
    rank = int(np.sum(diag > _TOL * max(1.0, diag.max(initial=0.0))))
    rows = np.sort(piv[:rank])
    return A[rows], b[rows]


def _cz_complement(G: np.ndarray, c: np.ndarray, A: np.ndarray, b: np.ndarray,
                   X: HybridZonotope) -> HybridZonotope:
    n = len(c)
    reduced = _slater_form(G, c, A, b)
    if reduced is None:
        return X                                  # the leaf is empty
    G, c, A, b = reduced
    A, b = _independent_rows(A, b)
    M = np.vstack([G, A])
    if G.shape[1] == 0 or np.linalg.matrix_rank(M) < M.shape[0]:
        return X                                  # Z has no interior: closure of X \ Z is X
    P = np.linalg.pinv(M)
    lo, hi = X.box
    center = P[:, :n] @ ((lo + hi) / 2 - c) + P[:, n:] @ b
    radius = np.abs(P[:, :n]) @ ((hi - lo) / 2)
    T = float(np.max(np.abs(center) + radius)) * (1 + 1e-9) + 1e-12
    if T <= 1.0 + 1e-7:
        return empty_set(n)                       # X is inside Z (up to its boundary)
    return intersection(_kkt_set(G, c, A, b, M, T), X)


def _kkt_set(G: np.ndarray, c: np.ndarray, A: np.ndarray, b: np.ndarray, M: np.ndarray,
             T: float) -> HybridZonotope:
    """{G xi + c | (xi, t) is optimal for t*(z) and t >= 1}, as a hybrid zonotope."""
    n, ng = G.shape
    nullsp = la.null_space(M)                     # mu - lambda must lie in range(M^T)
    # continuous factor blocks (each ng wide except t): eta, t, lam, mu, sp, sm, a1..a4
    names = ["eta", "t", "lam", "mu", "sp", "sm", "a1", "a2", "a3", "a4"]
    width = {k: (1 if k == "t" else ng) for k in names}
    col, start = {}, 0
    for k in names:
        col[k], start = start, start + width[k]
    ngc, ngb = start, 2 * ng
    rows_c, rows_b, rhs = [], [], []

    def row(entries: dict[str, np.ndarray], bins: np.ndarray | None, value: float) -> None:
        rc = np.zeros(ngc)
        for k, v in entries.items():
            rc[col[k]:col[k] + width[k]] += v
        rows_c.append(rc)
        rows_b.append(np.zeros(ngb) if bins is None else bins)
        rhs.append(value)

    for i in range(A.shape[0]):                   # A xi = b  with xi = T eta
        row({"eta": T * A[i]}, None, b[i])
    row({"lam": np.ones(ng), "mu": np.ones(ng)}, None, 2.0 - 2.0 * ng)
    for k in range(nullsp.shape[1]):
        row({"mu": nullsp[:, k] / 2, "lam": -nullsp[:, k] / 2}, None, 0.0)
    half_t = (T - 1) / 2
    for j in range(ng):
        e = np.eye(ng)[j]
        bin1, bin2 = np.zeros(ngb), np.zeros(ngb)
        bin1[j], bin2[ng + j] = 1.0, 1.0
        row({"sp": T * e, "t": -half_t, "eta": T * e}, None, (1 + T) / 2 - T)   # s+ = t - xi
        row({"sm": T * e, "t": -half_t, "eta": -T * e}, None, (1 + T) / 2 - T)  # s- = t + xi
        row({"lam": e, "a1": e}, -bin1, -1.0)     # lambda <= (1 + beta1)/2
        row({"sp": e, "a2": e}, bin1, -1.0)       # s+ <= T (1 - beta1)
        row({"mu": e, "a3": e}, -bin2, -1.0)      # mu <= (1 + beta2)/2
        row({"sm": e, "a4": e}, bin2, -1.0)       # s- <= T (1 - beta2)
    Gc = np.zeros((n, ngc))
    Gc[:, :ng] = T * G
    return HybridZonotope.from_dense(Gc, np.zeros((n, ngb)), c, np.array(rows_c),
                                     np.array(rows_b), np.array(rhs))
