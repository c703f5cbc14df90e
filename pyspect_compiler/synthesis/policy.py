"""A spec's feedback policy π(t, z, m) -> (u, m'): the mode machine over a NodeController.

`realize_policy(compiled, spec)` generates the spec's program, realizes it
keeping the sets of the nodes the mode machine reads (program(ctx, nodes=...)),
and asks the generated module's runtime for its controller; nothing here
knows which backend that is.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..backends.codegen import load_module
from ..backends.policy import Admissible, NodeController
from .modes import ModeMachine, build_machine, decide


@dataclass
class Policy:
    """Callable as policy(t, z, mode=None) -> (u, mode); batched when z is (N, n).

    A mode is (index, since): the mode machine's mode and the time it was entered
    (NaN: at this decision), the clock of a bounded operator's window; batched,
    a pair of (N,) arrays. mode=None starts the spec; a bare index starts its clock now."""

    spec: str
    machine: ModeMachine
    controller: NodeController
    result: Any                       # the backend's result of the spec's root
    spec_file: Any
    backend: str
    timings: dict[str, float] = field(default_factory=dict)

    def __call__(self, t: float, z: np.ndarray, mode: Any = None) -> tuple[np.ndarray, Any]:
        return control(self.machine, self.controller, t, z, mode)

    def initial_modes(self, count: int) -> np.ndarray:
        return np.full(count, self.machine.start, dtype=np.int64)

    def inside(self, z: np.ndarray, t: float = 0.0) -> np.ndarray:
        """(N,) bool: the states are in the spec's set at time t."""
        return self.controller.inside(self.machine.root, t, np.atleast_2d(z))

    def admissible(self, z: Mapping[str, float] | np.ndarray, t: float = 0.0) -> Admissible:
        """The least-restrictive input set at one state (of the spec's root node)."""
        return self.controller.admissible(self.machine.root, t, self.state_vector(z))

    def state_vector(self, z: Mapping[str, float] | np.ndarray) -> np.ndarray:
        names = self.controller.state_names
        if isinstance(z, Mapping):
            return np.array([float(z[n]) for n in names])
        return np.asarray(z, dtype=float).reshape(len(names))


def control(machine: ModeMachine, controller: NodeController, t: float, z: np.ndarray,
            mode: Any = None) -> tuple[np.ndarray, Any]:
    """π(t, z, mode) -> (u, mode) (see Policy): one state (n,) or a batch (N, n)."""
    z = np.asarray(z, dtype=float)
    batch = z.reshape(-1, len(controller.state_names))
    if mode is None or np.ndim(mode) == 0 and not isinstance(mode, tuple):
        mode = (machine.start if mode is None else mode, np.nan)  # a bare index: starts now
    index, since = mode
    index = np.broadcast_to(np.asarray(index, dtype=np.int64), (len(batch),))
    since = np.broadcast_to(np.asarray(since, dtype=float), (len(batch),))
    decision = decide(machine, controller, float(t), batch, index, since)
    if z.ndim == 1:
        return decision.u[0], (int(decision.next_mode[0]), float(decision.next_since[0]))
    return decision.u, (decision.next_mode, decision.next_since)


def policy_spec(compiled: Any, spec: str | None = None) -> str:
    """The accepted spec a policy is for: `spec`, or the only accepted one (ValueError
    when there are several); a CompileError for a rejected or unknown spec."""
    from ..backends.execute import accepted_specs

    names = accepted_specs(compiled, [spec] if spec else None)
    if len(names) != 1:
        raise ValueError(f"pick one spec for a policy: {', '.join(names)}")
    return names[0]


def realize_policy(compiled: Any, spec: str | None = None, max_memory: int | None = None,
                   progress: Callable[[int, int, int], None] | None = None) -> Policy:
    """Compile-realize-wrap: the policy of one accepted spec of `compiled`; refused, before
    anything is allocated, when the pre-flight estimate needs more than `max_memory` bytes
    (None: what the devices have). `progress(solve, done, total)` hears from long solves."""
    from ..backends.execute import emit, preflight  # the one emit path

    name = policy_spec(compiled, spec)
    machine = build_machine(compiled.ir, name)
    preflight(compiled, [name], max_memory)
    start = time.perf_counter()
    module = load_module(emit(compiled, [name]), f"pyspect_{compiled.backend}_policy")
    ctx = module.CONTEXT(progress)
    results = module.rt.realize(ctx, lambda c: module.program(c, nodes=machine.nodes))
    realized = time.perf_counter()
    controller = module.rt.controller(ctx, {n: results[n] for n in machine.nodes},
                                      machine.windows)
    timings = {"realize_s": realized - start,
               "xla_compile_s": float(getattr(ctx, "xla_compile_s", 0.0))}
    return Policy(name, machine, controller, results[name], compiled.spec_file,
                  compiled.backend, timings)
