"""Independent answers for the hz tests (and bench/hz.py): exact LPs over input
sequences with the dynamics unrolled, brute force over grids, and zonoopt."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from pyspect_compiler.dynamics.model import LinearSystem


def double_integrator(dt: float = 0.5) -> LinearSystem:
    """x+ = x + dt v + dt^2/2 u, v+ = v + dt u (ZOH), x in [-100, 100], v in [-10, 10], |u| <= 1."""
    return LinearSystem(("x", "v"), ("u",), np.array([[1.0, dt], [0.0, 1.0]]),
                        np.array([[dt * dt / 2], [dt]]), np.zeros(2),
                        np.array([-100.0, -10.0]), np.array([100.0, 10.0]),
                        np.array([-1.0]), np.array([1.0]), dt)


def unrolled(system: LinearSystem, steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Phi, Gamma, kappa) with z_k = Phi[k] z_0 + Gamma[k] u + kappa[k] for k = 0..steps."""
    n, m = system.B.shape
    Phi = np.zeros((steps + 1, n, n))
    Gamma = np.zeros((steps + 1, n, m * steps))
    kappa = np.zeros((steps + 1, n))
    Phi[0] = np.eye(n)
    for k in range(steps):
        Phi[k + 1] = system.A @ Phi[k]
        Gamma[k + 1] = system.A @ Gamma[k]
        Gamma[k + 1][:, k * m:(k + 1) * m] = system.B
        kappa[k + 1] = system.A @ kappa[k] + system.c
    return Phi, Gamma, kappa


def _box_rows(system, steps, k_lo, k_hi, lo_k, hi_k):
    """A_ub u <= b_ub - A_z z0 encoding lo_k <= z_k <= hi_k for k in [k_lo, k_hi]."""
    Phi, Gamma, kappa = unrolled(system, steps)
    rows_u, rows_z, rhs = [], [], []
    for k in range(k_lo, k_hi + 1):
        lo, hi = lo_k(k), hi_k(k)
        rows_u += [Gamma[k], -Gamma[k]]
        rows_z += [Phi[k], -Phi[k]]
        rhs += [hi - kappa[k], -(lo - kappa[k])]
    return np.vstack(rows_u), np.vstack(rows_z), np.concatenate(rhs)


def stay_lp(system: LinearSystem, steps: int, lo_k, hi_k):
    """The exact discrete-time 'stay in [lo_k, hi_k] for k = 0..steps' LP data."""
    return _box_rows(system, steps, 0, steps, lo_k, hi_k)


def lp_feasible(Au: np.ndarray, Az: np.ndarray, rhs: np.ndarray, z0: np.ndarray,
                u_lo: float = -1.0, u_hi: float = 1.0) -> bool:
    res = linprog(np.zeros(Au.shape[1]), A_ub=Au, b_ub=rhs - Az @ z0,
                  bounds=(u_lo, u_hi), method="highs")
    return res.status == 0


def lp_max_ray(Au: np.ndarray, Az: np.ndarray, rhs: np.ndarray, direction: np.ndarray) -> float:
    """max r such that r * direction satisfies the LP (r >= 0): the boundary along a ray."""
    n_u = Au.shape[1]
    A = np.hstack([Au, (Az @ direction).reshape(-1, 1)])
    cost = np.zeros(n_u + 1)
    cost[-1] = -1.0
    res = linprog(cost, A_ub=A, b_ub=rhs, bounds=[(-1, 1)] * n_u + [(0, None)], method="highs")
    assert res.status == 0
    return float(res.x[-1])


def zonoopt_always(system: LinearSystem, steps: int, lo: np.ndarray, hi: np.ndarray,
                   target: tuple[np.ndarray, np.ndarray] | None = None):
    """G p with zonoopt: Sat_N = p, Sat_k = proj_z((p x U) ∩_[A B] Sat_{k+1}).

    With `target` = (lo, hi) of T: G ([lo, hi] U T) by the same chain from Sat_N = T
    (when T lies in [lo, hi]; G F p is [lo, hi] = the state box, T = p)."""
    import zonoopt as zo

    def zono_box(a, b):
        return zo.Zono(sp.csc_matrix(np.diag((b - a) / 2.0)), (a + b) / 2.0)

    p = zono_box(np.asarray(lo, float), np.asarray(hi, float))
    U = zono_box(system.u_lo, system.u_hi)
    pU = zo.cartesian_product(p, U)
    R = sp.csc_matrix(np.hstack([system.A, system.B]))
    dims = list(range(system.n))
    sat = p if target is None else zono_box(*(np.asarray(t, float) for t in target))
    for _ in range(steps):
        sat = zo.project_onto_dims(zo.intersection(pU, sat, R), dims)
    return sat
