"""Compile-time benchmark: a generated spec through parse, passes and type check.

    python bench/compile.py [--sizes 1000,2000,5000,10000] [--backend hj] [--shape balanced]

The spec has N temporal/boolean operator nodes over 50 props (boxes and
halfspaces), combined as a balanced tree (`balanced`) or as a left-deep
chain `a & b & c ...` (`chain`, the front end's worst case for depth). The
table gives the time of each phase and the growth against the first size:
linear passes keep `per node` flat (ratio ~1).
"""

from __future__ import annotations

import argparse
import random
import sys
import time

from pyspect_compiler.backends.base import get_backend, typing_context
from pyspect_compiler.frontend import parse
from pyspect_compiler.frontend.overrides import backend_options
from pyspect_compiler.ir.build import build_program
from pyspect_compiler.ir.checker import check
from pyspect_compiler.passes import default_pipeline, run_pipeline

HEADER = """system s {
  state x in [-10, 10];
  state v in [-10, 10];
  input u in [-1, 1];
  x' = v;
  v' = u;
}
"""
N_PROPS = 50


def generate(nodes: int, shape: str, seed: int = 0) -> str:
    """Spec text with exactly `nodes` operator nodes in one formula."""
    rng = random.Random(seed)
    props = "".join(f"prop p{k} = x in [{k % 10 - 10}, {k % 10}] & v - x <= {k};\n"
                    for k in range(N_PROPS))
    atoms: list[tuple[str, int]] = []
    count = 0
    while count < nodes:
        a, b = (f"p{rng.randrange(N_PROPS)}" for _ in range(2))
        kind = rng.randrange(4)
        term, size = [(f"G {a}", 1), (f"F {a}", 1), (f"({a} U {b})", 1), (f"G F {a}", 2)][kind]
        if count + size + (1 if atoms else 0) > nodes:
            term, size = a, 0
        atoms.append((term, size))
        count += size + (1 if len(atoms) > 1 else 0)
    terms = [t for t, _ in atoms]
    formula = " & ".join(terms) if shape == "chain" else _balanced(terms, rng)
    return HEADER + props + f"spec big = {formula};\nhorizon 10;\n"


def _balanced(terms: list[str], rng: random.Random) -> str:
    while len(terms) > 1:
        nxt = [f"({terms[i]} {rng.choice('&|')} {terms[i + 1]})"
               for i in range(0, len(terms) - 1, 2)]
        if len(terms) % 2:
            nxt.append(terms[-1])
        terms = nxt
    return terms[0]


def measure(text: str, backend: str) -> tuple[float, float, float, int]:
    t0 = time.perf_counter()
    spec_file = parse(text)
    t1 = time.perf_counter()
    impl = get_backend(backend)
    logic = spec_file.logic or impl.default_logic
    lowered = run_pipeline(build_program(spec_file, backend, logic), default_pipeline(logic))
    t2 = time.perf_counter()
    ctx = typing_context(impl, backend_options(spec_file, backend), spec_file.system)
    check(lowered, ctx)
    t3 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2, len(lowered)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,2000,5000,10000")
    ap.add_argument("--backend", default="hj", choices=("hj", "hz"))
    ap.add_argument("--shape", default="balanced", choices=("balanced", "chain"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))  # for the front end's chains
    sizes = [int(s) for s in args.sizes.split(",")]
    print(f"backend {args.backend}, shape {args.shape}, best of {args.repeat}")
    print(f"{'nodes':>7} {'instrs':>7} {'parse s':>9} {'passes s':>9} {'check s':>9}"
          f" {'total s':>9} {'us/node':>8} {'vs first':>8}")
    first = None
    for n in sizes:
        text = generate(n, args.shape)
        runs = [measure(text, args.backend) for _ in range(args.repeat)]
        parse_s, passes_s, check_s, instrs = min(runs, key=lambda r: sum(r[:3]))
        total = parse_s + passes_s + check_s
        per_node = total / n
        first = first or per_node
        print(f"{n:>7} {instrs:>7} {parse_s:>9.3f} {passes_s:>9.3f} {check_s:>9.3f}"
              f" {total:>9.3f} {per_node * 1e6:>8.1f} {per_node / first:>8.2f}")


if __name__ == "__main__":
    main()
