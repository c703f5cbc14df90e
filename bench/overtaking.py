"""The paper's overtaking case study (V.C): ours next to hj_reachability 0.7.

    python bench/overtaking.py                       # paper grid, then pyspect's
    python bench/overtaking.py --grid 101,11,13,31 --no-pyspect-grid   # quick

(in the README's venv: pip install -e '.[test]' installs the peers).

Both solve the reach tube of `(!d & (right | left | switch)) U goal` from
specs/overtaking.spec: kinematic bicycle (L = 2.7, a in [-2, 2], delta in
[-0.3, 0.3]), horizon 15 s, `d` and `goal` moving at 16 m/s, the state box a
constraint, on the same grid with the same spatial scheme, TVD-RK order,
CFL number (0.75) and time samples. The peer gets our formulas written out by
hand (no code of ours): a bicycle `hj.Dynamics` (optimal inputs at box
vertices: tan is monotone and v > 0), and a value postprocessor that applies
min(max(V, C(t)), G(t)) after every step, as ours does.

Each solver runs in a fresh subprocess, so ru_maxrss is that solver's own peak.
Both are built once, as their users run them (our context and program; the
peer's dynamics, settings and postprocessor). A run is a cold call (JIT/XLA
compilation included) followed by at least one and up to --repeats warm calls
(further ones only within --budget seconds); every warm call runs under a
compilation counter and the worker fails if one traced or compiled anything.
The ratio is warm against warm. `agree` is the share of grid points where
the two value functions have the same sign at t = 0.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SPEC = ROOT / "specs" / "overtaking.spec"
PAPER_GRID, PYSPECT_GRID = (201, 11, 13, 31), (201, 15, 13, 51)
HORIZON, CAR_SPEED, CAR_LENGTH = 15.0, 16.0, 40.0
LO, HI = np.array([-50.0, -3.5, -0.5, 10.0]), np.array([350.0, 3.5, 0.5, 30.0])
WHEELBASE, A_BOX, DELTA_BOX = 2.7, (-2.0, 2.0), (-0.3, 0.3)
# pyspect 1.2 on this kind of machine (the design notes of this project), not rerun here
# the TVD-RK order paired with each scheme, as in hj_reachability's presets
# (tests/backends/hj/oracle.py; not imported here: it would load hj_reachability into our process)
INTEGRATOR = {"first": "rk1", "eno2": "rk2", "weno3": "rk3", "weno5": "rk3"}
PYSPECT_REFERENCE = "pyspect 1.2 (published figure, not rerun): 232 s, 2.6 GB"


def timed_runs(run, repeats: int, budget: float) -> dict:
    """A cold run, then one warm run, and more while `repeats` and the time budget allow."""
    from bench.compiles import COUNTER

    start = time.perf_counter()
    value = run()
    cold = time.perf_counter() - start
    warm = []
    while not warm or (len(warm) < repeats and cold + sum(warm) < budget):
        with COUNTER.forbidden("a warm overtaking run"):
            start = time.perf_counter()
            value = run()
            warm.append(time.perf_counter() - start)
    return {"cold_s": cold, "warm_s": warm, "value": value}


# ---------------------------------------------------------------- ours

def ours(grid: tuple, samples: int, accuracy: str, repeats: int, budget: float) -> dict:
    from pyspect_compiler import compile_spec
    from pyspect_compiler.backends.codegen import load_module
    from pyspect_compiler.backends.execute import emit
    from pyspect_compiler.backends.hj import runtime as rt

    start = time.perf_counter()
    options = {"grid": grid, "time_samples": samples, "accuracy": accuracy,
               "integrator": INTEGRATOR[accuracy]}
    compiled = compile_spec(str(SPEC), backend="hj", options=options)
    module = load_module(emit(compiled), "overtaking_program")
    compile_s = time.perf_counter() - start
    ctx = module.CONTEXT()  # one context: warm runs reuse its compiled XLA program
    runs = timed_runs(lambda: rt.realize(ctx, module.program)["task"].values, repeats, budget)
    runs.update(compile_s=compile_s, steps=ctx.substeps * (samples - 1))
    return runs


# ---------------------------------------------------------------- hj_reachability

def peer(grid: tuple, samples: int, accuracy: str, repeats: int, budget: float) -> dict:
    import hj_reachability as hj
    import jax.numpy as jnp

    from tests.backends.hj.oracle import PRESETS

    class Bicycle(hj.Dynamics):
        """x' = v cos(theta), y' = v sin(theta), theta' = v tan(delta) / L, v' = a."""

        def __init__(self) -> None:
            controls = hj.sets.Box(jnp.array([A_BOX[0], DELTA_BOX[0]]),
                                   jnp.array([A_BOX[1], DELTA_BOX[1]]))
            super().__init__("min", "max", controls, hj.sets.Box(jnp.zeros(0), jnp.zeros(0)))

        def __call__(self, state, control, disturbance, time):
            _, _, theta, v = state
            a, delta = control
            return jnp.array([v * jnp.cos(theta), v * jnp.sin(theta),
                              v * jnp.tan(delta) / WHEELBASE, a])

        def optimal_control_and_disturbance(self, state, time, grad_value):
            # p . f is monotone in a (slope p_v) and in delta (slope p_theta v / L): a vertex
            a = jnp.where(grad_value[3] > 0, A_BOX[0], A_BOX[1])
            delta = jnp.where(grad_value[2] * state[3] > 0, DELTA_BOX[0], DELTA_BOX[1])
            return jnp.array([a, delta]), jnp.zeros(0)

        def partial_max_magnitudes(self, state, time, value, grad_value_box):
            _, _, theta, v = state
            steer = max(abs(np.tan(DELTA_BOX[0])), abs(np.tan(DELTA_BOX[1]))) / WHEELBASE
            return jnp.array([jnp.abs(v * jnp.cos(theta)), jnp.abs(v * jnp.sin(theta)),
                              jnp.abs(v) * steer, max(abs(A_BOX[0]), abs(A_BOX[1]))])

    hj_grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(
        hj.sets.Box(LO, HI), grid)
    x, y, theta = (hj_grid.states[..., i] for i in range(3))
    in_box = jnp.max(jnp.abs(hj_grid.states - (LO + HI) / 2) - (HI - LO) / 2, axis=-1)

    def lane(lo: float, hi: float):
        return jnp.abs(y - (lo + hi) / 2) - (hi - lo) / 2

    heading = jnp.abs(theta) - 0.15
    lanes = jnp.minimum(jnp.minimum(jnp.maximum(lane(-3.5, -0.5), heading),
                                    jnp.maximum(lane(0.5, 3.5), heading)), lane(-2.0, 2.0))

    def goal(t):  # x - 16 t > 40 and y < 0
        return jnp.maximum(CAR_LENGTH - (x - CAR_SPEED * t), y)

    def constraint(t):  # not d: x - 16 t < 0 or > 40 or y >= 0; a lane; in the box
        rel = x - CAR_SPEED * t
        not_d = jnp.minimum(jnp.minimum(rel, CAR_LENGTH - rel), -y)
        return jnp.maximum(jnp.maximum(not_d, lanes), in_box)

    def post(t, v):  # hj's time runs 0 .. -T: the real time is T + t
        return jnp.minimum(jnp.maximum(v, constraint(HORIZON + t)), goal(HORIZON + t))

    settings = hj.SolverSettings.with_accuracy(PRESETS[accuracy], value_postprocessor=post)
    times = np.linspace(0.0, -HORIZON, samples)
    dynamics, initial = Bicycle(), goal(HORIZON)

    def run():
        values = hj.solve(settings, dynamics, hj_grid, times, initial, progress_bar=False)
        return np.asarray(values[-1])

    runs = timed_runs(run, repeats, budget)
    runs.update(compile_s=0.0, steps=None)
    return runs


# ---------------------------------------------------------------- driver

def worker(args: argparse.Namespace) -> None:
    """Run one solver in this process; write V at t = 0 and print one JSON line."""
    solve = {"ours": ours, "peer": peer}[args.worker]
    runs = solve(args.grid, args.time_samples, args.accuracy, args.repeats, args.budget)
    np.save(args.out, np.asarray(runs.pop("value")))
    runs["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps(runs))


def launch(which: str, grid: tuple, args: argparse.Namespace, out: Path) -> dict:
    command = [sys.executable, __file__, "--worker", which, "--out", str(out),
               "--grid", ",".join(map(str, grid)), "--time-samples", str(args.time_samples),
               "--accuracy", args.accuracy, "--repeats", str(args.repeats),
               "--budget", str(args.budget)]
    load = os.getloadavg()[0]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"{which} on {grid} failed:\n{done.stderr[-3000:]}")
    result = json.loads(done.stdout.strip().splitlines()[-1])
    result.update(load=(load + os.getloadavg()[0]) / 2, value=np.load(out))
    return result


def realize_time(run: dict) -> tuple[float, str]:
    return statistics.median(run["warm_s"]), f"median of {len(run['warm_s'])} warm"


def row(name: str, grid: tuple, run: dict, ratio: str = "", agree: str = "") -> str:
    realize, how = realize_time(run)
    compile_s = f"{run['compile_s']:.2f}" if name == "ours" else "-"
    return (f"{name:<16}{'x'.join(map(str, grid)):<16}{compile_s:>9}{run['cold_s']:>10.2f}"
            f"{realize:>10.2f}  {how:<26}{ratio:>7}{run['peak_mb']:>9.0f}{agree:>8}"
            f"{run['load']:>6.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=lambda s: tuple(int(v) for v in s.split(",")),
                        default=PAPER_GRID, help="grid for the side-by-side run")
    parser.add_argument("--pyspect-grid", type=lambda s: tuple(int(v) for v in s.split(",")),
                        default=PYSPECT_GRID, help="grid of the ours-only run")
    parser.add_argument("--no-pyspect-grid", action="store_true", help="skip the ours-only run")
    parser.add_argument("--time-samples", type=int, default=31)
    parser.add_argument("--accuracy", default="first", choices=("first", "eno2", "weno3", "weno5"))
    parser.add_argument("--repeats", type=int, default=3, help="warm runs after the warm-up")
    parser.add_argument("--budget", type=float, default=120.0,
                        help="no further warm run once a solver has used this many seconds")
    parser.add_argument("--worker", choices=("ours", "peer"), help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        return worker(args)

    print(f"overtaking, horizon {HORIZON:g} s, {args.time_samples} time samples, "
          f"scheme {args.accuracy}, CFL 0.75; {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        mine = launch("ours", args.grid, args, Path(tmp) / "ours.npy")
        theirs = launch("peer", args.grid, args, Path(tmp) / "peer.npy")
        big = None if args.no_pyspect_grid else launch("ours", args.pyspect_grid, args,
                                                       Path(tmp) / "big.npy")
    agree = float(np.mean((mine["value"] <= 0) == (theirs["value"] <= 0)))
    ratio = realize_time(theirs)[0] / realize_time(mine)[0]  # warm against warm
    cold_ratio = theirs["cold_s"] / mine["cold_s"]
    print(f"ours: {mine['steps']} TVD-RK steps; inside at t=0: ours "
          f"{np.mean(mine['value'] <= 0):.4f}, hj_reachability {np.mean(theirs['value'] <= 0):.4f}")
    print(f"{'solver':<16}{'grid':<16}{'compile':>9}{'cold':>10}{'realize':>10}  {'':<26}"
          f"{'peer/us':>7}{'peak MB':>9}{'agree':>8}{'load':>6}")
    print(row("ours", args.grid, mine, f"{ratio:.2f}x",
              f"{agree:.4f}"))
    print(row("hj_reachability", args.grid, theirs))
    if big is not None:
        goal = "within" if big["peak_mb"] <= 1024 else "OVER"
        print(row("ours", args.pyspect_grid, big) + f"   ({goal} the 1 GB goal)")
        print(f"  {PYSPECT_REFERENCE}")
    print(f"times in s; cold = first run incl. JIT/XLA compile (peer/us cold: {cold_ratio:.2f}x);"
          " realize = warm runs, none of which compiled (checked); load = 1-min load average")


if __name__ == "__main__":
    main()
