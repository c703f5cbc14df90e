"""Closed-loop simulation with the synthesized policies (issue 10's benchmark).

    python bench/simulate.py [--trajectories 10000] [--hz-states 40] [--overtaking 1000]
                             [--overtaking-grid 201,11,13,31] [--skip-overtaking]

1. hj, double integrator `G p` on its spec's grid (91x91 WENO5, 40 s): the policy
   is realized once (compile + solve, reported apart); 10,000 states sampled
   inside the set are simulated over the whole horizon. The first simulate call
   at this batch size is cold (it traces and compiles the jitted steer/step for
   that shape); the second is warm: nothing is recompiled inside it. The closed
   loop is timed apart from the monitor that judges it.
2. hz, the same spec (dt = 0.5, 80 steps): one MILP per state and step; the
   time per state-step, cold and warm.
3. hj overtaking (paper grid): trajectories from states sampled inside `task`;
   how many reach `goal` without touching `d` (props evaluated at every sample,
   as the monitor does), and the monitor's verdict count.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pyspect_compiler.compiler import compile_spec  # noqa: E402
from pyspect_compiler.frontend import ast as A  # noqa: E402
from pyspect_compiler.monitor.predicates import holds  # noqa: E402
from pyspect_compiler.monitor.trace import make_trace  # noqa: E402
from pyspect_compiler.synthesis import realize_policy, sample_inside, simulate  # noqa: E402

DI = "specs/double_integrator.spec"
OVERTAKING = "specs/overtaking.spec"


def realized(path: str, spec: str, backend: str, options=None):
    start = time.perf_counter()
    policy = realize_policy(compile_spec(path, backend, options=options), spec)
    return policy, time.perf_counter() - start


def loop_s(sim) -> float:
    return sim.step_s * (len(sim.t) - 1)


def timed(policy, z0, **kw):
    start = time.perf_counter()
    sim = simulate(policy, z0, **kw)
    total = time.perf_counter() - start
    return sim, total


def bench_hj(count: int) -> None:
    policy, setup = realized(DI, "safe", "hj")
    print(f"hj G p (91x91 weno5): policy realized in {setup:.2f} s "
          f"(compile + XLA + solve; nodes {', '.join(policy.machine.nodes)})")
    z0 = sample_inside(policy, count, seed=0)
    cold, cold_total = timed(policy, z0)
    warm, warm_total = timed(policy, z0)
    steps = len(warm.t) - 1
    print(f"  {count} trajectories x {steps} steps of {warm.t[1]:.4f} s, disturbance worst")
    for name, sim, total in (("cold", cold, cold_total), ("warm", warm, warm_total)):
        print(f"  {name}: closed loop {loop_s(sim):.3f} s "
              f"({sim.ns_per_trajectory_step:.0f} ns per trajectory-step), monitor "
              f"{total - loop_s(sim):.3f} s; satisfied {int(sim.satisfied.sum())}, "
              f"failed {sim.failures}, within margin {int(sim.near_boundary.sum())}")
    tube = policy.result.tube
    print(f"  memory of the kept nodes: {tube.nbytes / 1e6:.1f} MB per tube "
          f"({tube.shape[0]} samples x {tube[0].size} points x 4 B), ∇V tubes x{tube.ndim - 1}")


def bench_hz(count: int) -> None:
    policy, setup = realized(DI, "safe", "hz")
    z0 = sample_inside(policy, count, seed=0)
    cold, _ = timed(policy, z0)
    warm, _ = timed(policy, z0)
    steps = len(warm.t) - 1
    print(f"hz G p (dt = 0.5): policy realized in {setup:.2f} s; {count} states x {steps} steps")
    for name, sim in (("cold", cold), ("warm", warm)):
        print(f"  {name}: {sim.step_s / count * 1e3:.2f} ms per state-step (one MILP each), "
              f"satisfied {int(sim.satisfied.sum())}, failed {sim.failures}")


def reached_goal_avoiding(spec_file, sim) -> np.ndarray:
    trace = make_trace(spec_file, sim.t, sim.z)
    props = {p.name: p.body for p in spec_file.props}
    goal = holds(A.PropRef("goal"), False, trace, props)
    car = holds(A.PropRef("d"), False, trace, props)
    first = np.where(goal.any(axis=1), goal.argmax(axis=1), goal.shape[1])
    before = np.arange(goal.shape[1])[None, :] < first[:, None]
    return goal.any(axis=1) & ~(car & before).any(axis=1)


def bench_overtaking(count: int, grid: tuple[int, ...]) -> None:
    policy, setup = realized(OVERTAKING, "task", "hj", {"grid": grid})
    print(f"hj overtaking {'x'.join(map(str, grid))}: policy realized in {setup:.1f} s")
    z0 = sample_inside(policy, count, seed=0)
    sim, total = timed(policy, z0)
    ok = reached_goal_avoiding(policy.spec_file, sim)
    print(f"  {count} trajectories x {len(sim.t) - 1} steps: closed loop {loop_s(sim):.2f} s "
          f"({sim.ns_per_trajectory_step:.0f} ns per trajectory-step, cold)")
    print(f"  reached goal without touching d: {int(ok.sum())}/{count}; monitor: "
          f"{int(sim.satisfied.sum())} satisfied, {sim.failures} failed, "
          f"{int(sim.near_boundary.sum())} within margin")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trajectories", type=int, default=10_000)
    parser.add_argument("--hz-states", type=int, default=40)
    parser.add_argument("--overtaking", type=int, default=1000)
    parser.add_argument("--overtaking-grid", default="201,11,13,31")
    parser.add_argument("--skip-overtaking", action="store_true")
    args = parser.parse_args()
    bench_hj(args.trajectories)
    bench_hz(args.hz_states)
    if not args.skip_overtaking:
        bench_overtaking(args.overtaking, tuple(int(g) for g in args.overtaking_grid.split(",")))


if __name__ == "__main__":
    main()
