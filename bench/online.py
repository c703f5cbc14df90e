"""Online updates (README: "Online updates"): a Workspace against the warm solve it avoids.

    python bench/online.py                      # double integrator 91x91 WENO5, overtaking
    python bench/online.py --quick              # small grids, a smoke test

Per case: the warm solve (the generated program's compiled XLA program run
again on its own context: what one solve costs once everything is built),
then one Workspace through a cold run(), a second run() with nothing changed,
a `param` change (set), a one-spec edit that changes dynamic values, and an
edit that changes nothing dynamic (a new static spec; a comment). Each row
gives the seconds, the XLA compilations counted in that call (JAX's compile
event, backends/xla_count.py) and the ratio to the warm solve. Goals: second
run() and a param change within 1.2x the warm solve, the latter with 0
compilations; an edit that changes nothing dynamic under 0.1 s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from pyspect_compiler import Workspace, compile_spec  # noqa: E402
from pyspect_compiler.backends.codegen import load_module  # noqa: E402
from pyspect_compiler.backends.execute import emit  # noqa: E402
from pyspect_compiler.backends.xla_count import start_counting, xla_compilations  # noqa: E402


def double_integrator(grid: str) -> dict:
    text = (ROOT / "specs" / "double_integrator.spec").read_text()
    text = text.replace("const a_max = 1.0;", "param a_max = 1.0;")
    text = text.replace("grid = [91, 91]", f"grid = [{grid}]")
    return {"name": f"double integrator {grid.replace(',', 'x')} WENO5 (G p, G F p)",
            "text": text, "set": {"a_max": 0.8},
            "edit": ("spec recur = G F p;", "spec recur = G F (p & v in [-8, 8]);"),
            "static": ("horizon 40;", "spec slow = p & v in [-1, 1];\nhorizon 40;")}


def overtaking(grid: str) -> dict:
    text = (ROOT / "specs" / "overtaking.spec").read_text()
    text = text.replace("grid = [201, 11, 13, 31]", f"grid = [{grid}]")
    return {"name": f"overtaking {grid.replace(',', 'x')} first order (task)",
            "text": text, "set": {"v_slow": 18.0},
            "edit": ("spec task = (!d & (right | left | switch)) U goal;",
                     "spec task = (!d & (right | left | switch)) U goal;\n"
                     "spec task2 = (!d & (right | left)) U goal;"),
            "static": ("horizon 15;", "spec lanes = right | left;\nhorizon 15;")}


def warm_solve(text: str) -> float:
    """The generated program's warm realize: compiled once, then run again (best of 2)."""
    module = load_module(emit(compile_spec(text, "hj")))
    ctx = module.CONTEXT(None)
    module.rt.realize(ctx, module.program)
    times = []
    for _ in range(2):
        start = time.perf_counter()
        module.rt.realize(ctx, module.program)
        times.append(time.perf_counter() - start)
    return min(times)


def measure(case: dict) -> list[tuple[str, float, int, int]]:
    """(step, seconds, compilations, values recomputed) for each Workspace call."""
    ws = Workspace(case["text"], backend="hj")
    rows = []

    def step(label: str, call) -> None:
        before = xla_compilations()
        start = time.perf_counter()
        call()
        seconds = time.perf_counter() - start
        assert ws.stats.compilations == xla_compilations() - before
        rows.append((label, seconds, ws.stats.compilations, len(ws.stats.recomputed)))

    text = case["text"]
    step("cold run()", ws.run)
    step("second run()", ws.run)
    step(f"set({', '.join(f'{k}={v}' for k, v in case['set'].items())})",
         lambda: ws.set(**case["set"]))
    old, new = case["edit"]
    step("one-spec edit (dynamic)", lambda: ws.update(text.replace(old, new)))
    old, new = case["static"]
    step("edit, nothing dynamic: a static spec",
         lambda: ws.update(text.replace(case["edit"][0], case["edit"][1]).replace(old, new)))
    step("edit, nothing dynamic: a comment",
         lambda: ws.update("// edited\n" + text.replace(case["edit"][0], case["edit"][1])
                           .replace(old, new)))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small grids")
    parser.add_argument("--case", choices=("double_integrator", "overtaking"),
                        help="only this case")
    parser.add_argument("--overtaking-grid", default="201,11,13,31", metavar="N,N,N,N",
                        help="the overtaking grid (default the paper's)")
    args = parser.parse_args()
    start_counting()
    cases = ([double_integrator("31,31"), overtaking("51,11,13,21")] if args.quick
             else [double_integrator("91,91"), overtaking(args.overtaking_grid)])
    if args.case:
        cases = [c for c, name in zip(cases, ("double_integrator", "overtaking"), strict=True)
                 if name == args.case]
    for case in cases:
        warm = warm_solve(case["text"])
        print(f"\n{case['name']}: warm solve {warm:.3f} s")
        print(f"  {'step':40s} {'seconds':>8s} {'x warm':>7s} {'XLA':>4s} {'recomputed':>10s}")
        for label, seconds, compiles, recomputed in measure(case):
            print(f"  {label:40s} {seconds:8.3f} {seconds / warm:7.2f} {compiles:4d} "
                  f"{recomputed:10d}")


if __name__ == "__main__":
    main()
