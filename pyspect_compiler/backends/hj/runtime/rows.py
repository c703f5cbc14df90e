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
cells or a tenth of the row only adds work, so those keep their width.

The wider stencils (ENO2, WENO3, WENO5) want a different width: their stage kernel
reads slopes that already hold the ghost slopes (Grid.slopes), so no first cell is
peeled, and rows of whole vectors run fastest, at any length. Microseconds a WENO5
RK3 step (the same loop, two threads as the benchmarks run, measured before the
one-division weights of schemes.py took a further 8 % off; Grid.slopes writes the
ghost slopes at the grid's end, before the extra cells):

    grid n x n, n            31    79    91   121   151   361 |  57   113   181   241   721
    rows of n, us a step   28.3  85.9  92.7   125   243   879 |  45   106   336   381  3342
    whole vectors, us      24.1  64.2  79.3   115   197   813 |  46   107   338   376  3152
    their width              32    80    96   128   160   368 |  64   128   192   256   736

(right of the bar, no gain: 181, 241 and 721 are padded, and cost nothing for it; 57
and 113, padded by more than a tenth of the row, ran slower, so the rule keeps their
width; 101 -> 112, 3 % faster, falls just outside it). Whole solves
move the same way: 91x91 WENO5 `G p` 46 -> 41 ms, 79x79 40 -> 31 ms, 61x61 19 -> 16
ms, and ENO2 and WENO3 on 91x91 gain 7-13 % (rows of 97, one past whole vectors, are
between the two).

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

VECTOR_BITS = 512   # the vector width the compiler is asked for (context.compiler_options)
LANES = VECTOR_BITS // 32  # float32 lanes of those vectors
MOST_EXTRA = 6      # and at most a tenth of the row: more padding costs what it saves
SHORT = 128         # rows at least this long vectorize well unpadded


def step_width(n: int, accuracy: str = "first") -> int:
    """The row width to step a minor axis of n points on, at `accuracy` (a scheme name).

    First order: n, or the next width of one cell plus whole vectors when that adds at
    most MOST_EXTRA cells and a tenth of n (rows shorter than SHORT). The wider stencils:
    n, or the next whole number of vectors when that adds at most a tenth of n."""
    if accuracy != "first":
        wide = n + (-n) % LANES
        return wide if wide - n <= n // 10 else n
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
