"""The reach and rci time loops, backward from the horizon, inside XLA.

Time runs backward from T to 0 over the context's time samples; between two
samples a fixed number of CFL-stable TVD-RK steps (context.substeps) advance
V in time-to-go. After every step the constraint and target are imposed at
the step's own time: predicates over t are evaluated exactly there, tubes of
earlier solves are interpolated between their samples (timefn.py). The
result is always a tube (one array per time sample, increasing time).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import reduce

import jax
import jax.numpy as jnp
from jax import lax

from .integrators import Buffers, tvd_rk
from .rows import Rows
from .schemes import GHOSTS, from_slopes
from .sets import intersect
from .timefn import TimeFn, as_time_fn, is_static


def reach(ctx, target, constraint):
    """Sat_t(constraint U target): min with the target after every step (the reach tube)."""
    def impose(v, c, g):
        return jnp.minimum(jnp.maximum(v, c), g)

    return _backward(ctx, impose, within_box(ctx, constraint), target)


def rci(ctx, constraint):
    """Sat_t(G constraint): the viability tube, max with the constraint after every step."""
    return _backward(ctx, jnp.maximum, within_box(ctx, constraint))


def within_box(ctx, constraint):
    """The constraint intersected with the state box's wall (zero on its faces).

    On the grid the wall changes no sign, but it shapes V toward each face so
    that the scheme sees a trajectory pushed across a face lose the set, as the
    state constraint says (the ghost cells continue the wall, see Grid.pad).
    The wall is the distance to the face in cells times the largest cell, so
    that it is equally steep, per cell, along every axis.
    """
    grid, zs = ctx.grid, ctx.mesh()
    walls = [(jnp.abs(zs[i] - (grid.lo[i] + grid.hi[i]) / 2) - (grid.hi[i] - grid.lo[i]) / 2)
             * grid.wall_slope(i) for i in range(grid.ndim) if grid.walled(i)]
    if not walls:
        return constraint
    return intersect(ctx, constraint, ctx.cast(reduce(jnp.maximum, walls)))


def spatial_rhs(ctx, rows: Rows | None = None) -> Callable:
    """dV/dtau = H(z, p_mean) + sum_i alpha_i (p_i^+ - p_i^-) / 2  (Lax-Friedrichs).

    `rows` (ctx.rows): for V on those stepping rows rather than on the grid's."""
    grid, scheme = ctx.grid, ctx.accuracy
    ham = ctx.hamiltonian if rows is None else rows.hamiltonian(ctx.hamiltonian)
    width = GHOSTS[scheme]
    split = () if ctx.layout.count == 1 else (ctx.layout.axis,)  # split over devices

    def rhs(v):
        means, dissipation = [], 0.0
        for axis in range(grid.ndim):
            left, right = _derivatives(grid, v, axis, scheme, width, axis not in split)
            means.append(0.5 * (left + right))
            alpha = ham.alphas[axis]
            if not (isinstance(alpha, float) and alpha == 0.0):
                dissipation = dissipation + (0.5 * alpha) * (right - left)
        return ham.evaluate(means) + dissipation

    return rhs


def _derivatives(grid, v, axis: int, scheme: str, width: int, slabs: bool = True):
    """(left, right) one-sided derivatives of V along `axis`.

    First order reads V through Grid.shifted, which XLA fuses with the
    Hamiltonian, the dissipation, the RK update and the constraint into one
    kernel per step (about 10 % faster on 361x361, bitwise the same values).
    Wider stencils read the slopes of the padded line (Grid.slopes), written once
    per axis: fused into every consumer, the boundary selects of their many
    shifted reads were recomputed over and over (2-4x slower for WENO5).
    """
    if scheme == "first":
        inverse = 1.0 / grid.spacing[axis]
        return ((v - grid.shifted(v, axis, -1)) * inverse,
                (grid.shifted(v, axis, 1) - v) * inverse)
    return from_slopes(scheme, grid.slopes(v, axis, width, slabs), axis, v.shape[axis])


def _backward(ctx, impose: Callable, constraint, target=None):
    """Run V back from T to 0; after each step impose(V, C over the step[, target now]).

    Starts from the target at T (reach) or the constraint at T (rci). The
    constraint enters through its upper bound over the step just taken, so a
    state the constraint excludes at any time in that step is excluded.
    """
    rows = ctx.rows
    if isinstance(constraint, TimeFn) or isinstance(target, TimeFn):
        rows = rows.unpadded()  # padded inside the step, a function of t slows it (rows.py)
    step, rhs = tvd_rk(ctx.integrator), spatial_rhs(ctx, rows)
    steps, dt = ctx.substeps, ctx.dt
    c_fn = None if is_static(ctx, constraint) else as_time_fn(ctx, constraint, rows)
    g_fn = None if target is None or is_static(ctx, target) else as_time_fn(ctx, target, rows)
    c_static = rows.widen(constraint) if c_fn is None else None
    g_static = rows.widen(target) if target is not None and g_fn is None else None
    times = ctx.times_array()
    report = _progress_reporter(ctx)

    def imposed(v, now, before):  # on the stepping rows
        c = c_static if c_fn is None else c_fn.bounds(now, before)[1]
        if target is None:
            return impose(v, c)
        return impose(v, c, g_static if g_fn is None else g_fn(now))

    def interval(held, index):  # interval `index` is [t_index, t_index+1]
        later = times[index + 1]
        span = later - times[index]

        def substep(k, v):
            v = step(v, rhs, dt)
            now = later - span * ((k + 1).astype(span.dtype) / steps)
            before = later - span * (k.astype(span.dtype) / steps)
            return imposed(v, now, before)

        held = buffers.run(substep, steps, held)
        if report is not None:
            jax.debug.callback(report, index)
        return held, buffers.value(held)

    start = constraint if target is None else target
    final = ctx.cast(start if is_static(ctx, start) else as_time_fn(ctx, start)(times[-1]))
    count = len(ctx.times) - 1
    buffers = Buffers(ctx.steps_in_place, final.shape, rows.width)

    def sample(carry, index):
        held, tube = carry
        held, value = interval(held, index)
        return (held, lax.dynamic_update_index_in_dim(tube, value, index, 0)), None

    # the tube is carried and written in place, V at T first (no concatenation: on big
    # grids a tube copy is hundreds of MB; no cond per sample either)
    tube = lax.dynamic_update_index_in_dim(ctx.cast(jnp.zeros((count + 1, *final.shape))),
                                           final, count, 0)
    (_, tube), _ = lax.scan(sample, (buffers.hold(final), tube), jnp.arange(count),
                            length=count, reverse=True)
    return tube


# Below this many grid-point updates a solve takes well under a second and
# reports no progress, so a short run carries no callback at all.
PROGRESS_MIN_UPDATES = 2e8


def _progress_reporter(ctx):
    """A host callback done -> ctx.progress(solve, done, total), or None if not worth it."""
    if ctx.progress is None:
        return None
    total = len(ctx.times) - 1
    stages = int(ctx.integrator[-1])
    substeps = getattr(ctx, "host_substeps", ctx.substeps)  # traced when params are lifted
    if ctx.grid.size * substeps * total * stages < PROGRESS_MIN_UPDATES:
        return None
    solve = ctx.count_solve()
    # intervals run from the last (i = total - 1) to the first (i = 0)
    return lambda index: ctx.progress(solve, total - int(index), total)
