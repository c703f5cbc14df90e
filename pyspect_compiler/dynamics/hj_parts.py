"""The symbolic side of the HJ model, without JAX: checked and split dynamics.

`pyspect check --backend hj` needs to know whether HJ can solve a system
(continuous time; control-affine, or monotone in each input) but must not pay
for importing JAX; the generated program's prelude (backends/hj/codegen.py) writes the JAX
source from these parts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..diagnostics import CompileError
from ..frontend.ast import Expr, System
from .equations import equations_in_state_order, reject_time_varying
from .monotone import check_vertex_optimal
from .symbolic import affine_decompose, simplify


@dataclass(frozen=True)
class AffineParts:
    """f = drift + input_gain u + dist_gain d, as expressions over the states."""

    drift: tuple[Expr, ...]
    input_gain: tuple[tuple[Expr, ...], ...]  # [state][input]
    dist_gain: tuple[tuple[Expr, ...], ...]  # [state][disturbance]


def affine_parts(system: System, rhs: Sequence[Expr]) -> AffineParts | None:
    """The control- and disturbance-affine split of f, or None when f is not affine."""
    inputs = tuple(u.name for u in system.inputs)
    dists = tuple(d.name for d in system.disturbances)
    try:
        parts = [affine_decompose(e, inputs + dists) for e in rhs]
    except CompileError:
        return None
    return AffineParts(
        drift=tuple(rest for _, rest in parts),
        input_gain=tuple(tuple(coeffs[u] for u in inputs) for coeffs, _ in parts),
        dist_gain=tuple(tuple(coeffs[d] for d in dists) for coeffs, _ in parts))


def hj_rhs(system: System) -> list[Expr]:
    """The simplified right-hand sides in state order (CompileError when HJ cannot use them)."""
    equations = equations_in_state_order(system)
    if equations and equations[0].kind == "+":
        raise CompileError("HJ needs continuous-time dynamics", equations[0].span,
                           "write the equations as x' = ..., or use backend hz")
    reject_time_varying(equations, "hj")
    return [simplify(eq.rhs) for eq in equations]


def check_hj(system: System) -> AffineParts | None:
    """The affine split, or None for monotone-vertex dynamics; CompileError if HJ cannot."""
    rhs = hj_rhs(system)
    parts = affine_parts(system, rhs)
    if parts is None:
        check_vertex_optimal(system, rhs)
    return parts
