"""The host-side result of a realized set: values on the grid, queries, saving.

`HJResult` implements the backends' result protocol (`backends/result.py`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import product
from typing import Any, ClassVar

import numpy as np

from ....outputs import save_npz
from ...policy import HasPolicy
from ...result import GridPlane, GridView, Report
from .grid import Grid

BOUNDARY_WARNING = "warning: the set touches the grid boundary; values there are extrapolated"
OPEN_WARNING = ("warning: the set reaches the edge of the open window of {}: it depends on"
                " values extrapolated beyond the window (widen the window to check)")


@dataclass(frozen=True)
class HJResult(HasPolicy):
    """A set's implicit function V (inside is V <= 0) at t = 0, and its tube if time-varying."""

    grid: Grid
    times: np.ndarray
    values: np.ndarray
    tube: np.ndarray | None
    draws_over_time: ClassVar[bool] = True  # each tube sample is a grid slice away

    def at(self, t: float = 0.0) -> np.ndarray:
        """V over the grid at time t (linear in time between samples)."""
        if self.tube is None:
            return self.values
        horizon = float(self.times[-1])
        if not -1e-9 <= t <= horizon + 1e-9:
            raise ValueError(f"time {t} is outside the horizon [0, {horizon}]")
        position = np.clip(t / horizon * (len(self.times) - 1), 0, len(self.times) - 1)
        k = min(int(np.floor(position)), len(self.times) - 2)
        w = position - k
        return ((1 - w) * self.tube[k] + w * self.tube[k + 1]).astype(self.values.dtype)

    def value_at(self, state: Mapping[str, float] | Sequence[float], t: float = 0.0) -> float:
        """V at one state by multilinear interpolation; +inf outside the state box."""
        point = self._point(state)
        corners = []
        for i, z in enumerate(point):
            located = self._locate(i, z)
            if located is None:
                return float("inf")
            corners.append(located)
        grid_values = self.at(t)
        total = 0.0
        for choice in product((0, 1), repeat=len(corners)):
            weight, index = 1.0, []
            for (i0, i1, frac), c in zip(corners, choice, strict=True):
                weight *= frac if c else 1.0 - frac
                index.append(i1 if c else i0)
            if weight:
                total += weight * float(grid_values[tuple(index)])
        return total

    def contains(self, state: Mapping[str, float] | Sequence[float], t: float = 0.0) -> bool:
        return self.value_at(state, t) <= 0.0

    def inside(self, points: np.ndarray, t: float = 0.0) -> np.ndarray:
        return np.array([self.contains(p, t) for p in np.asarray(points, dtype=float)],
                        dtype=bool)

    def fraction(self, t: float = 0.0, *, grid_shape: Sequence[int] | None = None) -> float:
        """Share of grid points inside the set at time t (counted on this result's grid)."""
        if grid_shape is not None and tuple(grid_shape) != tuple(self.grid.shape):
            raise ValueError(f"an hj set counts its own grid {tuple(self.grid.shape)}, "
                             f"not {tuple(grid_shape)}")
        return float(np.mean(self.at(t) <= 0.0))

    def touches_boundary(self, t: float = 0.0) -> bool:
        """True when the set reaches a face of the grid (values there are extrapolated)."""
        return bool(np.any(self.at(t)[self.grid.boundary_mask()] <= 0.0))

    def open_edges(self, t: float = 0.0) -> tuple[str, ...]:
        """The open axes (windows of unbounded axes) at whose edges the set lies: there the
        result depends on the values extrapolated beyond the window."""
        inside = np.asarray(self.at(t)) <= 0.0
        names = []
        for axis, name in enumerate(self.grid.names):
            if self.grid.is_open(axis):
                ends = np.take(inside, [0, -1], axis=axis)
                names += [name] if ends.any() else []
        return tuple(names)

    def report(self) -> Report:
        fraction, boundary = self.fraction(), bool(self.touches_boundary())
        fields: dict[str, Any] = {"fraction": fraction, "touches_boundary": boundary}
        warnings = (BOUNDARY_WARNING,) if boundary else ()
        edges = self.open_edges()
        if edges:
            fields["open_edges"] = list(edges)
            warnings += (OPEN_WARNING.format(", ".join(edges)),)
        return Report(fields, (), warnings, f"{fraction:.4f} of grid")

    def grid_view(self, t: float = 0.0) -> GridView:
        return GridView(tuple(np.asarray(a) for a in self.grid.axes), np.asarray(self.at(t)))

    def plane(self, t: float, dims: tuple[int, int], fixed: Mapping[int, float]) -> GridPlane:
        """V over the two states `dims` at time t; every other state at its grid index
        nearest to `fixed[i]`."""
        values = np.asarray(self.at(t))
        axes = self.grid.axes
        index: list[Any] = [slice(None) if i in dims
                            else int(np.argmin(np.abs(np.asarray(axes[i]) - fixed[i])))
                            for i in range(values.ndim)]
        plane = values[tuple(index)]
        if dims[0] > dims[1]:
            plane = plane.T
        return GridPlane(np.asarray(axes[dims[0]]), np.asarray(axes[dims[1]]), plane)

    def time_samples(self) -> np.ndarray:
        return np.asarray(self.times, dtype=float)

    def save(self, path) -> None:
        arrays = {f"axis_{name}": axis for name, axis in zip(self.grid.names, self.grid.axes,
                                                             strict=True)}
        arrays["value"] = self.values
        arrays["times"] = self.times
        if self.tube is not None:
            arrays["tube"] = self.tube
        save_npz(path, arrays)

    def _point(self, state) -> list[float]:
        names = self.grid.names
        if isinstance(state, Mapping):
            unknown = sorted(set(state) - set(names))
            missing = [n for n in names if n not in state]
            if unknown or missing:
                raise ValueError(f"state needs exactly {', '.join(names)}; "
                                 f"missing {missing}, unknown {unknown}")
            return [float(state[n]) for n in names]
        point = [float(z) for z in state]
        if len(point) != len(names):
            raise ValueError(f"state needs {len(names)} values ({', '.join(names)}), "
                             f"got {len(point)}")
        return point

    def _locate(self, axis: int, z: float):
        """(i0, i1, fraction) of z between grid indices, or None outside a non-periodic box."""
        g = self.grid
        n, h = g.shape[axis], g.spacing[axis]
        position = (z - g.lo[axis]) / h
        if g.periodic[axis]:
            position = position % n
            i0 = int(np.floor(position)) % n
            return i0, (i0 + 1) % n, position - np.floor(position)
        if position < -1e-6 or position > n - 1 + 1e-6:
            return None
        i0 = min(max(int(np.floor(position)), 0), n - 2)
        return i0, i0 + 1, min(max(position - i0, 0.0), 1.0)
