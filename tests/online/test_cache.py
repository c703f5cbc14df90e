"""The cache folder: another process reuses a value; a corrupted file is recomputed."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from pyspect_compiler import Workspace

SCRIPT = """
import json, sys
from pyspect_compiler import Workspace
ws = Workspace(sys.argv[1], backend="hz", cache_dir=sys.argv[2])
result = ws.run()
print(json.dumps({"recomputed": ws.stats.recomputed, "from_disk": ws.stats.from_disk,
                  "sizes": {n: r.sizes() for n, r in result.items()}}))
"""


def run_process(spec, cache) -> dict:
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(spec), str(cache)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def test_a_second_process_reuses_the_values(tmp_path, text):
    spec = tmp_path / "di.spec"
    spec.write_text(text)
    first = run_process(spec, tmp_path / "cache")
    second = run_process(spec, tmp_path / "cache")
    assert first["recomputed"] and not first["from_disk"]
    assert second["recomputed"] == [] and second["from_disk"]
    assert first["sizes"] == second["sizes"]


def test_a_corrupted_file_is_detected_and_recomputed(tmp_path, text):
    cache = tmp_path / "cache"
    fresh = Workspace(text, backend="hj", cache_dir=cache)
    expected = fresh.run()["safe"].tube
    files = sorted(cache.glob("*.val"))
    assert files
    for path in files:  # flip one byte in the middle of every payload
        data = bytearray(path.read_bytes())
        data[len(data) // 2] ^= 0xFF
        path.write_bytes(bytes(data))
    again = Workspace(text, backend="hj", cache_dir=cache)
    result = again.run()["safe"].tube
    assert again.stats.rejected  # found, not trusted
    assert set(again.stats.recomputed) == {str(i.result) for i in again.compiled.ir.instrs()}
    np.testing.assert_array_equal(result, expected)
    # the recomputed values were written back whole: a third workspace reads them
    third = Workspace(text, backend="hj", cache_dir=cache)
    np.testing.assert_array_equal(third.run()["safe"].tube, expected)
    assert third.stats.recomputed == () and not third.stats.rejected
