"""Repeated point membership in a set without binaries: one HiGHS LP, warm-started.

For Z = {G x + c | A x = b, x in [-1, 1]^ngc}, a point z lies in Z iff the
L1 distance LP

    min 1.(s+ + s-)  s.t.  A x = b,  G x + s+ - s- = z - c,  x in [-1, 1], s+-  >= 0

has optimum 0. The LP is always feasible when Z is not empty and only the
right-hand side of the last n rows depends on z, so one HiGHS model is built
per set and every query changes those n bounds and re-solves from the last
basis (a few dual simplex pivots instead of a cold solve with presolve).

Neither answer is taken on the solver's word (HiGHS's presolve misreports
some of these problems, see milp.py): "inside" needs a primal point that
checks, "outside" a dual bound that proves a positive distance. For any y_A
and any y_G with |y_G| <= 1, every x in the box with A x = b satisfies
    |z - c - G x|_1 >= y_A.b + y_G.(z - c) - |A^T y_A + G^T y_G|_1,
so the solver's row duals, clipped, give a lower bound on the distance that
is checked in numpy. A query that neither check settles returns None and
the caller falls back to a cold solve.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

try:  # scipy's own HiGHS binding: keeps a model (and its basis) between solves
    from scipy.optimize._highspy import _core as _highs
except ImportError:  # pragma: no cover - older or repackaged scipy: cold solves only
    _highs = None

# A point within this L1 distance (relative to its size) counts as inside: the
# same order as HiGHS's primal feasibility tolerance (1e-7) used by the cold path.
_INSIDE_TOL = 1e-7


def available() -> bool:
    return _highs is not None


class MembershipLP:
    """The distance LP of one set; `query(z - c)` is True, False or None (undecided)."""

    def __init__(self, A: sp.csr_array, b: np.ndarray, G: sp.csr_array) -> None:
        self.A, self.b, self.G = sp.csr_array(A), np.asarray(b, dtype=float), sp.csr_array(G)
        self.AT, self.GT = sp.csr_array(self.A.T), sp.csr_array(self.G.T)
        n, nv = self.G.shape
        self.n, self.nv, self.m = n, nv, self.A.shape[0]
        eye = sp.identity(n, format="csr")
        M = sp.vstack([sp.hstack([self.A, sp.csr_array((self.m, 2 * n))]),
                       sp.hstack([self.G, eye, -eye])], format="csc")
        M.sort_indices()
        lp = _highs.HighsLp()
        lp.num_col_, lp.num_row_ = nv + 2 * n, self.m + n
        lp.col_cost_ = np.concatenate([np.zeros(nv), np.ones(2 * n)])
        lp.col_lower_ = np.concatenate([-np.ones(nv), np.zeros(2 * n)])
        lp.col_upper_ = np.concatenate([np.ones(nv), np.full(2 * n, np.inf)])
        rhs = np.concatenate([self.b, np.zeros(n)])
        lp.row_lower_, lp.row_upper_ = rhs, rhs.copy()
        matrix = lp.a_matrix_
        matrix.format_ = _highs.MatrixFormat.kColwise
        matrix.num_col_, matrix.num_row_ = lp.num_col_, lp.num_row_
        matrix.start_, matrix.index_, matrix.value_ = M.indptr, M.indices, M.data
        self.highs = _highs._Highs()
        self.highs.setOptionValue("output_flag", False)
        self.highs.setOptionValue("presolve", "off")   # see milp.py: presolve misreports
        self.highs.passModel(lp)

    def query(self, target: np.ndarray) -> bool | None:
        """Is `target` (a point minus c) in G x over the feasible factors? None: undecided."""
        h = self.highs
        for k, value in enumerate(target):
            h.changeRowBounds(self.m + k, float(value), float(value))
        h.run()
        if h.getModelStatus() != _highs.HighsModelStatus.kOptimal:
            return None
        solution = h.getSolution()
        tol = _INSIDE_TOL * (1.0 + float(np.max(np.abs(target), initial=0.0)))
        if h.getInfo().objective_function_value <= tol:
            return True if self._inside(np.asarray(solution.col_value)[:self.nv], target,
                                        tol) else None
        if self._distance_bound(np.asarray(solution.row_dual), target) > 0.5 * tol:
            return False
        return None

    def _inside(self, x: np.ndarray, target: np.ndarray, tol: float) -> bool:
        scale = 1.0 + (float(np.max(np.abs(self.b))) if self.m else 0.0)
        residual = float(np.max(np.abs(self.A @ x - self.b))) if self.m else 0.0
        return bool(np.all(np.abs(x) <= 1.0 + 1e-9) and residual <= _INSIDE_TOL * scale
                    and float(np.sum(np.abs(self.G @ x - target))) <= 2.0 * tol)

    def _distance_bound(self, duals: np.ndarray, target: np.ndarray) -> float:
        """The certified lower bound on the L1 distance (see the module docstring)."""
        best = -np.inf
        for sign in (1.0, -1.0):  # either sign convention of the row duals is a valid y
            y_a, y_g = sign * duals[:self.m], np.clip(sign * duals[self.m:], -1.0, 1.0)
            reduced = self.AT @ y_a + self.GT @ y_g
            best = max(best, float(y_a @ self.b + y_g @ target - np.sum(np.abs(reduced))))
        return best
