"""Time steps on rows a few cells wider than the grid, where that vectorizes the step.

XLA's CPU compiler leaves the vectorization of a fused step's row loop to LLVM, and
for short rows LLVM's choice swings with the row's length. On the first-order step
it peels the first cell (its ghost select), and when the rest is a whole number of
16-lane vectors (512-bit, context.compiler_options) it unrolls the row into full
vectors; otherwise it often falls back to 8 lanes and peeled scalar cells. Measured
on the benchmarks' 2-core AVX-512 machine, microseconds a step of an n x n grid on
rows of n and on wider rows (the extra cells included; the step loop of
bench/roofline.py, the double integrator):

    grid n x n, n            31    45    61    79    91   127 |   11   101   251
    rows of n, us a step   1.17  1.61   4.3   7.1   7.0   9.7 | 0.35   3.8  30.5
    wider rows, us a step  0.72  1.09   2.0   2.7   3.4   7.6 | 0.43   5.3  32.5
    the wider rows' width    33    49    65    81    97   129 |   17   113   257

(right of the bar the wider rows were slower: those grids keep their width).
Rows of 128 and more vectorize well as they are, and padding by more than a few
cells or a tenth of the row only adds work, so those keep their width. The WENO5
stage kernels gain too, less: a 91x91 RK3 step took 108 us on rows of 91 and 91 us
on rows of 97 (the median of four runs each; the main kernel goes from 8 to 16
lanes), and Grid.slopes writes the ghost slopes at the grid's end, before the
extra cells.

Padding must happen before the step loop: a tube constraint is padded once
(timefn.as_time_fn), and a solve whose constraint or target is a function of t (a
moving predicate, padded inside every step, where the padding's select kept LLVM from
vectorizing the step at all: G F p on 91x91 took 40 ms so, 5.7 ms with the tube padded
once) keeps the grid's rows.

The extra cells hold junk that nothing real reads: at first order the ghost select of
the last grid column (Grid.shifted, by the grid's own length) replaces the one read
that would reach them, and a select does not carry a NaN from the branch it drops;
the wider stencils read the ghost slopes written over the first slopes past the end.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from .hamiltonian import Hamiltonian

LANES = 16          # float32 lanes of the 512-bit vectors the compiler is asked for
MOST_EXTRA = 6      # and at most a tenth of the row: more padding costs what it saves
SHORT = 128         # rows at least this long vectorize well unpadded


def step_width(n: int) -> int:
    """The row width to step a minor axis of n points on: n, or the next width of one
    cell plus whole vectors when that adds at most MOST_EXTRA cells and a tenth of n."""
    if n >= SHORT:
        return n
    wide = n + (1 - n) % LANES
    return wide if wide - n <= min(MOST_EXTRA, n // 10) else n


class Rows:
    """The grid's rows (n cells) and the rows the steps run on (width >= n)."""

    def __init__(self, n: int, width: int) -> None:
        self.n, self.width = n, width

    def unpadded(self) -> Rows:
        """Rows of the grid's own width."""
        return Rows(self.n, self.n)

    def widen(self, value: jax.Array | float) -> jax.Array | float:
        """A grid array (or a number, or an array constant along the rows) on the stepping
        rows: the last cell repeated into the extra ones, so the junk starts finite."""
        if self.width == self.n or jnp.ndim(value) < 2 or jnp.shape(value)[-1] != self.n:
            return value
        pad = [(0, 0)] * (jnp.ndim(value) - 1) + [(0, self.width - self.n)]
        return jnp.pad(value, pad, mode="edge")

    def hamiltonian(self, ham: Hamiltonian) -> Hamiltonian:
        """The Hamiltonian reading its coefficients on the stepping rows."""
        if self.width == self.n:
            return ham
        return ham.with_data(jax.tree_util.tree_map(self.widen, ham.data),
                             [self.widen(a) for a in ham.alphas])
