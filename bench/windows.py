"""The cost of the sliding window on hz: F[0, m] over a static operand (one shared chain)
and over a temporal one (a chain per start), against the window length m.

    python bench/windows.py [--full]

specs/deadline.spec's system, horizon 30 s, dt = 0.5 (N = 60 steps). Per window length:
realize time (median of 3 runs, each a fresh realization of the generated program; the
front end and code generation are timed apart as `compile`), and the root set's size at
t = 0 (continuous generators, binaries, constraints). `static` is F[0, m] dock;
`temporal` is F[0, m] (dock & G[0, 20] near), whose operand is temporal; `operand` is
that operand alone (dock & G[0, 20] near), so temporal - operand is the sliding window's
own cost.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

from pyspect_compiler import compile_spec
from pyspect_compiler.frontend import parse

SPEC = Path(__file__).resolve().parents[1] / "specs" / "deadline.spec"


def spec_text(m: float) -> str:
    text = SPEC.read_text(encoding="utf-8")
    head = text[:text.index("spec reach_dock")]
    tail = text[text.index("horizon 30;"):]
    return (head + f"spec static = F[0, {m:g}] dock;\n"
            f"spec temporal = F[0, {m:g}] (dock & G[0, 20] near);\n"
            "spec operand = dock & G[0, 20] near;\n" + tail)


def measure(m: float, repeats: int) -> dict[str, tuple]:
    spec_file = parse(spec_text(m))
    out = {}
    for name in ("static", "temporal", "operand"):
        start = time.perf_counter()
        compiled = compile_spec(spec_file, "hz", spec=name)
        compile_s = time.perf_counter() - start
        times, sizes = [], None
        for _ in range(repeats):
            realized = compiled.run()
            times.append(realized.realize_s)
            sizes = realized.results[name].set.sizes()
        out[name] = (compile_s, statistics.median(times), sizes)
    return out


def main() -> None:
    full = "--full" in sys.argv
    lengths = (1, 2.5, 5, 10, 15, 20) if full else (1, 5)
    print(f"{'m (s)':>6} {'steps':>5} | {'static':>9} {'size (gc, gb, c)':>17} |"
          f" {'temporal':>9} {'size (gc, gb, c)':>20} | {'operand':>8} | window's own")
    for m in lengths:
        r = measure(m, repeats=3 if full else 1)
        (_, ts, ss), (_, tt, st), (_, to, _) = r["static"], r["temporal"], r["operand"]
        print(f"{m:>6g} {int(m / 0.5):>5} | {ts:>7.3f} s {str(ss):>17} | {tt:>7.3f} s"
              f" {str(st):>20} | {to:>6.3f} s | {tt - to:6.3f} s")


if __name__ == "__main__":
    main()
