"""HJ runtime vs hj_reachability on the paper's double integrator, side by side.

    /work/venv/bin/python bench/hj.py [--sizes 91,181,361] [--repeats 5]

Same grid, spatial scheme, TVD-RK order, CFL number (0.75), horizon (40 s) and
time samples (41) for both. Times are medians after a warm-up run (which
compiles); the peer's warm-up uses a 0.4 s horizon (same compiled program).
`agree` is the share of grid points whose sign matches the analytic set at
t = 0: for G p, {|x| <= 50, |x + v|v|/2| <= 50}; for G F p, the box
viability kernel {|x + v|v|/2| <= 100}, which is Sat_0(G F p) when
trajectories must stay in the box (ours); the peer lets them leave the grid.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import jax.numpy as jnp
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pyspect_compiler.backends.hj import runtime as rt  # noqa: E402
from tests.backends.hj import oracle  # noqa: E402
from tests.backends.hj.systems import double_integrator, stays_in_strip  # noqa: E402

HORIZON, SAMPLES = 40.0, 41


def ours(problem: str, n: int, accuracy: str):
    ctx = rt.HJContext(double_integrator(), HORIZON, (n, n), accuracy=accuracy,
                       integrator=oracle.INTEGRATOR[accuracy], time_samples=SAMPLES)

    def program(c):
        p = rt.box(c, {"x": (-50.0, 50.0)})
        if problem == "G p":
            return {"phi": rt.rci(c, p)}
        return {"phi": rt.rci(c, rt.reach(c, p, rt.universe(c)))}

    return lambda: rt.realize(ctx, program)["phi"].values


def peer(problem: str, n: int, accuracy: str):
    grid = oracle.grid((-100, -10), (100, 10), (n, n))
    p = jnp.abs(grid.states[..., 0]) - 50

    def run(horizon: float):
        if problem == "G p":
            tube = oracle.solve_backward(grid, accuracy, horizon, SAMPLES, p,
                                         lambda _, v: jnp.maximum(v, p))
        else:
            reach = oracle.solve_backward(grid, accuracy, horizon, SAMPLES, p,
                                          lambda _, v: jnp.minimum(v, p))
            tube = oracle.solve_backward(
                grid, accuracy, horizon, SAMPLES, p,
                lambda tau, v: jnp.maximum(v, oracle.interpolate_tube(reach, horizon, tau)))
        return tube[0]

    return run


def median_time(fn, repeats: int) -> tuple[float, np.ndarray]:
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = np.asarray(fn())
        times.append(time.perf_counter() - start)
    return statistics.median(times), out


def agreement(values: np.ndarray, problem: str, n: int) -> float:
    x, v = np.meshgrid(np.linspace(-100, 100, n), np.linspace(-10, 10, n), indexing="ij")
    truth = stays_in_strip(x, v, 50.0 if problem == "G p" else 100.0)
    return float(np.mean((values <= 0) == truth))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", default="91,181,361")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--problems", default="G p,G F p")
    args = parser.parse_args()
    cases = [(91, "first")] + [(int(s), "weno5") for s in args.sizes.split(",")]
    cases = [c for c in cases if c[0] in {int(s) for s in args.sizes.split(",")}]
    print(f"{'problem':8} {'grid':>9} {'scheme':6} {'compile_s':>9} {'ours_s':>8} {'peer_s':>8} "
          f"{'ours/peer':>9} {'speedup':>7} {'agree_ours':>10} {'agree_peer':>10}")
    for problem in args.problems.split(","):
        for n, accuracy in cases:
            repeats = max(1, args.repeats * 91 * 91 // (n * n))
            run_ours = ours(problem, n, accuracy)
            start = time.perf_counter()
            run_ours()
            compile_s = time.perf_counter() - start
            ours_s, ours_v = median_time(run_ours, repeats)
            run_peer = peer(problem, n, accuracy)
            run_peer(HORIZON / 100)  # compiles the same program as the timed runs
            peer_s, peer_v = median_time(lambda: run_peer(HORIZON), repeats)  # noqa: B023
            print(f"{problem:8} {f'{n}x{n}':>9} {accuracy:6} {compile_s:9.2f} {ours_s:8.3f} "
                  f"{peer_s:8.3f} {ours_s / peer_s:9.3f} {peer_s / ours_s:6.1f}x "
                  f"{agreement(ours_v, problem, n):10.4f} {agreement(peer_v, problem, n):10.4f}",
                  flush=True)


if __name__ == "__main__":
    main()
