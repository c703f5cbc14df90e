"""The grid over the state box, and ghost cells for the spatial schemes.

Non-periodic axes include both box ends (hi - lo spans n - 1 cells); periodic
axes leave out the upper end, which is the lower end again. An open axis (a
window of an unbounded axis, `state x in [a, b] open;`) has no wall: its ghost
cells extrapolate away from zero, as hj_reachability's default boundary does.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import jax.numpy as jnp
import numpy as np
from jax import lax


@dataclass(frozen=True)
class Grid:
    names: tuple[str, ...]
    lo: tuple[float, ...]
    hi: tuple[float, ...]
    shape: tuple[int, ...]
    periodic: tuple[bool, ...]
    axes: tuple[np.ndarray, ...]
    spacing: tuple[float, ...]
    open: tuple[bool, ...] = ()  # per axis; () for none

    @classmethod
    def over_box(cls, names: Sequence[str], lo: Sequence[float], hi: Sequence[float],
                 shape: Sequence[int], periodic: Sequence[bool], dtype: str,
                 open_axes: Sequence[bool] = ()) -> Grid:
        if not len(names) == len(lo) == len(hi) == len(shape) == len(periodic):
            raise ValueError(f"grid has {len(shape)} axes for {len(names)} states")
        axes, spacing = [], []
        for a, b, n, wrap in zip(lo, hi, shape, periodic, strict=True):
            if n < 3 or not b > a:
                raise ValueError(f"grid axis needs >= 3 points and lo < hi, got {n} on [{a}, {b}]")
            step = (b - a) / (n if wrap else n - 1)
            axes.append((a + step * np.arange(n)).astype(dtype))
            spacing.append(float(step))
        return cls(tuple(names), tuple(map(float, lo)), tuple(map(float, hi)),
                   tuple(map(int, shape)), tuple(map(bool, periodic)), tuple(axes), tuple(spacing),
                   tuple(map(bool, open_axes)) if any(open_axes) else ())

    def is_open(self, axis: int) -> bool:
        return bool(self.open) and self.open[axis]

    def walled(self, axis: int) -> bool:
        """Whether the box's face along `axis` is a wall (not periodic, not open)."""
        return not self.periodic[axis] and not self.is_open(axis)

    def ghost(self, edge, inner, k, axis: int):
        """The value k cells past an end, from the end point and its inner neighbour: linear,
        floored by the wall (k times the largest cell); on an open axis away from zero."""
        if self.is_open(axis):
            return edge + jnp.sign(edge) * jnp.abs(edge - inner) * k
        return jnp.maximum(edge + k * (edge - inner), k * max(self.spacing))

    @property
    def ndim(self) -> int:
        return len(self.shape)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def mesh(self, axes: Sequence | None = None) -> list:
        """One coordinate array per state, shaped to broadcast against the grid."""
        axes = self.axes if axes is None else axes
        return [jnp.reshape(a, self._line_shape(i)) if not isinstance(a, np.ndarray)
                else np.reshape(a, self._line_shape(i)) for i, a in enumerate(axes)]

    def _line_shape(self, axis: int) -> tuple[int, ...]:
        return tuple(n if i == axis else 1 for i, n in enumerate(self.shape))

    def boundary_mask(self) -> np.ndarray:
        """True on grid points that lie on a face of the box (periodic axes have none)."""
        mask = np.zeros(self.shape, dtype=bool)
        for i, wrap in enumerate(self.periodic):
            if not wrap:
                index = [slice(None)] * self.ndim
                for end in (0, -1):
                    index[i] = end
                    mask[tuple(index)] = True
        return mask

    def wall_slope(self, axis: int) -> float:
        """Slope of the box wall along `axis`: one largest cell of value per cell."""
        return max(self.spacing) / self.spacing[axis]

    def pad(self, values, axis: int, width: int):
        """`values` with `width` ghost cells on both sides of grid axis `axis`.

        Periodic axes wrap. Other axes extrapolate linearly, floored by the
        box wall (k cells out: k times the largest cell, see solver.within_box):
        the box is a constraint of every solve, so a state outside it is never
        inside a set, and a trajectory forced across the face gains value there.
        Open axes extrapolate away from zero (`ghost`).
        """
        n = self.shape[axis]
        ax = values.ndim - self.ndim + axis
        if self.periodic[axis]:
            head = lax.slice_in_dim(values, n - width, n, axis=ax)
            tail = lax.slice_in_dim(values, 0, width, axis=ax)
            return jnp.concatenate([head, values, tail], axis=ax)
        # Written as lax.pad and a select on the index, not a concatenation: on a grid
        # split over devices along this axis XLA then exchanges only the halo cells
        # (a concatenation along a split axis gathers the whole array on every device).
        first = lax.slice_in_dim(values, 0, 1, axis=ax)
        second = lax.slice_in_dim(values, 1, 2, axis=ax)
        last = lax.slice_in_dim(values, n - 1, n, axis=ax)
        before = lax.slice_in_dim(values, n - 2, n - 1, axis=ax)
        index = _line(n + 2 * width, ax, values.ndim, values.dtype)
        before_first = width - index  # cells before the first point (> 0 in the head)
        after_last = index - (n + width - 1)  # cells after the last point (> 0 in the tail)
        head = self.ghost(first, second, before_first, axis)
        tail = self.ghost(last, before, after_last, axis)
        config = [(0, 0, 0)] * values.ndim
        config[ax] = (width, width, 0)
        padded = lax.pad(values, jnp.zeros((), values.dtype), config)
        return jnp.where(before_first > 0, head, jnp.where(after_last > 0, tail, padded))

    def slopes(self, values, axis: int, width: int, slabs: bool = True):
        """(pad(values, axis, width)[j + 1] - pad(...)[j]) / spacing along `axis`, all j.

        The same numbers as differencing the padded line, but built from the slopes
        between grid points and the ghost slopes beside the ends, without a padded
        copy of V: XLA writes the slopes in one pass over V (the WENO5 stages spent
        a tenth of their time on padded copies). `slabs`: the ghost slopes are computed
        on the `width` slopes at either end and written over the padding in place
        (91x91 WENO5: 93 us a step, against 113 computing all four ghosts at every slope
        and selecting); False along an axis split over devices, where a select on the
        index needs no more than the halo and an update in place might gather the axis.
        On the wider rows of rows.py the slopes run on over the extra cells, and the
        ghost slopes are still those of the grid's end, written over the first of them.
        """
        n, inverse = self.shape[axis], 1.0 / self.spacing[axis]
        ax = values.ndim - self.ndim + axis
        length = values.shape[ax]  # n, or more on the wider rows of rows.py (extra cells last)

        def rows(start: int, stop: int):
            return lax.slice_in_dim(values, start, stop, axis=ax)

        if self.periodic[axis]:  # the wrap follows the grid's last point, the extra cells it
            line = self.pad(rows(0, n), axis, width)
            if length > n:
                line = jnp.concatenate([line, rows(n, length)], axis=ax)
            return jnp.diff(line, axis=ax) * inverse

        first, second, last, before = rows(0, 1), rows(1, 2), rows(n - 1, n), rows(n - 2, n - 1)
        # slope j joins padded points j and j + 1; on slabs, j counts from either end
        index = _line(width if slabs else length - 1 + 2 * width, ax, values.ndim, values.dtype)
        head = width - index                  # cells before the first point, slope's left end
        tail = index + 1 - (0 if slabs else n + width - 1)  # after the last point, right end
        head_slope = (jnp.where(head > 1, self.ghost(first, second, head - 1, axis), first)
                      - self.ghost(first, second, head, axis)) * inverse
        tail_slope = (self.ghost(last, before, tail, axis)
                      - jnp.where(tail > 1, self.ghost(last, before, tail - 1, axis), last)) \
            * inverse
        config = [(0, 0, 0)] * values.ndim
        config[ax] = (width, width, 0)
        inner = lax.pad((rows(1, length) - rows(0, length - 1)) * inverse,
                        jnp.zeros((), values.dtype), config)
        if not slabs:
            return jnp.where(head > 0, head_slope, jnp.where(tail > 0, tail_slope, inner))
        start = [0] * values.ndim
        inner = lax.dynamic_update_slice(inner, head_slope, start)
        start[ax] = n - 1 + width
        return lax.dynamic_update_slice(inner, tail_slope, start)

    def shifted(self, values, axis: int, offset: int):
        """`values` read `offset` points along grid axis `axis`, ghost cells past the ends.

        out[..., i, ...] = values[..., i + offset, ...] inside the grid; past an
        end, the ghost cells of `pad` (the same values). Built from pad, slice
        and select only, never a concatenation, so XLA fuses the read into the
        kernel that uses it: a first-order step is one pass over the grid
        instead of a padded copy of V per axis plus the update. The ends are the grid's,
        not the array's: on the wider rows of rows.py the extra cells lie past the end,
        and the ghost select keeps the last grid point from reading them.
        """
        if offset == 0:
            return values
        n = self.shape[axis]
        if abs(offset) >= n:
            raise ValueError(f"shift {offset} spans the whole axis of {n} points")
        ax = values.ndim - self.ndim + axis
        index = lax.broadcasted_iota(np.int32, values.shape, ax) + offset
        moved = _moved(values, ax, offset)
        if self.periodic[axis]:
            wrapped = _moved(values, ax, offset - n if offset > 0 else offset + n)
            return jnp.where((index >= n) | (index < 0), wrapped, moved)
        if abs(offset) == 1:
            # One cell past an end the ghost reads only the end point (the element itself)
            # and its inner neighbour (the opposite shift): elementwise, where the end rows
            # broadcast over the grid kept XLA from vectorizing the fused step (~2x slower).
            inner = _moved(values, ax, -offset)
            past = index > n - 1 if offset > 0 else index < 0
            return jnp.where(past, self.ghost(values, inner, jnp.ones((), values.dtype), axis),
                             moved)
        if offset > 0:
            last = lax.slice_in_dim(values, n - 1, n, axis=ax)
            before = lax.slice_in_dim(values, n - 2, n - 1, axis=ax)
            k = (index - (n - 1)).astype(values.dtype)      # cells past the last point
            return jnp.where(index > n - 1, self.ghost(last, before, k, axis), moved)
        first = lax.slice_in_dim(values, 0, 1, axis=ax)
        second = lax.slice_in_dim(values, 1, 2, axis=ax)
        k = (-index).astype(values.dtype)                   # cells before the first point
        return jnp.where(index < 0, self.ghost(first, second, k, axis), moved)


def _moved(values, axis: int, offset: int):
    """values[i + offset] along `axis` where that index exists, 0 elsewhere."""
    config = [(0, 0, 0)] * values.ndim
    config[axis] = (-offset, offset, 0)
    return lax.pad(values, jnp.zeros((), values.dtype), config)


def _line(length: int, axis: int, ndim: int, dtype) -> np.ndarray:
    """0, 1, ..., length - 1 along `axis`, shaped to broadcast against a grid array."""
    shape = [1] * ndim
    shape[axis] = length
    return np.arange(length, dtype=dtype).reshape(shape)
