"""Emptiness, point membership and bounds of hybrid zonotopes by MILP (HiGHS).

Binaries xb in {-1, 1} enter the solver as 0-1 integers w with xb = 2 w - 1.
A set without binaries is an LP (`linprog`); otherwise `milp`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

from . import membership
from .zonotope import HybridZonotope

_FEASIBLE, _INFEASIBLE = 0, 2


def _factor_system(Z: HybridZonotope) -> tuple[sp.csr_array, np.ndarray, sp.csr_array, np.ndarray]:
    """(A_eq, b_eq) of the factor constraints and (G, c) of the map, in 0-1 binaries."""
    key = "factor_system"
    if key not in Z.cache:
        if Z.ngb == 0:   # most sets: no binary columns to append
            Z.cache[key] = (Z.Ac.csr(), Z.b.dense().copy(), Z.Gc.csr(), Z.c.copy())
            return Z.cache[key]
        Ab, Gb = Z.Ab.csr(), Z.Gb.csr()
        ones = np.ones(Z.ngb)
        A = sp.hstack([Z.Ac.csr(), 2.0 * Ab], format="csr")
        b = Z.b.dense() + Ab @ ones
        G = sp.hstack([Z.Gc.csr(), 2.0 * Gb], format="csr")
        c = Z.c - Gb @ ones
        Z.cache[key] = (A, b, G, c)
    return Z.cache[key]


def _solve(Z: HybridZonotope, A: sp.csr_array, b: np.ndarray, cost: np.ndarray):
    """Minimize cost·x over the factors subject to A x = b; returns the scipy result."""
    lo = np.concatenate([-np.ones(Z.ngc), np.zeros(Z.ngb)])
    hi = np.ones(Z.ngc + Z.ngb)
    if Z.ngb == 0:
        if A.shape[0] == 0:
            A, b = None, None
        return linprog(cost, A_eq=A, b_eq=b, bounds=np.column_stack([lo, hi]), method="highs")
    integrality = np.concatenate([np.zeros(Z.ngc), np.ones(Z.ngb)])
    return solve_equality(cost, A, b, lo, hi, integrality)


def solve_equality(cost: np.ndarray, A: sp.csr_array, b: np.ndarray, lo: np.ndarray,
                   hi: np.ndarray, integrality: np.ndarray):
    """min cost·x subject to A x = b, lo <= x <= hi, x_j integer where integrality_j = 1.

    Always through `milp`, LPs too: for the small repeated problems of a policy its
    overhead per call is about 2/3 of `linprog`'s (same HiGHS underneath)."""
    cons = [LinearConstraint(A, b, b)] if A.shape[0] else []
    # HiGHS (scipy 1.17) misreports some feasible problems of these sets infeasible,
    # with presolve on (tests/backends/hz/test_temporal.py::test_until_against_lp) and off
    # (a 10-step G (q U p) over an until tube, tests/backends/hz/test_always_until.py). A
    # feasible answer carries a certificate, so an "infeasible" gets a second opinion
    # with presolve on, kept only if its solution checks.
    res = milp(cost, constraints=cons, integrality=integrality, bounds=Bounds(lo, hi),
               options={"presolve": False})
    if res.status == _INFEASIBLE:
        retry = milp(cost, constraints=cons, integrality=integrality, bounds=Bounds(lo, hi))
        if retry.status == _FEASIBLE and _certifies(retry.x, A, b, integrality, lo, hi):
            return retry
    return res


def _certifies(x: np.ndarray, A: sp.csr_array, b: np.ndarray, integrality: np.ndarray,
               lo: np.ndarray, hi: np.ndarray, tol: float = 1e-6) -> bool:
    """x satisfies A x = b, its bounds and integrality (up to a solver's tolerance)."""
    w = x[integrality > 0]
    scale = 1.0 + (float(np.max(np.abs(b))) if len(b) else 0.0)
    residual = float(np.max(np.abs(A @ x - b))) if A.shape[0] else 0.0
    return bool(residual <= tol * scale and np.all(np.abs(w - np.round(w)) <= tol)
                and np.all(x >= lo - tol) and np.all(x <= hi + tol))


