"""Linear models for the HZ runtime: (A, B, c) from the equations, ZOH discretization."""

from __future__ import annotations

import numpy as np

from ..diagnostics import CompileError
from ..frontend.ast import Expr, Num, System
from .equations import equations_in_state_order, reject_time_varying
from .model import LinearSystem
from .symbolic import affine_decompose
from .text import to_text

LINEAR_HINT = "the hz backend needs linear dynamics; use backend hj"


def _constant(expr: Expr) -> float:
    """A coefficient's value: every variable was split off and time rejected, so a Num."""
    if not isinstance(expr, Num):
        raise CompileError(f"the coefficient {to_text(expr)} is not a constant", expr.span,
                           LINEAR_HINT)
    return float(expr.value)


def reject_disturbances(system: System) -> None:
    """The one rejection of a disturbance by hz (its linear model has no adversary yet)."""
    if system.disturbances:
        d = system.disturbances[0]
        raise CompileError(f"the hz backend does not support disturbances yet (system"
                           f" `{system.name}` declares disturbance `{d.name}`)", d.span,
                           "use the hj backend, or remove the disturbance")


def linear_matrices(system: System) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, c) with rhs = A z + B u + c, as written (continuous or discrete)."""
    reject_disturbances(system)
    states = [s.name for s in system.states]
    inputs = [u.name for u in system.inputs]
    n, m = len(states), len(inputs)
    A, B, c = np.zeros((n, n)), np.zeros((n, m)), np.zeros(n)
    equations = equations_in_state_order(system)
    reject_time_varying(equations, "hz")
    for i, eq in enumerate(equations):
        coeffs, rest = affine_decompose(eq.rhs, states + inputs, LINEAR_HINT)
        A[i] = [_constant(coeffs[s]) for s in states]
        B[i] = [_constant(coeffs[u]) for u in inputs]
        c[i] = _constant(rest)
    return A, B, c


def zoh(A: np.ndarray, B: np.ndarray, c: np.ndarray,
        dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact zero-order hold of dz/dt = A z + B u + c over dt.

    exp([[A, B, c], [0, 0, 0]] dt) = [[Ad, Bd, cd], [0, I, 0...]]: one matrix
    exponential gives all three, including singular A (e.g. integrators).
    """
    n, m = B.shape
    M = np.zeros((n + m + 1, n + m + 1))
    M[:n, :n], M[:n, n:n + m], M[:n, n + m] = A, B, c
    from scipy.linalg import expm  # here: checking a system (capabilities) needs no scipy

    E = expm(M * dt)
    return E[:n, :n], E[:n, n:n + m], E[:n, n + m]


def linear_system(system: System, dt: float = 1.0) -> LinearSystem:
    """The discrete-time model z+ = A z + B u + c; continuous systems by ZOH over dt.

    For `x+` systems the matrices are taken as written and dt only records the
    seconds per step.
    """
    if not dt > 0:
        raise CompileError(f"the time step dt must be positive, got {dt}",
                           hint="set dt in the backend hz block to a positive number")
    A, B, c = linear_matrices(system)
    if system.time == "continuous":
        A, B, c = zoh(A, B, c, dt)
    return LinearSystem(
        state_names=tuple(s.name for s in system.states),
        input_names=tuple(u.name for u in system.inputs),
        A=A, B=B, c=c,
        state_lo=np.array([s.lo for s in system.states], dtype=float),
        state_hi=np.array([s.hi for s in system.states], dtype=float),
        u_lo=np.array([u.lo for u in system.inputs], dtype=float),
        u_hi=np.array([u.hi for u in system.inputs], dtype=float),
        dt=float(dt),
    )
