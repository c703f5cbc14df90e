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
from ...frontend.params import number_source, params_in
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


def _open(system: System) -> str:
    """`open_axes=(...)` when a state is open (a window of an unbounded axis), else nothing."""
    if not any(s.open for s in system.states):
        return ""
    return f" open_axes={literal(tuple(bool(s.open) for s in system.states))},"


def _bounds(decls) -> str:
    lo = ", ".join(number_source(d.lo) for d in decls)
    hi = ", ".join(number_source(d.hi) for d in decls)
    return f"np.array([{lo}], dtype=float), np.array([{hi}], dtype=float)"


def _layout(system: System, options: Mapping[str, Any]) -> tuple[str, str]:
    """(the state the grid is split along, a comment saying how it is laid out)."""
    names = [s.name for s in system.states]
    shape = options.get("grid") or ()
    periodic = [bool(s.periodic) for s in system.states]
    axis = shard_axis(names, shape, periodic, options.get("shard"))
    return axis, describe(names, shape, options.get("devices", 1), axis)


def _system(system: System) -> str:
    src, kwargs = _dynamics(system)
    names = lambda decls: literal(tuple(d.name for d in decls))  # noqa: E731
    return f'''{src}

STATE_LO, STATE_HI = {_bounds(system.states)}
U_LO, U_HI = {_bounds(system.inputs)}
D_LO, D_HI = {_bounds(system.disturbances)}
SYSTEM = HJSystem(
    state_names={names(system.states)}, input_names={names(system.inputs)},
    dist_names={names(system.disturbances)}, state_lo=STATE_LO, state_hi=STATE_HI,
    periodic={literal(tuple(bool(s.periodic) for s in system.states))},{_open(system)}
    u_lo=U_LO, u_hi=U_HI, d_lo=D_LO, d_hi=D_HI,
    {kwargs})'''


def fixed_params(spec_file: SpecFile) -> dict[str, str]:
    """Params of the state box or the horizon, which shape the grid and the time samples;
    the dynamics' functions and input bounds read P when a context is built."""
    fixed = {n: "sets the grid (a state bound)" for n in params_in(spec_file.system.states)}
    fixed.update({n: "sets the time samples (the horizon)" for n in params_in(spec_file.horizon)})
    return fixed


def prelude(spec_file: SpecFile, options: Mapping[str, Any], params: str = "") -> str:
    """`params` (backends/codegen.params_block) declares PARAMS; the system is then built
    by make_system(P) for each context, since its functions and bounds read P."""
    system, horizon = spec_file.system, spec_file.horizon
    opts = ", ".join(f"{k}={literal(options[k])}" for k in RUNTIME_OPTIONS if k in options)
    layout = _layout(system, options)
    body = _system(system)
    if params:
        indented = "\n".join(f"    {line}" if line else "" for line in body.splitlines())
        body = (f"{params}\n\ndef make_system(P):\n    \"\"\"The system for param values P."
                f"\"\"\"\n{indented}\n    return SYSTEM\n\n\nSYSTEM = make_system(PARAMS)")
    system_of = "make_system(P)" if params else "SYSTEM"
    declared = "PARAMS, GUARDS, FIXED" if params else "{}, (), {}"
    return f'''import jax.numpy as jnp
import numpy as np

from pyspect_compiler.backends.hj import runtime as rt
from pyspect_compiler.dynamics.model import HJSystem, on_grid

# system {system.name}
{body}


def CONTEXT(progress=None, params=None):
    """progress(solve, done, total) is called after each time sample of a big solve;
    params (name -> value) overrides the file's `param`s."""
    # {layout[1]}
    P = rt.param_values({declared}, params)
    return rt.HJContext({system_of}, horizon={float(horizon)!r}, {opts},
                        shard={layout[0]!r}, progress=progress, params=P)


def summary(result):
    return f"fraction inside at t=0: {{result.fraction():.4f}}"
'''
