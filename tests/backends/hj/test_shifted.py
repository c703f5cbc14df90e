"""Grid.shifted (the fused first-order read) against slices of Grid.pad's ghost cells
(equal up to float32 rounding: XLA may contract the ghost ramp into an FMA)."""

from __future__ import annotations

import jax
import numpy as np
import pytest

from pyspect_compiler.backends.hj.runtime.grid import Grid


@pytest.mark.parametrize("periodic", [(False, False), (True, False), (False, True)])
@pytest.mark.parametrize("batched", [False, True])
def test_shifted_reads_the_padded_line(periodic, batched):
    grid = Grid.over_box(("a", "b"), (-2.0, 0.0), (3.0, 1.0), (7, 5), periodic, "float32")
    rng = np.random.default_rng(1)
    values = rng.normal(size=((3,) if batched else ()) + grid.shape).astype(np.float32)
    width = 3
    for axis in range(2):
        ax = values.ndim - 2 + axis
        padded = np.asarray(grid.pad(values, axis, width))
        n = grid.shape[axis]
        for k in range(-width, width + 1):
            expected = np.take(padded, np.arange(width + k, width + k + n), axis=ax)
            got = np.asarray(jax.jit(lambda v, a=axis, k=k: grid.shifted(v, a, k))(values))
            np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-6, err_msg=f"{axis} {k}")


def test_shift_past_the_whole_axis_is_refused():
    grid = Grid.over_box(("a",), (0.0,), (1.0,), (4,), (False,), "float32")
    with pytest.raises(ValueError, match="spans the whole axis"):
        grid.shifted(np.zeros(4, np.float32), 0, 4)
