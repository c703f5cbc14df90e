"""Test oracle: the HJ model with its dynamics as JAX closures (tests/dynamics/jaxgen.py),
independent of the generated program's JAX source (dynamics/text.to_python)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import jax.numpy as jnp
import numpy as np

from pyspect_compiler.dynamics.hj_parts import AffineParts, check_hj, hj_rhs
from pyspect_compiler.dynamics.model import HJSystem
from pyspect_compiler.frontend.ast import Expr, System, VarDecl

from .jaxgen import JaxFn, to_jax


def _bounds(decls: Sequence[VarDecl]) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([d.lo for d in decls], dtype=float),
            np.array([d.hi for d in decls], dtype=float))


def _evaluator(names: Sequence[str], exprs: Sequence[Expr]) -> Callable[[Sequence], list]:
    """values -> [expr_i(values)], every result broadcast to the values' common shape.

    The broadcast matters for constant entries (e.g. a gain of 1), which would
    otherwise come back as 0-d arrays while the runtime indexes grid shapes.
    """
    fns: list[JaxFn] = [to_jax(e) for e in exprs]
    names = tuple(names)

    def evaluate(values: Sequence) -> list:
        values = [jnp.asarray(v) for v in values]
        env = dict(zip(names, values, strict=True))
        shape = jnp.broadcast_shapes(*(v.shape for v in values)) if values else ()
        return [jnp.broadcast_to(fn(env), shape) for fn in fns]

    return evaluate


def _affine_callables(parts: AffineParts, states: tuple[str, ...]):
    """drift, input_gain, dist_gain callables over the state arrays."""
    drift = _evaluator(states, parts.drift)
    n = len(parts.drift)

    def gain(rows: tuple[tuple[Expr, ...], ...]) -> Callable[[Sequence], list]:
        width = len(rows[0]) if rows else 0
        flat = _evaluator(states, [e for row in rows for e in row])
        return lambda zs: _rows(flat(zs), n, width)

    return drift, gain(parts.input_gain), gain(parts.dist_gain)


def _rows(flat: list, n: int, width: int) -> list:
    return [flat[i * width:(i + 1) * width] for i in range(n)]


def hj_system(system: System) -> HJSystem:
    """The HJ model of a continuous-time system (CompileError when HJ cannot solve it)."""
    rhs = hj_rhs(system)
    parts = check_hj(system)
    states = tuple(s.name for s in system.states)
    inputs = tuple(u.name for u in system.inputs)
    dists = tuple(d.name for d in system.disturbances)
    affine = _affine_callables(parts, states) if parts else None
    flat_flow = _evaluator(states + inputs + dists, rhs)
    state_lo, state_hi = _bounds(system.states)
    u_lo, u_hi = _bounds(system.inputs)
    d_lo, d_hi = _bounds(system.disturbances)
    drift, input_gain, dist_gain = affine if affine else (None, None, None)
    return HJSystem(
        state_names=states, input_names=inputs, dist_names=dists,
        state_lo=state_lo, state_hi=state_hi,
        periodic=tuple(bool(s.periodic) for s in system.states),
        u_lo=u_lo, u_hi=u_hi, d_lo=d_lo, d_hi=d_hi,
        affine=affine is not None,
        drift=drift, input_gain=input_gain, dist_gain=dist_gain,
        flow=lambda zs, us, ds: flat_flow([*zs, *us, *ds]),
    )
