"""Count JAX compilations, so a benchmark can prove its timed calls compiled nothing.

JAX records every XLA backend compilation (and every jaxpr trace) as a
monitoring event; a listener counts them. A timed call that retraces or
recompiles (hj_reachability's `solve` does when given a new dynamics object or
a new postprocessor function) would show up here.
"""

from __future__ import annotations

from contextlib import contextmanager

import jax.monitoring

COMPILE_EVENT = "/jax/core/compile/backend_compile_duration"
TRACE_EVENT = "/jax/core/compile/jaxpr_trace_duration"


class CompileCounter:
    """Running totals of XLA compilations and jaxpr traces in this process."""

    def __init__(self) -> None:
        self.compiles = 0
        self.traces = 0
        jax.monitoring.register_event_duration_secs_listener(self._record)

    def _record(self, event: str, _duration: float, **_kwargs) -> None:
        if event == COMPILE_EVENT:
            self.compiles += 1
        elif event == TRACE_EVENT:
            self.traces += 1

    def total(self) -> int:
        return self.compiles + self.traces

    @contextmanager
    def forbidden(self, what: str):
        """Raise if anything inside the block traced or compiled."""
        before = (self.compiles, self.traces)
        yield
        compiled, traced = self.compiles - before[0], self.traces - before[1]
        if compiled or traced:
            raise RuntimeError(f"{what}: a timed call compiled {compiled} and traced {traced} "
                               "times; the benchmark would time the compiler, not the solver")


COUNTER = CompileCounter()
