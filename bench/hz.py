"""G p and G F p on the double integrator (dt = 0.5, 80 steps): this runtime next to
zonoopt (C++).

    /work/venv/bin/python bench/hz.py [--steps 80] [--repeats 50] [--unfused-query]

Prints median build and membership times and the sizes (n_gc, n_gb, n_c), with the
ratio against zonoopt. G F p is built by the runtime's fused chain (always_d over
an until tube of static sets: S_N = p, S_k = Pre(S_{k+1}; box)); zonoopt gets the
same chain step by step. The unfused construction (always_d over every until set,
O(N^2)) is shown for reference; its membership query (~10 s) only with --unfused-query.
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
from pyspect_compiler.backends.hz.runtime.milp import contains  # noqa: E402
from pyspect_compiler.backends.hz.runtime.reduce import reduce_exact  # noqa: E402
from tests.backends.hz.oracles import double_integrator, zonoopt_always  # noqa: E402

P_LO, P_HI = np.array([-50.0, -10.0]), np.array([50.0, 10.0])
QUERY = np.array([70.0, -4.0])          # near both sets' boundaries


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


def ours_gfp(system, steps, fused: bool = True):
    ctx = rt.HZContext(system, horizon=steps * system.dt)
    p, universe = rt.box(ctx, {"x": (-50, 50)}), rt.universe(ctx)
    if fused:  # what the pass fuse-always-until makes of G F p
        return rt.always_until_d(ctx, p, universe).sets[0]
    return rt.always_d(ctx, rt.until_d(ctx, p, universe)).sets[0]


def zo_gfp(system, steps):
    return zonoopt_always(system, steps, system.state_lo, system.state_hi, (P_LO, P_HI))


def query_ms(Z, repeats: int) -> float:
    """One membership query on a fresh copy of Z's matrices (no cached factor system)."""
    return median_ms(lambda: contains(rt.HybridZonotope.from_dense(*Z.dense().values()),
                                      QUERY), repeats)


def zo_sizes(Z) -> tuple[int, int, int]:
    return Z.nGc, Z.nGb, Z.nC


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=80)
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument("--unfused-query", action="store_true")
    args = ap.parse_args()
    system, N, R = double_integrator(), args.steps, args.repeats
    few = max(3, R // 10)
    zo, ours = zonoopt_always(system, N, P_LO, P_HI), ours_gp(system, N)
    t_zo = median_ms(lambda: zonoopt_always(system, N, P_LO, P_HI), R)
    t_ours = median_ms(lambda: ours_gp(system, N), R)
    t_red = median_ms(lambda: reduce_exact(ours_gp(system, N)), max(5, R // 5))
    zo_f, gfp, unfused = zo_gfp(system, N), ours_gfp(system, N), ours_gfp(system, N, False)
    t_zo_f = median_ms(lambda: zo_gfp(system, N), R)
    t_gfp = median_ms(lambda: ours_gfp(system, N), R)
    t_gfp_red = median_ms(lambda: reduce_exact(ours_gfp(system, N)), max(5, R // 5))
    t_unf = median_ms(lambda: ours_gfp(system, N, False), 1)
    gfp_red = reduce_exact(gfp)
    q_gfp = query_ms(gfp_red, few)
    q_zo = median_ms(lambda: zo_f.contains_point(QUERY), few)
    rows = [("zonoopt 2.5 (C++), G p", t_zo, zo_sizes(zo), None),
            ("pyspect-compiler hz, G p", t_ours, ours.sizes(), None),
            ("  + exact reduction", t_red, reduce_exact(ours).sizes(), None),
            ("zonoopt 2.5, G F p (same chain)", t_zo_f, zo_sizes(zo_f), q_zo),
            ("hz, G F p (fused chain)", t_gfp, gfp.sizes(), None),
            ("  + exact reduction", t_gfp_red, gfp_red.sizes(), q_gfp),
            ("hz, G F p unfused (before)", t_unf, unfused.sizes(),
             query_ms(unfused, 1) if args.unfused_query else None)]
    print(f"double integrator, dt = {system.dt}, {N} steps, median of {R} "
          f"(queries: {few}, at {QUERY.tolist()})")
    print(f"{'':34s} {'build [ms]':>10s} {'n_gc':>6s} {'n_gb':>6s} {'n_c':>6s} "
          f"{'query [ms]':>10s}")
    for name, t, (gc, gb, nc), q in rows:
        qs = f"{q:10.2f}" if q is not None else f"{'-':>10s}"
        print(f"{name:34s} {t:10.3f} {gc:6d} {gb:6d} {nc:6d} {qs}")
    print(f"ratio ours / zonoopt, build: G p {t_ours / t_zo:.2f}, G F p {t_gfp / t_zo_f:.2f}; "
          f"G F p query {q_gfp / q_zo:.2f}")
    print(f"G F p answer at {QUERY.tolist()}: ours {contains(gfp_red, QUERY)}, "
          f"zonoopt {bool(zo_f.contains_point(QUERY))}")
    print("paper (pyspect HZ), G p: 559 continuous generators, 478 constraints")


if __name__ == "__main__":
    main()
