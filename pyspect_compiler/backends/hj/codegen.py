"""The hj prelude of a generated module: the dynamics as JAX source, the options.

Control-affine dynamics are written as drift + input_gain u + dist_gain d, so
the runtime builds the closed-form Hamiltonian; otherwise `flow` is written
and the runtime evaluates it at the input box's vertices.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ...dynamics.hj_parts import affine_parts, hj_rhs
from ...dynamics.text import to_python
from ...frontend.ast import Expr, SpecFile, System
from ..codegen import literal, py_name, unpack
from .layout import describe, shard_axis

RUNTIME_OPTIONS = ("grid", "accuracy", "integrator", "time_samples", "cfl", "dtype", "devices")


def _expr(e: Expr) -> str:
    return to_python(e, py_name, module="jnp")


def _fn(name: str, doc: str, args: str, body: str, states: Sequence[str],
        extra: str = "") -> str:
    return (f"def {name}({args}):\n    \"\"\"{doc}\"\"\"\n" + unpack(states, "z") + extra
            + f"    return on_grid(z, {body})\n")


def _rows(rows: Sequence[Sequence[Expr]]) -> str:
    return "[" + ", ".join("[" + ", ".join(_expr(e) for e in row) + "]" for row in rows) + "]"


def _dynamics(system: System) -> tuple[str, str]:
    """(function definitions, HJSystem keyword arguments)."""
    states = [s.name for s in system.states]
    rhs = hj_rhs(system)
    parts = affine_parts(system, rhs)
    if parts is not None:
        drift = "[" + ", ".join(_expr(e) for e in parts.drift) + "]"
        src = (_fn("drift", "dz/dt without inputs and disturbances.", "z", drift, states)
               + "\n\n" + _fn("input_gain", "d(dz/dt)/du: [state][input].", "z",
                              _rows(parts.input_gain), states)
               + "\n\n" + _fn("dist_gain", "d(dz/dt)/dd: [state][disturbance].", "z",
                              _rows(parts.dist_gain), states))
        return src, ("affine=True, drift=drift, input_gain=input_gain, dist_gain=dist_gain,"
                     " flow=None")
    extra = (unpack([u.name for u in system.inputs], "u")
             + unpack([d.name for d in system.disturbances], "d"))
    body = "[" + ", ".join(_expr(e) for e in rhs) + "]"
    src = _fn("flow", "dz/dt = f(z, u, d); each input enters monotonically (box vertices).",
              "z, u, d", body, states, extra)
    return src, "affine=False, flow=flow"


def _bounds(decls) -> str:
    lo = ", ".join(repr(float(d.lo)) for d in decls)
    hi = ", ".join(repr(float(d.hi)) for d in decls)
    return f"np.array([{lo}], dtype=float), np.array([{hi}], dtype=float)"


def _layout(system: System, options: Mapping[str, Any]) -> tuple[str, str]:
    """(the state the grid is split along, a comment saying how it is laid out)."""
    names = [s.name for s in system.states]
    shape = options.get("grid") or ()
    periodic = [bool(s.periodic) for s in system.states]
    axis = shard_axis(names, shape, periodic, options.get("shard"))
    return axis, describe(names, shape, options.get("devices", 1), axis)


def prelude(spec_file: SpecFile, options: Mapping[str, Any]) -> str:
    system, horizon = spec_file.system, spec_file.horizon
    src, kwargs = _dynamics(system)
    names = lambda decls: literal(tuple(d.name for d in decls))  # noqa: E731
    opts = ", ".join(f"{k}={literal(options[k])}" for k in RUNTIME_OPTIONS if k in options)
    layout = _layout(system, options)
    return f'''import jax.numpy as jnp
import numpy as np

from pyspect_compiler.backends.hj import runtime as rt
from pyspect_compiler.dynamics.model import HJSystem, on_grid

# system {system.name}
{src}

STATE_LO, STATE_HI = {_bounds(system.states)}
U_LO, U_HI = {_bounds(system.inputs)}
D_LO, D_HI = {_bounds(system.disturbances)}
SYSTEM = HJSystem(
    state_names={names(system.states)}, input_names={names(system.inputs)},
    dist_names={names(system.disturbances)}, state_lo=STATE_LO, state_hi=STATE_HI,
    periodic={literal(tuple(bool(s.periodic) for s in system.states))},
    u_lo=U_LO, u_hi=U_HI, d_lo=D_LO, d_hi=D_HI,
    {kwargs})


def CONTEXT(progress=None):
    """progress(solve, done, total) is called after each time sample of a big solve."""
    # {layout[1]}
    return rt.HJContext(SYSTEM, horizon={float(horizon)!r}, {opts},
                        shard={layout[0]!r}, progress=progress)


def summary(result):
    return f"fraction inside at t=0: {{result.fraction():.4f}}"
'''
