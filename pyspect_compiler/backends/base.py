"""The Backend capability protocol: what a backend can compute and how exactly.

A backend declares, for EVERY op of the op table (ir/ops.py), either its
inherent approximation direction (exact, under, over) or `Unsupported(reason)`
(a test enforces the coverage). It also says which logic it lowers to by
default, whether its temporal results are tubes, and whether it can handle a
system at all. The type checker reads nothing else, so `pyspect check` works
before any numerical code exists.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from ..diagnostics import CompileError, Span
from ..frontend.ast import System
from ..ir.approx import Approx
from ..ir.ops import OPS
from ..ir.typing import Direction, TypingContext, Unsupported

__all__ = ["BACKEND_NAMES", "Backend", "Direction", "SystemProblem", "Unsupported",
           "get_backend", "logic_level_unsupported", "problem_of", "typing_context"]

BACKEND_NAMES = ("hj", "hz")


@dataclass(frozen=True)
class SystemProblem:
    """Why a backend cannot compute anything for a system, at the declaration to blame."""

    message: str
    span: Span
    hint: str = ""


def problem_of(build: Callable[[System], Any], system: System) -> SystemProblem | None:
    """The CompileError that building a backend's model of `system` raises, as a problem."""
    try:
        build(system)
    except CompileError as err:
        return SystemProblem(err.message, err.span, err.hint)
    return None


class Backend(Protocol):
    name: str
    default_logic: str  # "ltl_ct" | "ltl"

    def capabilities(self, options: Mapping[str, Any]) -> dict[str, Direction]:
        """op name -> inherent direction or Unsupported, for every op in OPS."""

    def tubes(self, options: Mapping[str, Any]) -> bool:
        """Whether temporal ops produce tubes (False: one set over a fresh horizon)."""

    def system_problem(self, system: System | None) -> SystemProblem | None:
        """Why this backend cannot handle `system` at all, or None."""


def logic_level_unsupported(table: dict[str, Direction], backend: str) -> None:
    """Declare every logic-level op unsupported: the passes must lower them."""
    for name, opdef in OPS.items():
        if opdef.family == "logic" and name not in table:
            table[name] = Unsupported(
                f"{name} is a logic-level op that no pass lowered for {backend}"
                " (run the default pipeline, or add the missing pass to --passes)")


def get_backend(name: str) -> Backend:
    if name not in BACKEND_NAMES:
        raise CompileError(f"unknown backend '{name}'",
                           hint="valid backends: " + ", ".join(BACKEND_NAMES))
    return importlib.import_module(f".{name}.capabilities", __package__).BACKEND


def typing_context(backend: Backend, options: Mapping[str, Any],
                   system: System | None) -> TypingContext:
    return TypingContext(backend=backend.name, directions=backend.capabilities(options),
                         disturbance=bool(system and system.disturbances),
                         tubes=backend.tubes(options))


EXACT = Approx.EXACT
UNDER = Approx.UNDER
SET_ALGEBRA = ("box", "halfspace", "universe", "empty", "complement", "intersect", "union")
