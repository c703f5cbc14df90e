"""The one schema of backend options: backend names, keys, types, defaults, choices.

Below the front end (it imports only diagnostics): the resolver validates
`backend hj { ... }` / `backend hz { ... }` blocks against it
(frontend/resolve.py), the CLI's `--set hj.grid=181,181` is split here and
applied by frontend/overrides.py, and the backends read their numerics with
`frontend.overrides.backend_options(spec_file, "hj")`, defaults filled in and
types normalized. An option is anything with `key`, `value` and `span` (the
front end's `Option`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from .diagnostics import CompileError, Span

OptionValue = float | int | str | tuple  # tuple of OptionValue for lists


class Option(Protocol):
    key: str
    value: OptionValue
    span: Span


@dataclass(frozen=True)
class OptionSpec:
    """kind: "int", "float", "bool", "choice", "int_list" (one int per state),
    "devices" (an integer >= 1 or `all`) or "states" (a list of state names)."""

    kind: str
    default: OptionValue | None  # None for "int_list": the per-state default below
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    doc: str = ""
    static: bool = False  # it changes how static sets are represented too, not only solves
    maximum: float | None = None  # inclusive
    step_of_horizon: bool = False  # a time step: it must divide the horizon, MAX_STEPS at most


DEFAULT_GRID_POINTS = 41
MAX_STEPS = 5000  # time steps a step option may make of the horizon (hz set sizes grow per step)
MAX_TIME_SAMPLES = 100_000  # stored samples of an hj tube

SCHEMA: dict[str, dict[str, OptionSpec]] = {
    "hj": {
        "grid": OptionSpec("int_list", None, minimum=3, static=True,
                           doc=f"grid points per state (default {DEFAULT_GRID_POINTS} each)"),
        "accuracy": OptionSpec("choice", "weno5", ("first", "eno2", "weno3", "weno5"),
                               doc="spatial derivative scheme"),
        "integrator": OptionSpec("choice", "rk3", ("rk1", "rk2", "rk3"),
                                 doc="TVD Runge-Kutta order in time"),
        "time_samples": OptionSpec("int", 41, minimum=2, static=True,
                                   maximum=MAX_TIME_SAMPLES,
                                   doc="samples of a tube over the horizon"),
        "cfl": OptionSpec("float", 0.75, minimum=0.0, maximum=1.0,
                          doc="CFL number of the time step (0 < cfl <= 1)"),
        "dtype": OptionSpec("choice", "float32", ("float32", "float64"), static=True,
                            doc="array precision"),
        "devices": OptionSpec("devices", 1, minimum=1,
                              doc="devices the grid is split over (`all`: every one JAX sees)"),
        "shard": OptionSpec("states", None,
                            doc="the state whose grid axis is split over the devices "
                                "(default: the largest non-periodic one)"),
    },
    "hz": {
        "dt": OptionSpec("float", 0.5, minimum=0.0, step_of_horizon=True,
                         doc=f"time step of the discretization (s); it divides the horizon "
                             f"into at most {MAX_STEPS} steps"),
        "tubes": OptionSpec("bool", True, doc="compute temporal operators as tubes"),
        "reduction": OptionSpec("choice", "exact", ("exact", "none", "under"),
                                doc="generator/constraint reduction"),
        "max_generators": OptionSpec("int", 200, minimum=1,
                                     doc="continuous generators kept by reduction = under"),
    },
}

BACKENDS = tuple(SCHEMA)


def check_backend_name(name: str, span: Span | None = None) -> None:
    if name not in SCHEMA:
        raise CompileError(f"unknown backend '{name}'", span,
                           hint="valid backends: " + ", ".join(BACKENDS))


def check_option(backend: str, option: Option, key_span: Span, n_states: int | None,
                 states: tuple[str, ...] | None = None) -> None:
    """Raise a CompileError unless `option` is a valid option of `backend`."""
    schema = SCHEMA[backend]
    if option.key not in schema:
        raise CompileError(f"unknown option '{option.key}' for backend {backend}", key_span,
                           hint="valid keys: " + ", ".join(schema))
    normalize(schema[option.key], option, n_states, states)


def normalize(spec: OptionSpec, option: Option, n_states: int | None,
              states: tuple[str, ...] | None = None) -> OptionValue:
    """The option's value in its canonical Python type; CompileError when it has the wrong one.

    `states` (the system's state names, when known) checks a "states" option's names."""
    value, where = option.value, f"option '{option.key}'"
    if spec.kind == "devices":
        return normalize_devices(option, spec.minimum)
    if spec.kind == "states":
        return normalize_states(option, states)
    if spec.kind == "int_list":
        items = value if isinstance(value, tuple) else (value,)
        if not items or not all(is_int(v) for v in items):
            raise type_error(option, f"{where} needs a list of integers, e.g. [91, 91]")
        if n_states is not None and len(items) != n_states:
            raise type_error(option, f"{where} has {len(items)} entries but the system has "
                                     f"{n_states} states", "give one entry per state")
        if any(v < spec.minimum for v in items):
            raise type_error(option, f"{where} needs at least {spec.minimum:g} points per state")
        return tuple(int(v) for v in items)
    if spec.kind == "int":
        if not is_int(value) or value < spec.minimum or above(spec, value):
            raise type_error(option, f"{where} needs an integer >= {spec.minimum:g}"
                                     + bound_text(spec))
        return int(value)
    if spec.kind == "float":
        if (not is_number(value) or not math.isfinite(value) or value <= spec.minimum
                or above(spec, value)):
            raise type_error(option, f"{where} needs a number > {spec.minimum:g}"
                                     + bound_text(spec))
        return float(value)
    if spec.kind == "bool":
        if not isinstance(value, bool):
            raise type_error(option, f"{where} needs true or false")
        return value
    if not isinstance(value, str) or value not in spec.choices:
        raise type_error(option, f"{where} must be one of " + ", ".join(spec.choices))
    return value


def normalize_devices(option: Option, minimum: float) -> int | str:
    if option.value == "all" or (is_int(option.value) and option.value >= minimum):
        return option.value
    raise type_error(option, f"option '{option.key}' needs an integer >= {minimum:g} or `all`",
                     f"write e.g. `{option.key} = 4;` or `{option.key} = all;`")


def normalize_states(option: Option, states: tuple[str, ...] | None) -> tuple[str, ...]:
    """`[x]` or `x` -> ("x",): one state (a grid is split along one axis)."""
    items = option.value if isinstance(option.value, tuple) else (option.value,)
    hint = f"write e.g. `{option.key} = [{states[0] if states else 'x'}];`"
    if len(items) != 1 or not isinstance(items[0], str):
        raise type_error(option, f"option '{option.key}' needs one state name in a list", hint)
    if states is not None and items[0] not in states:
        raise type_error(option, f"option '{option.key}': no state named {items[0]!r}",
                         "states: " + ", ".join(states))
    return items


def above(spec: OptionSpec, value: float) -> bool:
    return spec.maximum is not None and value > spec.maximum


def bound_text(spec: OptionSpec) -> str:
    return "" if spec.maximum is None else f" and <= {spec.maximum:g}"


def horizon_problem(backend: str, options: dict[str, OptionValue], horizon: float,
                    continuous: bool, span: Span) -> CompileError | None:
    """Why the options cannot cover `horizon`: a step option (hz dt; 1 on a discrete
    system) must divide it into a whole number of steps, at most MAX_STEPS."""
    for key, spec in SCHEMA[backend].items():
        if not spec.step_of_horizon:
            continue
        dt = float(options[key]) if continuous else 1.0
        where = f"{backend}.{key} = {dt:g}" if continuous else "a discrete system's step"
        n = horizon / dt
        if n > MAX_STEPS:
            return CompileError(f"the horizon {horizon:g} makes {n:.3g} steps of {where}, "
                                f"more than the {MAX_STEPS} allowed", span,
                                hint=f"choose a larger {key} (at least {horizon / MAX_STEPS:g})")
        if round(n) < 1 or abs(round(n) * dt - horizon) > 1e-9 * max(1.0, horizon):
            return CompileError(f"the horizon {horizon:g} is not a whole number of {backend} "
                                f"steps of {key if continuous else 'one'} = {dt:g}", span,
                                hint=f"choose a {key} that divides the horizon, "
                                     f"e.g. --set {backend}.{key}={example(key)}")
    return None


def is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def type_error(option: Option, message: str, hint: str = "") -> CompileError:
    return CompileError(message, option.span,
                        hint=hint or f"write e.g. `{option.key} = {example(option.key)};`")


def example(key: str) -> str:
    for schema in SCHEMA.values():
        if key in schema:
            spec = schema[key]
            if spec.kind == "int_list":
                return "[91, 91]"
            if spec.kind == "bool":
                return "true"
            if spec.kind == "states":
                return "[x]"
            return str(spec.default)
    return "..."


def split_override(text: str) -> tuple[str, str, str, Span, Span]:
    """`hj.grid=181,181` -> ("hj", "grid", "181,181", key span, value span) on file <--set>."""
    whole = Span("<--set>", 1, 1, 1, len(text) + 1, text)
    name, eq, value = text.partition("=")
    backend, dot, key = name.strip().partition(".")
    if not eq or not dot or not backend or not key:
        raise CompileError(f"malformed override '{text}'", whole,
                           hint="write BACKEND.KEY=VALUE, e.g. --set hj.grid=181,181")
    key_col = text.index(key, len(backend) + 1) + 1
    key_span = Span("<--set>", 1, key_col, 1, key_col + len(key), text)
    if backend not in SCHEMA:
        key_span = Span("<--set>", 1, 1, 1, len(backend) + 1, text)
    value_col = len(name) + 2
    value_span = Span("<--set>", 1, value_col, 1, max(value_col + 1, len(text) + 1), text)
    return backend, key.strip(), value, key_span, value_span
