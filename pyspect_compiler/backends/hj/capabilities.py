"""What the HJ (level-set) backend computes, and how exactly (DESIGN.md §5, §6).

Level sets on a grid: the set algebra is exact (complement -V, intersect max,
union min); reach and rci are under-approximations (the paper's convention
for grid solutions). HJ solves continuous-time problems: it has no discrete
predecessor, so no X. Every temporal result is a tube over the horizon.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ...dynamics.hj_parts import check_hj
from ...frontend.ast import System
from ..base import (
    EXACT,
    SET_ALGEBRA,
    UNDER,
    Direction,
    SystemProblem,
    Unsupported,
    logic_level_unsupported,
    problem_of,
)

DISCRETE = ("HJ solves continuous-time problems; {op} is a discrete-time op"
            " (logic ltl): use the hz backend")


class HJBackend:
    name = "hj"
    default_logic = "ltl_ct"

    def capabilities(self, options: Mapping[str, Any]) -> dict[str, Direction]:
        table: dict[str, Direction] = {op: EXACT for op in SET_ALGEBRA}
        table.update(reach=UNDER, rci=UNDER)
        for op in ("pre", "until_d", "always_d"):
            table[op] = Unsupported(DISCRETE.format(op=op))
        table["tl.next"] = Unsupported(
            "X (next) is not in ltl_ct, hj's logic: hj has no pre (use the hz backend)")
        logic_level_unsupported(table, self.name)
        return table

    def tubes(self, options: Mapping[str, Any]) -> bool:
        return True

    def system_problem(self, system: System | None) -> SystemProblem | None:
        """Dynamics HJ cannot solve (discrete time, no closed-form optimal input), or None.

        Disturbances are fine: ∀d enters the Hamiltonian.
        """
        return None if system is None else problem_of(check_hj, system)


BACKEND = HJBackend()
