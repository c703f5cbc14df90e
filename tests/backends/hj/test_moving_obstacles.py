"""Time-varying predicates are imposed over each solver step, not only at samples.

A narrow obstacle that sweeps past a standing point between two time
samples must still remove that point: interpolating the obstacle's samples
(a max/min of moving halfspaces) would miss it and label an unsafe state safe.
"""

from __future__ import annotations

import numpy as np

from pyspect_compiler.backends.hj import runtime as rt

from .systems import integrator_1d


def standing_still():
    # u in [0, 0]: the state cannot move, so G !d holds exactly where d never passes
    return integrator_1d(lo=-10.0, hi=40.0, u_max=0.0)


def obstacle(ctx):
    """d = {0 <= z - 16 t <= 4}: 4 wide, 16 per second, between samples 1 s apart."""
    rear = rt.halfspace(ctx, {"z": -1.0, "t": 16.0}, 0.0)   # z - 16 t >= 0
    front = rt.halfspace(ctx, {"z": 1.0, "t": -16.0}, 4.0)  # z - 16 t <= 4
    return rt.intersect(ctx, rear, front)


def test_a_point_the_obstacle_passes_between_samples_is_not_safe():
    ctx = rt.HJContext(standing_still(), horizon=2.0, grid=(201,), accuracy="first",
                       integrator="rk1", time_samples=3)
    result = rt.realize(ctx, lambda c: {"safe": rt.rci(c, rt.complement(c, obstacle(c)))})
    safe = result["safe"]
    z = np.asarray(ctx.grid.axes[0])
    inside = np.asarray(safe.at(0.0)) <= 0
    swept = (z >= 0.0) & (z <= 16.0 * 2.0 + 4.0)  # every point d covers on [0, 2]
    # z = 8 is in d only for t in [0.25, 0.5]; the samples t = 0, 1, 2 never see it
    assert not inside[np.argmin(np.abs(z - 8.0))]
    assert not np.any(inside & swept & (z > 0.5) & (z < 35.5))
    assert np.all(inside[z < -0.5])  # behind the obstacle's start: never touched


def test_the_sampled_obstacle_stays_a_function_of_time():
    ctx = rt.HJContext(standing_still(), horizon=2.0, grid=(51,), time_samples=3)
    result = rt.realize(ctx, lambda c: {"d": obstacle(c)})
    tube = result["d"].tube
    z = np.asarray(ctx.grid.axes[0])
    for k, t in enumerate(ctx.times):
        expected = (z - 16 * t >= -1e-6) & (z - 16 * t <= 4 + 1e-6)
        assert np.array_equal(tube[k] <= 1e-6, expected)
