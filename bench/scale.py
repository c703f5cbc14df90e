"""hj on 1, 2 and 4 devices: time, memory per device, and the pre-flight estimate beside it.

    python bench/scale.py                      # Bicycle5D-like 61×46×31×7×11 and overtaking
    python bench/scale.py --small              # the same cases on coarse grids (a quick look)
    python bench/scale.py --cases overtaking --devices 1,4

Every run is a fresh process with XLA_FLAGS forcing 4 CPU devices (a GPU
machine: the real ones), so its peak resident memory is its own. Per run:

- cold: building the context, tracing, XLA compilation and the first solve;
- warm: the same compiled program solved again (checked: no compilation in it);
- XLA MB/device: XLA's buffer assignment for one device of the split program
  (arguments + outputs + temporaries), the memory each device holds at its peak;
- estimate MB/device: `run`'s pre-flight figure (backends/resources.py);
- RSS MB: the whole process (all forced CPU devices share it, plus JAX itself);
- max |ΔV| and sign changes against the 1-device values.

Forced CPU devices share this machine's cores, so time does not scale here:
the point on CPU is that memory per device falls close to 1/N and the values
stay the same.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

CASES = {
    "bicycle5d": ("bench/specs/bicycle5d.spec", "reach_avoid", []),
    "overtaking": ("specs/overtaking.spec", "task", []),
}
SMALL = {
    "bicycle5d": ["hj.grid=31,24,16,5,7"],
    "overtaking": ["hj.grid=101,11,13,16", "hj.time_samples=16"],
}

CHILD = r"""
import json, resource, sys, time
import numpy as np
import jax
from jax import monitoring
from pyspect_compiler import compile_spec
from pyspect_compiler.backends.base import get_backend
from pyspect_compiler.backends.codegen import load_module
from pyspect_compiler.backends.execute import emit
from pyspect_compiler.frontend import parse_file
from pyspect_compiler.frontend.overrides import apply_overrides

path, spec, out, overrides = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
compiles = []
monitoring.register_event_duration_secs_listener(
    lambda event, seconds, **kw: compiles.append(event)
    if event == "/jax/core/compile/backend_compile_duration" else None)
compiled = compile_spec(apply_overrides(parse_file(path), overrides), "hj")
estimate = get_backend("hj").preflight(compiled, [spec])
module = load_module(emit(compiled, [spec]))
start = time.perf_counter()
ctx = module.CONTEXT()
result = module.rt.realize(ctx, module.program)[spec]
cold = time.perf_counter() - start
before = len(compiles)
start = time.perf_counter()
module.rt.realize(ctx, module.program)
warm = time.perf_counter() - start
assert len(compiles) == before, "the warm run compiled"
(program,) = ctx._compiled.values()
m = program.memory_analysis()
xla = (m.argument_size_in_bytes + m.output_size_in_bytes + m.temp_size_in_bytes
       - m.alias_size_in_bytes)
np.save(out, result.values)
print(json.dumps({"devices": ctx.layout.count, "axis": ctx.layout.axis_name,
                  "platform": jax.devices()[0].platform, "cold_s": cold, "warm_s": warm,
                  "xla_compile_s": ctx.xla_compile_s, "xla_mb_per_device": xla / 1e6,
                  "estimate_mb_per_device": estimate.per_device / 1e6,
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "points": ctx.grid.size, "fraction": result.fraction()}))
"""


def run_one(path: str, spec: str, overrides: list[str], devices: int, out: Path) -> dict:
    env = dict(os.environ, PYSPECT_CACHE_DIR="off")
    env.setdefault("XLA_FLAGS", "--xla_force_host_platform_device_count=4")
    command = [sys.executable, "-c", CHILD, path, spec, str(out), *overrides,
               f"hj.devices={devices}"]
    done = subprocess.run(command, cwd=REPO, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{path} on {devices} devices failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--devices", default="1,2,4")
    parser.add_argument("--small", action="store_true", help="coarse grids, for a quick look")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON too")
    args = parser.parse_args()
    import numpy as np

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for case in args.cases.split(","):
            path, spec, overrides = CASES[case]
            overrides = overrides + (SMALL[case] if args.small else [])
            first = None
            for devices in map(int, args.devices.split(",")):
                out = Path(tmp) / f"{case}_{devices}.npy"
                row = {"case": case, **run_one(path, spec, overrides, devices, out)}
                values = np.load(out)
                first = values if first is None else first
                off = np.abs(first) > np.max(np.abs(values - first))
                row["max_dv"] = float(np.max(np.abs(values - first)))
                row["sign_changes"] = int(np.sum((values[off] <= 0) != (first[off] <= 0)))
                rows.append(row)
                print_row(row, len(rows) == 1)
    if args.json:
        print(json.dumps(rows))


def print_row(r: dict, header: bool) -> None:
    if header:
        print("| case | points | devices | split | cold s | warm s | XLA MB/device |"
              " estimate MB/device | RSS MB | max abs dV | sign changes |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
    print(f"| {r['case']} | {r['points']:,} | {r['devices']} ({r['platform']}) | {r['axis']} |"
          f" {r['cold_s']:.1f} | {r['warm_s']:.1f} | {r['xla_mb_per_device']:.0f} |"
          f" {r['estimate_mb_per_device']:.0f} | {r['rss_mb']:.0f} | {r['max_dv']:.2g} |"
          f" {r['sign_changes']} |", flush=True)


if __name__ == "__main__":
    main()
