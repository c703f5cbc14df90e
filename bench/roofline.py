"""Machine figures for bench/hj.py: copy bandwidth, bytes per point-update, in-cache rate.

A point-update is one grid point advanced by one TVD-RK time step (all its
stages). `bytes_per_update` is XLA's own count of the bytes one compiled step
reads and writes (its cost analysis), over the grid points; the copy
bandwidth (a large jnp array copy, read + write) over it is the rate a
memory-bound step could reach from DRAM. `in_cache_rate` times the very same
step kernel on a grid small enough to stay in L2: the compute ceiling.
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp
import numpy as np

from pyspect_compiler.backends.hj import runtime as rt
from pyspect_compiler.backends.hj.runtime.context import compiler_options
from pyspect_compiler.backends.hj.runtime.integrators import repeat, tvd_rk
from pyspect_compiler.backends.hj.runtime.solver import spatial_rhs


def _best_time(fn, repeats: int) -> float:
    """The fastest of `repeats` calls after a warm-up: a ceiling, so the least disturbed
    run by the other jobs of a shared machine is the one that counts."""
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def copy_bandwidth(megabytes: int = 64, repeats: int = 7) -> float:
    """GB/s of a large float32 array copy (bytes read + bytes written)."""
    x = jnp.ones(megabytes * 2**20 // 4, jnp.float32)
    copy = jax.jit(lambda a: a + 0.0)
    seconds = _best_time(lambda: copy(x).block_until_ready(), repeats)
    return 2 * x.nbytes / seconds / 1e9


def _step_loop(ctx: rt.HJContext, steps: int):
    """`steps` of the solver's update (TVD-RK step, then max with the constraint), looped
    as the solver loops them (on its rows, in place where it steps in place:
    integrators.Buffers)."""
    rows = ctx.rows
    step, rhs, dt = tvd_rk(ctx.integrator), spatial_rhs(ctx, rows), ctx.dt

    def run(v, c):
        c = rows.widen(c)
        return repeat(lambda _, v: jnp.maximum(step(v, rhs, dt), c), steps, v,
                      ctx.steps_in_place, rows.width)

    return _compiled(run, ctx)


def _compiled(fn, ctx: rt.HJContext):
    """fn compiled as the solver's programs are (the same XLA options, see realize)."""
    v, c = _start(ctx)
    return jax.jit(fn).lower(v, c).compile(compiler_options(ctx.layout.devices))


def _start(ctx: rt.HJContext):
    x, v = np.meshgrid(*ctx.grid.axes, indexing="ij")
    c = np.maximum(np.abs(x) - 50.0, np.abs(v) - 10.0).astype(np.float32)
    return jnp.asarray(c), jnp.asarray(c)


def bytes_per_update(ctx: rt.HJContext) -> float:
    """XLA's bytes accessed by one compiled step, per grid point."""
    one = _compiled(lambda v, c: jnp.maximum(tvd_rk(ctx.integrator)(v, spatial_rhs(ctx), ctx.dt),
                                             c), ctx)
    cost = one.cost_analysis()
    cost = cost[0] if isinstance(cost, list) else cost
    return float(cost["bytes accessed"]) / ctx.grid.size


def update_rate(ctx: rt.HJContext, steps: int = 200, repeats: int = 5) -> float:
    """Point-updates per second of the bare step kernel on ctx's grid."""
    v, c = _start(ctx)
    run = _step_loop(ctx, steps)
    seconds = _best_time(lambda: run(v, c).block_until_ready(), repeats)
    return ctx.grid.size * steps / seconds
