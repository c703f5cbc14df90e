"""Numerical dynamics models handed from the compiler to the backend runtimes.

These are the contract between `dynamics/` (which builds them from a resolved
`System`) and the runtimes in `backends/` (which only consume them). They hold
no AST: a runtime never needs the spec text.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

# A state-dependent quantity evaluated on a grid: takes one array per state
# (all broadcastable to the grid shape) and returns an array broadcastable to it.
GridFn = Callable[[Sequence], object]


@dataclass(frozen=True)
class HJSystem:
    """Continuous-time dynamics  dz/dt = f(z, u, d)  for the HJ runtime.

    When `affine` is true the dynamics are control- and disturbance-affine,
        f(z, u, d) = drift(z) + input_gain(z) u + dist_gain(z) d,
    and the Hamiltonian has a closed form over the input and disturbance boxes.
    Otherwise each input and disturbance enters monotonically and `flow` is
    evaluated at the vertices of the boxes.
    """

    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    dist_names: tuple[str, ...]
    state_lo: np.ndarray
    state_hi: np.ndarray
    periodic: tuple[bool, ...]
    u_lo: np.ndarray
    u_hi: np.ndarray
    d_lo: np.ndarray
    d_hi: np.ndarray
    affine: bool
    # drift(zs) -> [n arrays]; input_gain(zs) -> [n][m]; dist_gain(zs) -> [n][k]
    drift: Callable[[Sequence], list] | None = None
    input_gain: Callable[[Sequence], list] | None = None
    dist_gain: Callable[[Sequence], list] | None = None
    # flow(zs, us, ds) -> [n arrays]; us/ds are sequences of scalars or arrays
    flow: Callable[[Sequence, Sequence, Sequence], list] | None = None
    open_axes: tuple[bool, ...] = ()  # per state: a window of an unbounded axis; () for none

    @property
    def n(self) -> int:
        return len(self.state_names)


@dataclass(frozen=True)
class LinearSystem:
    """Discrete-time linear dynamics  z_{k+1} = A z_k + B u_k + c  for the HZ runtime.

    `dt` is the step length in seconds (1.0 for a system written with `x+`).
    """

    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    c: np.ndarray
    state_lo: np.ndarray
    state_hi: np.ndarray
    u_lo: np.ndarray
    u_hi: np.ndarray
    dt: float

    @property
    def n(self) -> int:
        return len(self.state_names)


def on_grid(zs: Sequence, entries: list) -> list:
    """Broadcast every entry (possibly nested one level) to the common shape of the states.

    Generated dynamics return constants such as a gain of 1 next to grid
    arrays; the runtime indexes grid shapes, so constants are broadcast here.
    """
    import jax.numpy as jnp

    shape = jnp.broadcast_shapes(*(jnp.shape(z) for z in zs)) if zs else ()

    def fill(e):
        return [fill(x) for x in e] if isinstance(e, list) else jnp.broadcast_to(e, shape)

    return [fill(e) for e in entries]
