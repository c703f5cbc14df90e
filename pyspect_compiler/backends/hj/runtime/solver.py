"""The reach and rci time loops, backward from the horizon, inside XLA.

Time runs backward from T to 0 over the context's time samples; between two
samples a fixed number of CFL-stable TVD-RK steps (context.substeps) advance
V in time-to-go. After every step the constraint and target are imposed at
the step's own time, linearly interpolated between the samples of a tube.
The result is always a tube (one array per time sample, increasing time).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import reduce

import jax
import jax.numpy as jnp
from jax import lax

from .integrators import tvd_rk
from .schemes import GHOSTS, one_sided


def is_tube(ctx, value) -> bool:
    return jnp.ndim(value) == ctx.grid.ndim + 1


def reach(ctx, target, constraint):
    """Sat_t(constraint U target): min with the target after every step (the reach tube)."""
    target, constraint = ctx.cast(target), within_box(ctx, constraint)
    final = target[-1] if is_tube(ctx, target) else target

    def impose(v, c, g):
        return jnp.minimum(jnp.maximum(v, c), g)

    return _backward(ctx, final, impose, [constraint, target])


def rci(ctx, constraint):
    """Sat_t(G constraint): the viability tube, max with the constraint after every step."""
    constraint = within_box(ctx, constraint)
    final = constraint[-1] if is_tube(ctx, constraint) else constraint
    return _backward(ctx, final, jnp.maximum, [constraint])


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
             * grid.wall_slope(i) for i in range(grid.ndim) if not grid.periodic[i]]
    constraint = ctx.cast(constraint)
    if not walls:
        return constraint
    return jnp.maximum(constraint, ctx.cast(reduce(jnp.maximum, walls)))


def spatial_rhs(ctx) -> Callable:
    """dV/dtau = H(z, p_mean) + sum_i alpha_i (p_i^+ - p_i^-) / 2  (Lax-Friedrichs)."""
    grid, ham, scheme = ctx.grid, ctx.hamiltonian, ctx.accuracy
    width = GHOSTS[scheme]

    def rhs(v):
        means, dissipation = [], 0.0
        for axis in range(grid.ndim):
            padded = grid.pad(v, axis, width)
            left, right = one_sided(scheme, padded, grid.spacing[axis], axis, grid.shape[axis])
            means.append(0.5 * (left + right))
            alpha = ham.alphas[axis]
            if not (isinstance(alpha, float) and alpha == 0.0):
                dissipation = dissipation + (0.5 * alpha) * (right - left)
        return ham.evaluate(means) + dissipation

    return rhs


def _backward(ctx, final, impose: Callable, inputs: Sequence):
    """Run V from `final` at T back to 0; impose(V, *inputs at the step's time) after each step."""
    step, rhs = tvd_rk(ctx.integrator), spatial_rhs(ctx)
    steps, dt = ctx.substeps, ctx.dt
    tubes = [i for i, a in enumerate(inputs) if is_tube(ctx, a)]
    pairs = tuple((inputs[i][:-1], inputs[i][1:]) for i in tubes)

    report = _progress_reporter(ctx)

    def interval(v, xs):
        index, pair = xs  # interval `index` is [t_index, t_index+1]

        def substep(k, v):
            v = step(v, rhs, dt)
            weight = (k + 1).astype(v.dtype) / steps  # 1 at the earlier sample
            now = list(inputs)
            for i, (earlier, later) in zip(tubes, pair, strict=True):
                now[i] = later + weight * (earlier - later)
            return impose(v, *now)

        v = lax.fori_loop(0, steps, substep, v)
        if report is not None:
            jax.debug.callback(report, index)
        return v, v

    pairs = (jnp.arange(len(ctx.times) - 1), pairs)
    _, earlier_values = lax.scan(interval, final, pairs, length=len(ctx.times) - 1, reverse=True)
    return jnp.concatenate([earlier_values, final[None]], axis=0)


# Below this many grid-point updates a solve takes well under a second and
# reports no progress, so a short run carries no callback at all.
PROGRESS_MIN_UPDATES = 2e8


def _progress_reporter(ctx):
    """A host callback done -> ctx.progress(solve, done, total), or None if not worth it."""
    if ctx.progress is None:
        return None
    total = len(ctx.times) - 1
    stages = int(ctx.integrator[-1])
    if ctx.grid.size * ctx.substeps * total * stages < PROGRESS_MIN_UPDATES:
        return None
    solve = ctx.count_solve()
    # intervals run from the last (i = total - 1) to the first (i = 0)
    return lambda index: ctx.progress(solve, total - int(index), total)
