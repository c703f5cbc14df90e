"""JAX's persistent compilation cache for the CLI: a second run of a spec skips XLA.

The command line turns it on (the library never writes outside what it is
asked to). Location: $PYSPECT_CACHE_DIR, else $XDG_CACHE_HOME/pyspect-compiler,
else ~/.cache/pyspect-compiler; PYSPECT_CACHE_DIR=off disables it.
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir() -> Path | None:
    chosen = os.environ.get("PYSPECT_CACHE_DIR")
    if chosen == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "pyspect-compiler"


def enable_compilation_cache() -> None:
    """Cache every compiled hj program on disk (compile times here are all worth keeping)."""
    where = cache_dir()
    if where is None:
        return
    import jax

    jax.config.update("jax_compilation_cache_dir", str(where / "jax"))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
