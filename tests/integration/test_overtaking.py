"""The paper's overtaking case study (V.C) end to end, on a coarse grid.

The grid is the coarsest we found on which a state well behind the slow car
is inside (sweep with rk1, 11 time samples, V at x=-40, y=-1.75, theta=0,
v=20): x needs >= 71 points (61: V = +0.09; 71: -0.05; 81: -0.12), theta
>= 13 (81x11x9x11: +0.008; the lane band |theta| <= 0.15 then holds only
theta = 0 and +-0.125), v >= 11 (81x11x13x7: +0.18), y >= 9 (81x7x13x11:
+0.03). Coarser grids lose it to numerical dissipation: the set is an
under-approximation whose margin grows with the cell size.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.cli import main

SPEC = str(Path(__file__).resolve().parents[2] / "specs" / "overtaking.spec")
COARSE = {"grid": (81, 11, 13, 11), "time_samples": 11}

# Ego 40 m behind the slow car's rear (which is at x = 0 at t = 0), centre of
# the right lane, aligned with the road, 20 m/s: 4 m/s faster than the car.
# It can pass: accelerating at 2 m/s^2 it gains the 80 m to the goal (40 m
# gap + 40 m car) in about 8.5 s and has the left lane free meanwhile, well
# inside the 15 s horizon; 10 m from the box's rear face, so the box does not
# bind, and in the middle of the v range (v = 30 is the face of the box).
BEHIND = {"x": -40.0, "y": -1.75, "theta": 0.0, "v": 20.0}
# In the slow car at t = 0 (0 <= x <= 40, y < 0): the constraint fails there.
IN_CAR = {"x": 20.0, "y": -1.75, "theta": 0.0, "v": 20.0}


@pytest.fixture(scope="module")
def task():
    compiled = compile_spec(SPEC, backend="hj", options=COARSE)
    assert compiled.accepted["task"] == (True, ())
    return compiled.run().results["task"]


def _mesh(result):
    return np.meshgrid(*result.grid.axes, indexing="ij")


def test_the_set_is_non_empty_and_holds_the_goal(task):
    x, y, _, _ = _mesh(task)
    inside = task.at(0.0) <= 0
    assert inside.any()
    # the reach tube contains its target: every grid point of goal at t = 0
    goal = (x > 40) & (y < 0)
    assert np.all(inside[goal])
    # and more than the goal: some states reach it later (overtaking, merging back)
    assert inside.sum() > goal.sum()


def test_no_state_inside_the_slow_car_is_in_the_set(task):
    x, y, _, _ = _mesh(task)
    for t in (0.0, 7.5, 15.0):
        # strictly inside: on its faces x - 16 t = 0, 40 the implicit function is 0
        # (a closed set), and x - 16 t = 40 also bounds goal, which V <= 0 includes
        in_car = (x - 16 * t > 0) & (x - 16 * t < 40) & (y < 0)
        assert in_car.any()
        assert not np.any((task.at(t) <= 0)[in_car]), t
    assert not task.contains(IN_CAR)


def test_a_state_well_behind_the_slow_car_can_overtake(task):
    assert task.contains(BEHIND)


def test_hz_rejects_the_nonlinear_bicycle(capsys):
    assert main(["check", SPEC, "--backend", "hz"]) == 2
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "task: rejected on hz (logic ltl_ct): set<invalid, temporal, varying>"
    assert lines[1].endswith("overtaking.spec:24:12: error: the state 'theta' enters "
                             "non-linearly through cos(theta)")
    assert lines[-1] == "hint: the hz backend needs linear dynamics; use backend hj"
