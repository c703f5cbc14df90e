"""How many XLA programs JAX has compiled (or loaded from its disk cache) in this process.

JAX records the event below around every backend compilation, a persistent
cache hit included, so the count is what a warm call must not add to. The
listener is registered on first use; a process that never imports JAX (hz
only) counts nothing and pays nothing.
"""

from __future__ import annotations

import sys

COMPILE_EVENT = "/jax/core/compile/backend_compile_duration"
_count = [0]
_registered = [False]


def _listen(event: str, duration: float, **_kwargs: object) -> None:
    if event == COMPILE_EVENT:
        _count[0] += 1


def xla_compilations() -> int:
    """The running count; registers the listener once JAX is imported."""
    if not _registered[0] and "jax" in sys.modules:
        import jax.monitoring

        jax.monitoring.register_event_duration_secs_listener(_listen)
        _registered[0] = True
    return _count[0]


def start_counting() -> int:
    """Import JAX's monitoring (so the next compilation is heard) and return the count."""
    import jax.monitoring  # noqa: F401 - registers through xla_compilations

    return xla_compilations()