def is_empty(Z: HybridZonotope) -> bool:
    """True when no factor values satisfy the constraints."""
    if Z.known_empty:
        return True
    if "empty" not in Z.cache:
        A, b, _G, _c = _factor_system(Z)
        res = _solve(Z, A, b, np.zeros(Z.ngc + Z.ngb))
        Z.cache["empty"] = res.status != _FEASIBLE
    return Z.cache["empty"]


def contains(Z: HybridZonotope, point: np.ndarray) -> bool:
    """Exact point membership (up to the solver's feasibility tolerance, about 1e-7).

    Without binaries the query goes to the set's warm-started distance LP
    (membership.py), whose answers carry certificates; a query it cannot
    certify, and every set with binaries, gets a cold solve."""
    if Z.known_empty:
        return False
    point = np.asarray(point, dtype=float).reshape(-1)
    if Z.box is not None:
        return bool(np.all(point >= Z.box[0]) and np.all(point <= Z.box[1]))
    A, b, G, c = _factor_system(Z)
    if Z.ngb == 0 and membership.available():
        if "membership" not in Z.cache:
            Z.cache["membership"] = membership.MembershipLP(A, b, G)
        answer = Z.cache["membership"].query(point - c)
        if answer is not None:
            return answer
    return _contains_cold(Z, point)


def contains_many(Z: HybridZonotope, points: np.ndarray) -> np.ndarray:
    """`contains` for each row of `points` (an (m, n) array), as a bool array.

    The points are visited in order of angle around their mean, so that each
    warm-started query starts from the basis of a nearby point."""
    points = np.asarray(points, dtype=float).reshape(-1, Z.n)
    out = np.zeros(len(points), dtype=bool)
    if len(points) == 0:
        return out
    offset = points - points.mean(axis=0)
    order = np.argsort(np.arctan2(offset[:, 1], offset[:, 0])) if Z.n >= 2 else \
        np.argsort(points[:, 0])
    for i in order:
        out[i] = contains(Z, points[i])
    return out


def _contains_cold(Z: HybridZonotope, point: np.ndarray) -> bool:
    """One feasibility problem from scratch (with the second opinion of _solve)."""
    A, b, G, c = _factor_system(Z)
    A_all = sp.vstack([A, G], format="csr")
    b_all = np.concatenate([b, point - c])
    res = _solve(Z, A_all, b_all, np.zeros(Z.ngc + Z.ngb))
    return res.status == _FEASIBLE


def support(Z: HybridZonotope, direction: np.ndarray) -> float:
    """max direction·z over Z (-inf when Z is empty)."""
    direction = np.asarray(direction, dtype=float)
    A, b, G, c = _factor_system(Z)
    cost = -(G.T @ direction)
    res = _solve(Z, A, b, np.asarray(cost).reshape(-1))
    if res.status != _FEASIBLE:
        return -np.inf
    return float(-res.fun + direction @ c)


def bounds(Z: HybridZonotope) -> tuple[np.ndarray, np.ndarray]:
    """The tightest box around Z: 2 n optimizations."""
    eye = np.eye(Z.n)
    hi = np.array([support(Z, e) for e in eye])
    lo = np.array([-support(Z, -e) for e in eye])
    return lo, hi


def feasible_leaves(Z: HybridZonotope, limit: int = 4096) -> list[np.ndarray]:
    """All binary assignments (in {-1, 1}) whose continuous part is feasible."""
    if Z.ngb == 0:
        return [np.zeros(0)] if not is_empty(Z) else []
    if 2 ** Z.ngb > limit:
        raise ValueError(f"too many binary factors to enumerate ({Z.ngb})")
    Ac, Ab, b = Z.Ac.csr(), Z.Ab.csr(), Z.b.dense()
    leaves = []
    for code in range(2 ** Z.ngb):
        xb = np.array([1.0 if (code >> i) & 1 else -1.0 for i in range(Z.ngb)])
        rhs = b - Ab @ xb
        res = linprog(np.zeros(Z.ngc), A_eq=Ac if Ac.shape[0] else None,
                      b_eq=rhs if Ac.shape[0] else None,
                      bounds=(-1, 1), method="highs") if Z.ngc else None
        ok = res.status == _FEASIBLE if res is not None else bool(np.allclose(rhs, 0))
        if ok:
            leaves.append(xb)
    return leaves

