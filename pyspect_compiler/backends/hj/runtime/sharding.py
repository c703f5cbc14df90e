"""Grid arrays laid out over several devices with jax.sharding (README, "More than one device").

Every grid array of a program (a set's values, a tube, the constraint and
target functions, the stencils computed from them) is split along one grid
axis over a 1-D mesh of devices: the program pins each set value it makes
(HJContext.cast) and the solver's state after every step, and XLA's SPMD
partitioner spreads the rest and inserts the halo exchanges the stencils
need (a periodic axis wraps around the ring of devices). Nothing else
changes: the same generated program runs on one device or many. On one
device nothing is pinned, so the single-device program is the one it was.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec

from .distributed import global_devices

MESH_AXIS = "grid"


def select_devices(devices: int | str) -> list:
    """The devices to use: the first `devices` JAX sees, or all of them.

    Under jax.distributed a program spans every process's devices: each
    process runs the same program on its own part of the grid.
    """
    available = global_devices()
    several_processes = jax.process_count() > 1
    if devices == "all" or (several_processes and devices == 1):
        return available
    count = int(devices)
    if several_processes and count != len(available):
        raise ValueError(f"devices = {count}, but a run of {jax.process_count()} processes "
                         f"spans all their {len(available)} devices; use devices = all")
    if count > len(available):
        raise ValueError(f"devices = {count}, but JAX sees {len(available)} "
                         f"({available[0].platform})")
    return available[:count]


class Layout:
    """A 1-D mesh over the chosen devices and the grid axis split along it."""

    def __init__(self, names: tuple[str, ...], shape: tuple[int, ...], devices: int | str,
                 axis_name: str) -> None:
        if axis_name not in names:
            raise ValueError(f"cannot shard along {axis_name!r}; states are {', '.join(names)}")
        self.devices = select_devices(devices)
        self.axis_name, self.axis = axis_name, names.index(axis_name)
        self.ndim, self.shape = len(shape), tuple(shape)
        self.mesh = Mesh(np.array(self.devices), (MESH_AXIS,))
        split = [MESH_AXIS if i == self.axis else None for i in range(self.ndim)]
        self.static = NamedSharding(self.mesh, PartitionSpec(*split))
        self.tube = NamedSharding(self.mesh, PartitionSpec(None, *split))
        self.replicated = NamedSharding(self.mesh, PartitionSpec())

    @property
    def count(self) -> int:
        return len(self.devices)

    def place(self, value):
        """Pin a grid array (or a tube over time) to the layout; one device: unchanged."""
        if self.count == 1 or np.ndim(value) not in (self.ndim, self.ndim + 1):
            return value
        sharding = self.static if np.ndim(value) == self.ndim else self.tube
        return jax.lax.with_sharding_constraint(value, sharding)

    def even(self, value):
        """A program output padded along the split axis to a multiple of the device count.

        An output split unevenly would be gathered whole onto every device (a
        jax.Array's parts are equal); padded, each device keeps its own part,
        as it already did inside the program. `trim` cuts the padding off.
        """
        n = self.shape[self.axis]
        extra = -n % self.count
        if extra == 0:
            return self.place(value)
        config = [(0, 0, 0)] * np.ndim(value)
        config[np.ndim(value) - self.ndim + self.axis] = (0, extra, 0)
        return self.place(jax.lax.pad(value, jnp.zeros((), value.dtype), config))

    def trim(self, array: np.ndarray) -> np.ndarray:
        """A host array without the padding `even` added."""
        n = self.shape[self.axis]
        ax = array.ndim - self.ndim + self.axis
        return array if array.shape[ax] == n else np.take(array, np.arange(n), axis=ax)

    def replicate(self, array: np.ndarray):
        """A small host array (grid coordinates, times) as the program's input, on every
        device of the mesh (across processes, each holds its own copy)."""
        array = np.asarray(array)
        return jax.make_array_from_callback(array.shape, self.replicated,
                                            lambda index: array[index])

    def describe(self) -> str:
        return (f"split along {self.axis_name} over {self.count} "
                f"{self.devices[0].platform} devices")
