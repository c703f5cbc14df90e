"""Checks on a resolved system's equations shared by the HJ and HZ models."""

from __future__ import annotations

from ..diagnostics import CompileError
from ..frontend.ast import Equation, System, Var
from .symbolic import variables


def equations_in_state_order(system: System) -> list[Equation]:
    """One equation per state, in declaration order, all of one kind (' or +)."""
    by_state = {eq.state: eq for eq in system.equations}
    for state in system.states:
        if state.name not in by_state:
            raise CompileError(f"the state '{state.name}' has no equation", state.span,
                               f"add an equation `{state.name}' = ...`")
    equations = [by_state[s.name] for s in system.states]
    for eq in equations:
        if eq.kind != equations[0].kind:
            raise CompileError("continuous (x') and discrete (x+) equations are mixed",
                               eq.span, "write every equation with ' or every one with +")
    return equations


def reject_time_varying(equations: list[Equation], backend: str) -> None:
    """Time `t` in the dynamics: error at its first occurrence."""
    for eq in equations:
        for var in variables(eq.rhs):
            if isinstance(var, Var) and var.role == "time":
                raise CompileError(
                    f"the dynamics of '{eq.state}' depend on the time '{var.name}'",
                    var.span, f"the {backend} backend needs time-invariant dynamics")
