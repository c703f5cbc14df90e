"""`pyspect compare FILE --spec NAME --backends hj,hz`: one spec, side by side.

One table (verdict and type, compile and realize time, size) and the share
of hj grid points at t = 0 on which the backends agree; `--plot` overlays
the sets at a few times (paper Fig. 2/3). Agreement uses exact hz polygons
on 2-D systems and exact membership (one LP/MILP a point) on a seeded sample
of grid points otherwise.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from ..backends.execute import run_compiled
from ..diagnostics import CompileError
from ..options import BACKENDS
from .run import add_common, compile_for, report, requested, timings

SAMPLE = 2000  # grid points tested by LP when the system is not 2-D


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "compare", help="realize one spec on several backends, side by side",
        description="Compile and realize one spec on each backend; print one table and the "
                    "fraction of grid points on which the backends agree.")
    add_common(parser)
    parser.add_argument("--backends", default="hj,hz", help="comma-separated (default hj,hz)")
    parser.set_defaults(func=run)


def _backends(text: str) -> list[str]:
    names = [b.strip() for b in text.split(",") if b.strip()]
    bad = [b for b in names if b not in BACKENDS]
    if bad or not names:
        raise CompileError(f"unknown backend(s) {', '.join(bad) or '(none)'}", None,
                           hint=f"--backends takes a comma-separated list of {', '.join(BACKENDS)}")
    return names


def hz_inside(result: Any, points: np.ndarray) -> np.ndarray:
    """Exact hz membership of many points at t = 0."""
    from ..backends.hz.runtime.milp import contains
    from ..backends.hz.runtime.project import inside_polygons, slice_polygons

    if points.shape[1] == 2:
        return inside_polygons(slice_polygons(result.set, (0, 1)), points)
    return np.array([contains(result.set, p) for p in points])


def agreement(hj_result: Any, hz_result: Any) -> tuple[float, int]:
    """(share of hj grid points where both say the same at t=0, points compared)."""
    mesh = np.meshgrid(*[np.asarray(a) for a in hj_result.grid.axes], indexing="ij")
    points = np.stack([m.ravel() for m in mesh], axis=1).astype(float)
    hj_in = (np.asarray(hj_result.at(0.0)) <= 0).ravel()
    if points.shape[1] != 2 and len(points) > SAMPLE:
        pick = np.random.default_rng(0).choice(len(points), SAMPLE, replace=False)
        points, hj_in = points[pick], hj_in[pick]
    return float(np.mean(hz_inside(hz_result, points) == hj_in)), len(points)


def _size(r: dict) -> str:
    if "n_gc" in r:
        return f"{r['n_gc']} gc / {r['n_gb']} gb / {r['n_c']} c"
    return f"{r['fraction']:.4f} of grid" if r["fraction"] is not None else "-"


def run(args: argparse.Namespace) -> int:
    if not args.spec or len(args.spec) != 1:
        raise CompileError("compare takes exactly one --spec NAME", None,
                           hint="e.g. pyspect compare FILE --spec safe --backends hj,hz")
    name = args.spec[0]
    rows, results = [], {}
    for backend in _backends(args.backends):
        compiled, compile_s = compile_for(args, backend)
        requested(compiled, args)  # the one spec must exist
        result = realized = None
        if compiled.verdicts[name].accepted:
            realized = run_compiled(compiled, [name])
            result = results.setdefault(backend, {})[name] = realized.results[name]
        row = report(compiled, name, result, timings(compile_s, realized), args)
        row["at"] = args.at
        rows.append(row)
    agree = None
    if "hj" in results and "hz" in results:
        agree, count = agreement(results["hj"][name], results["hz"][name])
    if args.json:
        print(json.dumps({"spec": name, "backends": rows, "agreement": agree}))
    else:
        print(f"{'backend':8} {'verdict':28} {'compile s':>9} {'realize s':>9}  size")
        for r in rows:
            verdict = r["type"] if r["accepted"] else "rejected"
            print(f"{r['backend']:8} {verdict:28} {r['compile_s']:9.3f} {r['realize_s']:9.3f}"
                  f"  {_size(r)}")
        if agree is not None:
            print(f"agreement at t=0: {agree:.4f} of {count} hj grid points")
        for r in rows:
            if not r["accepted"]:
                print(r["error"])
    if args.plot and results:
        from ..plot import plot_results

        plot_results(results, compiled.spec_file, args.plot, times=args.times,
                     slice_text=args.slice)
    return 0 if all(r["accepted"] for r in rows) else 2
