"""G p on the double integrator (dt = 0.5, 80 steps): this runtime next to zonoopt (C++).

    /work/venv/bin/python bench/hz.py [--steps 80] [--repeats 50]

Prints the median build time and the sizes (n_gc, n_gb, n_c) of both, and the ratio.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pyspect_compiler.backends.hz import runtime as rt  # noqa: E402
from pyspect_compiler.backends.hz.runtime.reduce import reduce_exact  # noqa: E402
from tests.hz.oracles import double_integrator, zonoopt_always  # noqa: E402


def median_ms(fn, repeats: int) -> float:
    fn()                                   # warm up (imports, caches of the first call)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def ours_gp(system, steps):
    ctx = rt.HZContext(system, horizon=steps * system.dt)
    return rt.always_d(ctx, rt.box(ctx, {"x": (-50, 50)})).sets[0]


def ours_gfp(system, steps):
    ctx = rt.HZContext(system, horizon=steps * system.dt)
    p = rt.box(ctx, {"x": (-50, 50)})
    return rt.always_d(ctx, rt.until_d(ctx, p, rt.universe(ctx))).sets[0]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=80)
    ap.add_argument("--repeats", type=int, default=50)
    args = ap.parse_args()
    system = double_integrator()
    lo, hi = np.array([-50.0, -10.0]), np.array([50.0, 10.0])
    zo = zonoopt_always(system, args.steps, lo, hi)
    ours = ours_gp(system, args.steps)
    t_zo = median_ms(lambda: zonoopt_always(system, args.steps, lo, hi), args.repeats)
    t_ours = median_ms(lambda: ours_gp(system, args.steps), args.repeats)
    t_red = median_ms(lambda: reduce_exact(ours_gp(system, args.steps)), max(5, args.repeats // 5))
    reduced = reduce_exact(ours)
    t_gfp = median_ms(lambda: ours_gfp(system, args.steps), 3)
    gfp = ours_gfp(system, args.steps)
    rows = [("zonoopt 2.5 (C++), G p", t_zo, (zo.nGc, zo.nGb, zo.nC)),
            ("pyspect-compiler hz, G p", t_ours, ours.sizes()),
            ("  + exact reduction", t_red, reduced.sizes()),
            ("pyspect-compiler hz, G F p", t_gfp, gfp.sizes())]
    print(f"G p, double integrator, dt = {system.dt}, {args.steps} steps, "
          f"median of {args.repeats}")
    print(f"{'':30s} {'time [ms]':>10s} {'n_gc':>6s} {'n_gb':>6s} {'n_c':>6s}")
    for name, t, (gc, gb, nc) in rows:
        print(f"{name:30s} {t:10.3f} {gc:6d} {gb:6d} {nc:6d}")
    print(f"ratio ours / zonoopt (G p build): {t_ours / t_zo:.2f}")
    print("paper (pyspect HZ): 559 continuous generators, 478 constraints")


if __name__ == "__main__":
    main()
