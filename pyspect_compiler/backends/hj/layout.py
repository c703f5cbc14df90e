"""Which grid axis is split over the devices, in plain Python (no JAX).

The code generator writes the choice into the program (and `emit` shows it);
the runtime lays the grid arrays out along it (runtime/sharding.py). A
periodic axis can be split too (XLA wraps its halo around the ring of
devices), but a non-periodic one is preferred: its ends need no exchange.
"""

from __future__ import annotations

from collections.abc import Sequence


def shard_axis(names: Sequence[str], shape: Sequence[int], periodic: Sequence[bool],
               shard: Sequence[str] | None) -> str:
    """The state to split along: the one named, else the largest non-periodic axis
    (the first of equals), else the largest axis."""
    if shard:
        return shard[0]
    candidates = [i for i, wrap in enumerate(periodic) if not wrap] or list(range(len(shape)))
    return names[max(candidates, key=lambda i: (shape[i], -i))]


def describe(names: Sequence[str], shape: Sequence[int], devices: int | str, axis: str) -> str:
    """One line for the generated program: how its grid is laid out."""
    points = shape[list(names).index(axis)]
    if devices == 1:
        return "the grid lives on one device (devices = 1)"
    if devices == "all":
        return (f"the grid is split along {axis} ({points} points) over every device JAX sees"
                " (all processes' under jax.distributed)")
    per = -(-points // int(devices))
    return f"the grid is split along {axis} ({points} points) over {devices} devices, " \
           f"{per} points each at most"
