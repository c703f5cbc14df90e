"""TVD Runge-Kutta steps (Shu and Osher, 1988) and the CFL-stable step count.

The step is fixed before tracing: the Lax-Friedrichs bounds do not depend on
V, so the stable step is known up front and every interval between two time
samples takes the same number of equal steps (static shapes, no step-size
reduction inside the loop).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import jax.numpy as jnp
from jax import lax

from ....options import SCHEMA

INTEGRATORS = SCHEMA["hj"]["integrator"].choices  # the option schema names them

Rhs = Callable[[object], object]


def tvd_rk(order: str) -> Callable[[object, Rhs, float], object]:
    """A step V -> V + dt dV/dtau of the given order, rhs(V) = dV/dtau."""
    if order not in INTEGRATORS:
        raise ValueError(f"unknown integrator {order!r}; expected one of {', '.join(INTEGRATORS)}")
    return _STEPS[order]


def _rk1(v, rhs: Rhs, dt: float):
    return v + dt * rhs(v)


def _rk2(v, rhs: Rhs, dt: float):
    v1 = v + dt * rhs(v)
    return 0.5 * v + 0.5 * (v1 + dt * rhs(v1))


def _rk3(v, rhs: Rhs, dt: float):
    v1 = v + dt * rhs(v)
    v2 = 0.75 * v + 0.25 * (v1 + dt * rhs(v1))
    return (1.0 / 3.0) * v + (2.0 / 3.0) * (v2 + dt * rhs(v2))


def cfl_substeps(interval: float, cfl_rate: float, cfl: float) -> tuple[int, float]:
    """(steps, dt) covering `interval` with dt <= cfl / cfl_rate."""
    if not 0.0 < cfl <= 1.0:
        raise ValueError(f"cfl must be in (0, 1], got {cfl}")
    if interval <= 0.0:
        raise ValueError(f"time samples must be increasing, got an interval of {interval}")
    if cfl_rate <= 0.0:
        return 1, interval  # nothing moves: one step is exact
    steps = max(1, math.ceil(interval * cfl_rate / cfl - 1e-9))
    return steps, interval / steps


class Buffers:
    """How V is held while substeps advance it: as it is, or in place in two buffers.

    In place (HJContext.steps_in_place says where), every step writes its result in place
    into the other of two buffers one row taller than the grid. XLA's CPU compiler splits a
    big loop fusion over its threads unless the fusion updates a buffer in place (a
    dynamic-update-slice root), and the split fused first-order step runs slower than one
    thread (361x361: 136 us a step split, 73 us in place). `width`: the buffers' rows are
    this long (rows.py; the extra cells start as copies of the last one) and substep steps
    them whole. A solve holds V this way, both buffers, from its first interval to its last,
    so that no interval pads, trims or copies it again (on 91x91 that was a fifth of the
    solve)."""

    def __init__(self, in_place: bool, shape: tuple[int, ...], width: int | None = None):
        self.in_place, self.shape = in_place, tuple(shape)
        self.width = shape[-1] if width is None else width

    def hold(self, v):
        """V as the steps hold it: V (on the wider rows), or the two buffers (V in the
        first)."""
        spare = [(0, 0)] * (v.ndim - 1) + [(0, self.width - self.shape[-1])]
        if not self.in_place:
            return v if self.width == self.shape[-1] else jnp.pad(v, spare, mode="edge")
        spare[0] = (0, spare[0][1] + 1)  # the spare row (on a 1-D grid, a spare cell)
        held = jnp.pad(v, spare, mode="edge")
        return held, held

    def value(self, held):
        """The grid's V from what the steps hold."""
        if not self.in_place:
            return held[..., :self.shape[-1]]
        return held[0][:self.shape[0]][..., :self.shape[-1]]

    def run(self, substep: Callable, steps, held):
        """substep(k, v) for k = 0 .. steps - 1 (an int, or traced with lifted params)."""
        if not self.in_place:
            return lax.fori_loop(0, steps, substep, held)
        rows, origin = self.shape[0], (0,) * held[0].ndim

        def into(buffer, k, source):
            return lax.dynamic_update_slice(buffer, substep(k, source[:rows]), origin)

        def two(i, buffers):  # a then b, no swap: a carried swap would copy both buffers
            a, b = buffers
            b = into(b, 2 * i, a)
            return into(a, 2 * i + 1, b), b

        a, b = lax.fori_loop(0, steps // 2, two, held)

        def odd():  # the last step's index as a traced int, as fori_loop passes the others
            return into(b, jnp.asarray(steps - 1, jnp.int32), a), a
        if isinstance(steps, int):
            return odd() if steps % 2 else (a, b)
        return lax.cond(steps % 2 == 1, odd, lambda: (a, b))


def repeat(substep: Callable, steps, v, in_place: bool, width: int | None = None):
    """substep(k, v) for k = 0 .. steps - 1, V held as Buffers(in_place, width) say."""
    buffers = Buffers(in_place, v.shape, width)
    return buffers.value(buffers.run(substep, steps, buffers.hold(v)))


_STEPS = {"rk1": _rk1, "rk2": _rk2, "rk3": _rk3}  # one per INTEGRATORS choice (a test checks)
