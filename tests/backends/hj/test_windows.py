"""Bounded operators on hj against closed-form sets of the single integrator z' = u,
|u| <= 1 on [-10, 10], horizon 6, one time sample per second:

    F[a, b] [-1, 1] at t   = [-1 - w, 1 + w],  w = min(b, 6 - t)   (empty for t + a > 6)
    G[a, b] [-3, 3] at t   = [-3 - a, 3 + a]   (for t + a <= 6; the box after)
    [-3, 3] U[a, b] [-1, 1] = [-(1 + b), 1 + b] within [-3, 3]
"""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.backends.hj import runtime as rt

from .systems import integrator_1d
from .test_known_answers import assert_interval

HORIZON = 6.0


@pytest.fixture(scope="module")
def solved():
    ctx = rt.HJContext(integrator_1d(), HORIZON, (201,), accuracy="weno5", time_samples=7)

    def program(c):
        box, none = rt.universe(c), rt.empty(c)
        goal, stay = rt.box(c, {"z": (-1, 1)}), rt.box(c, {"z": (-3, 3)})
        within = rt.until_for(c, goal, box, 2.0)
        return {
            "F[0,2]": within,
            "F[1,3]": rt.pre_for(c, within, box, none, 1.0, strong=True),
            "G[2,4]": rt.pre_for(c, rt.always_for(c, stay, 2.0), box, none, 2.0, strong=False),
            "U[1,2]": rt.pre_for(c, rt.until_for(c, goal, stay, 1.0), stay, none, 1.0,
                                 strong=True),
        }
    return ctx, rt.realize(ctx, program)


@pytest.mark.parametrize("t", [0.0, 3.0, 4.0, 5.0, 6.0])
def test_eventually_within_clips_at_the_horizon(solved, t):
    ctx, out = solved
    w = min(2.0, HORIZON - t)
    assert_interval(out["F[0,2]"].at(t), ctx.grid.axes[0], -1 - w, 1 + w)


@pytest.mark.parametrize("t", [0.0, 3.0, 5.0])
def test_eventually_with_a_delay(solved, t):
    ctx, out = solved
    values = out["F[1,3]"].at(t)
    if t + 1 > HORIZON:
        assert np.all(values > 0)
    else:
        w = min(3.0, HORIZON - t)  # within b, clipped: the integrator can wait
        assert_interval(values, ctx.grid.axes[0], -1 - w, 1 + w)


@pytest.mark.parametrize("t", [0.0, 4.0, 5.0])
def test_always_with_a_delay(solved, t):
    ctx, out = solved
    values = out["G[2,4]"].at(t)
    if t + 2 > HORIZON:  # an empty window: the box
        assert np.all(values <= 0)
    else:
        assert_interval(values, ctx.grid.axes[0], -5.0, 5.0)


def test_until_with_a_delay(solved):
    ctx, out = solved
    assert_interval(out["U[1,2]"].at(0.0), ctx.grid.axes[0], -3.0, 3.0)
    assert_interval(out["U[1,2]"].at(HORIZON - 1.5), ctx.grid.axes[0], -2.5, 2.5)
