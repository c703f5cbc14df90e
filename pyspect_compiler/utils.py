"""Small utilities every layer may use (nothing here imports the package).

`gc_paused`: pausing Python's cyclic garbage collector while the compiler
builds big structures.

Parsing and the passes allocate hundreds of thousands of small objects that
all stay alive (AST nodes, spans, instructions). Each allocation burst
triggers collections that re-scan everything alive, which made compile time
grow faster than the spec; nothing here creates garbage cycles worth
collecting mid-way. The collector's previous state is restored on exit.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def gc_paused() -> Iterator[None]:
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
