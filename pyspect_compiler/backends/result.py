"""What every backend's realized set offers its users: the result protocol.

`run`, `compare` and `plot.py` talk to a realized spec (or prop) through
`SetResult` only: they never ask which backend made it and never import a
runtime. Each backend implements it in `backends/<name>/runtime/result.py`.

What a protocol member may return is one of the small, backend-neutral
records below (plain numpy, no JAX, no scipy):
- `Report`: what `run` prints and puts in its JSON about the set's size;
- `GridView`: the set on the backend's own grid, where it has one (hj), so
  that two backends compare on that grid's points;
- `GridPlane` / `Polygons`: a 2-D slice to draw, as values on a grid (drawn as
  a filled level set) or as exact polygons (drawn filled).

To extend the protocol (e.g. `policy()`), add the member here, implement it
in every runtime's result, and `tests/backends/test_result_protocol.py`
checks that each result has it with a compatible signature.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

State = Mapping[str, float] | Sequence[float]  # by state name, or in declaration order


@dataclass(frozen=True)
class Report:
    """What `run` reports about a set's size, in the backend's own terms.

    fields: merged into `run --json`'s object (hj: fraction, touches_boundary;
      hz: n_gc, n_gb, n_c);
    lines: printed after the timings, e.g. "size: 242 continuous generators, ...";
    warnings: printed last, e.g. that the set touches the grid boundary;
    brief: a few words for `compare`'s table, e.g. "0.4097 of grid".
    """

    fields: Mapping[str, Any]
    lines: tuple[str, ...]
    warnings: tuple[str, ...]
    brief: str


@dataclass(frozen=True)
class GridView:
    """A set on a grid at one time: one 1-D axis per state (declaration order) and the
    implicit function over them, inside where `values <= 0`."""

    axes: tuple[np.ndarray, ...]
    values: np.ndarray

    def points(self) -> np.ndarray:
        """Every grid point, one row each, in the order of `values.ravel()`."""
        mesh = np.meshgrid(*[np.asarray(a) for a in self.axes], indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=1).astype(float)

    def inside(self) -> np.ndarray:
        return (np.asarray(self.values) <= 0).ravel()


@dataclass(frozen=True)
class GridPlane:
    """A 2-D slice as values on a grid: `values[i, j]` at (axis0[i], axis1[j]), inside <= 0."""

    axis0: np.ndarray
    axis1: np.ndarray
    values: np.ndarray


@dataclass(frozen=True)
class Polygons:
    """A 2-D slice as exact convex polygons (k x 2 arrays, counter-clockwise)."""

    polygons: tuple[np.ndarray, ...]


Plane = GridPlane | Polygons


@runtime_checkable
class SetResult(Protocol):
    """A realized set: the tube Sat_t of a spec (or a prop) over the horizon."""

    # whether `run --plot` also draws the set over (state, state, t) for systems with more
    # than two states: cheap from grid tube samples, one polygon computation per step else
    draws_over_time: bool

    def contains(self, state: State, t: float = 0.0) -> bool:
        """Whether one state lies in the set at time t."""

    def inside(self, points: np.ndarray, t: float = 0.0) -> np.ndarray:
        """Membership of many states (one row each) at time t, as booleans."""

    def fraction(self, *, grid_shape: Sequence[int] | None = None) -> float:
        """Share of the points of a grid over the state box inside the set at t = 0.

        A backend on a grid counts its own points (`grid_shape` must then be its
        shape, or None); one without a grid needs `grid_shape`."""

    def report(self) -> Report:
        """The set's size and warnings, as `run` prints them."""

    def save(self, path: str) -> None:
        """Write the set to an `.npz` file in the backend's documented format."""

    def grid_view(self, t: float = 0.0) -> GridView | None:
        """The set on the backend's own grid at time t, or None without one."""

    def plane(self, t: float, dims: tuple[int, int], fixed: Mapping[int, float]) -> Plane:
        """The set at time t in the states `dims`, the others fixed at `fixed[i]`."""

    def time_samples(self) -> np.ndarray:
        """The times at which the result holds a set of its own (tube samples, steps)."""

    def policy(self) -> Any:
        """The spec's feedback policy (t, z, mode) -> (u, mode), for results of
        compiled.run() (backends/policy.py's HasPolicy)."""
