"""Realizing a generated program and the per-value results it returns."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from .context import HZContext, Tube, Value
from .milp import contains as hz_contains
from .reduce import reduce_exact, reduce_under
from .zonotope import HybridZonotope


class HZResult:
    """One realized value: the set at k = 0, and the tube when the value varies in time."""

    def __init__(self, ctx: HZContext, value: Value) -> None:
        self.ctx = ctx
        self.value = value          # as built: what a policy steers with (runtime/policy.py)
        self._raw = value.sets if isinstance(value, Tube) else [value]
        self._reduced: dict[int, HybridZonotope] = {}
        self.is_tube = isinstance(value, Tube)

    def _step(self, k: int) -> HybridZonotope:
        k = min(k, len(self._raw) - 1) if self.is_tube else 0
        if k not in self._reduced:
            self._reduced[k] = _reduced(self.ctx, self._raw[k])
        return self._reduced[k]

    @property
    def set(self) -> HybridZonotope:
        return self._step(0)

    @property
    def tube(self) -> list[HybridZonotope] | None:
        if not self.is_tube:
            return None
        return [self._step(k) for k in range(len(self._raw))]

    def at(self, when: int | float) -> HybridZonotope:
        """The set at step k (an int) or at time t (a float, t = k * dt)."""
        if isinstance(when, float):
            when = int(round(when / self.ctx.system.dt))
        if not 0 <= when <= self.ctx.steps:
            raise ValueError(f"step {when} is outside 0..{self.ctx.steps}")
        return self._step(when)

    def contains(self, state: Mapping[str, float] | Sequence[float], t: float = 0) -> bool:
        return hz_contains(self.at(float(t)), _state_vector(self.ctx, state))

    def sizes(self) -> tuple[int, int, int]:
        return self.set.sizes()

    def fraction(self, grid_shape: Sequence[int]) -> float:
        """Share of a grid over the state box inside the set (one LP/MILP per point)."""
        lo, hi = self.ctx.state_box.box
        axes = [np.linspace(a, b, int(m)) for a, b, m in zip(lo, hi, grid_shape, strict=True)]
        points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(lo))
        inside = sum(hz_contains(self.set, p) for p in points)
        return inside / len(points)

    def save(self, path: str) -> None:
        np.savez(path, **self.set.dense())


def _reduced(ctx: HZContext, Z: HybridZonotope) -> HybridZonotope:
    if ctx.reduction == "none":
        return Z
    Z = reduce_exact(Z)
    if ctx.reduction == "under":
        Z = reduce_under(Z, ctx.max_generators)
    return Z


def _state_vector(ctx: HZContext, state) -> np.ndarray:
    if isinstance(state, Mapping):
        vec = np.zeros(ctx.n)
        missing = set(ctx.state_names) - set(state)
        if missing:
            raise ValueError(f"state is missing {', '.join(sorted(missing))}")
        for name, v in state.items():
            vec[ctx.state_index(name)] = float(v)
        return vec
    return np.asarray(state, dtype=float).reshape(ctx.n)


def realize(ctx: HZContext, program_fn: Callable[[HZContext], Mapping[str, Value]]
            ) -> dict[str, HZResult]:
    """Run a generated program and wrap each named value."""
    values = program_fn(ctx)
    return {name: HZResult(ctx, value) for name, value in values.items()}
