"""Continuous-time traces: time-varying predicates at each sample's t, the box, periodic
axes, closed sets, batches, and the errors a caller can make."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.frontend import parse
from pyspect_compiler.monitor import monitor, monitor_batch

CAR = parse("""
system car {
  state x in [-100, 100];
  state th in [-pi, pi] periodic;
  input u in [-1, 1];
  x' = u;
  th' = u;
}
prop window = x - 2*t in [-1, 1];   // an interval moving at 2 m/s
prop ahead  = x - 2*t >= 5;
prop north  = th in [1, 2];
prop east   = x >= 0;
spec follow = G window;
spec pass   = window U ahead;
spec turn   = F north;
spec edge   = G (east & !east);
spec stay   = G true;
horizon 10;
""", "car.spec")

T = np.linspace(0.0, 10.0, 21)   # every 0.5 s


def car(x: np.ndarray, th: np.ndarray | float = 0.0) -> np.ndarray:
    return np.stack([x, np.broadcast_to(th, x.shape)], axis=1)


def test_a_trace_inside_the_moving_interval_satisfies_g() -> None:
    assert monitor(CAR, "follow", T, car(2 * T + 0.5)).satisfied


def test_the_moving_interval_is_evaluated_at_each_samples_time() -> None:
    # x = 0 throughout: inside [2t - 1, 2t + 1] at t = 0 and on its edge at t = 0.5
    # (closed), outside from t = 1 on. A predicate read at t = 0 only would pass.
    verdict = monitor(CAR, "follow", T, car(np.zeros_like(T)))
    assert (verdict.satisfied, verdict.time, verdict.subformula) == (False, 1.0, "window")


def test_falling_behind_the_interval_fails_at_the_first_sample_outside() -> None:
    x = np.where(T <= 4, 2 * T, 8.0)   # stops at t = 4; 8 - 2t < -1 from t > 4.5
    verdict = monitor(CAR, "follow", T, car(x))
    assert (verdict.time, verdict.subformula) == (5.0, "window")


def test_until_with_a_time_varying_target() -> None:
    x = np.where(T < 3.5, 2 * T, 2 * T + 6)    # jumps ahead of the interval at t = 3.5
    assert monitor(CAR, "pass", T, car(x)).satisfied
    verdict = monitor(CAR, "pass", T, car(2 * T))   # never ahead: runs out at the horizon
    assert (verdict.time, verdict.subformula) == (10.0, "window U ahead")


def test_leaving_the_box_falsifies_the_obligation_in_force() -> None:
    x = np.where(T < 2, 2 * T, 150.0)   # x = 150 is outside [-100, 100]; ahead's inequality holds
    verdict = monitor(CAR, "pass", T, car(x))
    assert (verdict.time, verdict.subformula) == (2.0, "window")
    verdict = monitor(CAR, "stay", T, car(np.where(T < 7, 0.0, -101.0)))
    assert (verdict.time, verdict.subformula) == (7.0, "true")


def test_a_diverged_state_is_outside_every_set() -> None:
    x = 2 * T
    x[4] = np.nan
    verdict = monitor(CAR, "follow", T, car(x))
    assert (verdict.time, verdict.subformula) == (2.0, "window")


def test_a_periodic_axis_wraps_and_never_leaves_the_box() -> None:
    th = np.linspace(3.0, 8.0, T.size)        # past pi: 7.5 is 7.5 - 2 pi = 1.22, in north
    assert monitor(CAR, "stay", T, car(np.zeros_like(T), th)).satisfied
    assert monitor(CAR, "turn", T, car(np.zeros_like(T), th)).satisfied
    verdict = monitor(CAR, "turn", T, car(np.zeros_like(T), np.linspace(3.0, 4.0, T.size)))
    assert (verdict.time, verdict.subformula) == (10.0, "F north")


def test_sets_are_closed_so_p_and_not_p_is_the_boundary() -> None:
    assert monitor(CAR, "edge", T, car(np.zeros_like(T))).satisfied
    verdict = monitor(CAR, "edge", T, car(np.where(T < 3, 0.0, 1.0)))
    assert (verdict.time, verdict.subformula) == (3.0, "!east")


def test_a_batch_gives_each_trace_its_own_verdict() -> None:
    batch = np.stack([car(2 * T + 0.5), car(np.zeros_like(T)),
                      car(np.where(T <= 4, 2 * T, 8.0))])
    verdicts = monitor_batch(CAR, "follow", T, batch)
    assert verdicts == [monitor(CAR, "follow", T, z) for z in batch]
    assert [v.time for v in verdicts] == [None, 1.0, 5.0]


def test_an_unknown_spec_is_a_compile_error_listing_the_specs() -> None:
    with pytest.raises(CompileError) as err:
        monitor(CAR, "nope", T, car(2 * T))
    assert err.value.message == "no spec named 'nope'"
    assert err.value.hint == "specs in this file: follow, pass, turn, edge, stay"


@pytest.mark.parametrize(("states", "message"), [
    (np.zeros((21, 3)), r"states must have shape \(K, n\) = \(21, 2\) \(K = len\(times\) "
                        r"samples of the states x, th\), got \(21, 3\)"),
    (np.zeros((20, 2)), r"= \(21, 2\) .*got \(20, 2\)"),
    (np.zeros((2, 21, 2)), r"states must have shape \(K, n\) = \(21, 2\) .*, got "
                           r"\(2, 21, 2\) \(use monitor_batch for \(N, K, n\)\)"),
])
def test_misshapen_states_are_a_value_error(states: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        monitor(CAR, "follow", T, states)


def test_a_batch_needs_three_dimensions() -> None:
    with pytest.raises(ValueError, match=r"shape \(N, K, n\) = \(N, 21, 2\) .*got \(21, 2\) "
                                         r"\(use monitor for one trajectory\)"):
        monitor_batch(CAR, "follow", T, car(2 * T))
    with pytest.raises(ValueError, match=r"shape \(N, K, n\) = \(N, 21, 2\) .*got \(1, 20, 2\)"):
        monitor_batch(CAR, "follow", T, np.zeros((1, 20, 2)))


@pytest.mark.parametrize(("times", "message"), [
    (np.linspace(0, 9.5, 21), "the last sample must be at the horizon 10, got 9.5"),
    (T[::-1], "times must be finite and strictly increasing"),
    (T[:, None], r"times must be a 1-D array of K >= 1 samples, got shape \(21, 1\)"),
])
def test_bad_times_are_a_value_error(times: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        monitor(CAR, "follow", times, car(2 * T))


def overtaking_trace(speed: float, left_lane: tuple[float, float]) -> tuple[np.ndarray, ...]:
    """The paper's case (specs/overtaking.spec): x, y, theta, v every 0.25 s, driving at
    `speed` from x = -40 in the right lane, in the left lane during `left_lane`."""
    t = np.linspace(0.0, 15.0, 61)
    x = -40 + speed * t
    y = np.where((t >= left_lane[0]) & (t <= left_lane[1]), 1.75, -1.75)
    return t, np.stack([x, y, np.zeros_like(t), np.full_like(t, speed)], axis=1)


def test_the_overtaking_task_passes_the_slow_car_and_fails_behind_it(repo_root) -> None:
    spec_file = parse(repo_root / "specs" / "overtaking.spec")
    # at 30 m/s the gap to the slow car (16 m/s, 0..40 m ahead) closes at 14 m/s: level
    # with it on t in [2.9, 5.7], in the left lane on [2, 6.5], then ahead of it (goal)
    t, passing = overtaking_trace(30.0, (2.0, 6.5))
    assert monitor(spec_file, "task", t, passing).satisfied
    # at 20 m/s in the right lane the ego car reaches the slow car at t = 10: on the
    # boundary of d, which the closed set !d contains; inside d from the next sample
    t, behind = overtaking_trace(20.0, (99.0, 99.0))
    verdict = monitor(spec_file, "task", t, behind)
    assert (verdict.time, verdict.subformula) == (10.25, "!d")
    assert verdict.span.source_line().startswith("spec task")
