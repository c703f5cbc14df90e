"""Where the CLI keeps JAX's compilation cache, that it can be turned off, and that a second
run of a spec loads every XLA program from it instead of compiling."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import jax

from pyspect_compiler.backends.hj.cache import cache_dir, enable_compilation_cache


def test_cache_location_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("PYSPECT_CACHE_DIR", str(tmp_path / "mine"))
    assert cache_dir() == tmp_path / "mine"
    monkeypatch.delenv("PYSPECT_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "pyspect-compiler"
    monkeypatch.setenv("PYSPECT_CACHE_DIR", "off")
    assert cache_dir() is None


def test_enabling_points_jax_at_the_cache(monkeypatch, tmp_path):
    before = jax.config.jax_compilation_cache_dir
    monkeypatch.setenv("PYSPECT_CACHE_DIR", str(tmp_path))
    try:
        enable_compilation_cache()
        assert Path(jax.config.jax_compilation_cache_dir) == tmp_path / "jax"
    finally:
        jax.config.update("jax_compilation_cache_dir", before)


# Runs the CLI in a fresh process and counts JAX's own cache events (jax.monitoring).
COUNT_CACHE_EVENTS = """
import json, sys
from collections import Counter
import jax.monitoring
events = Counter()
jax.monitoring.register_event_listener(lambda name, **kw: events.update([name]))
from pyspect_compiler.cli import main
code = main(sys.argv[1:])
print(json.dumps({"code": code, "hits": events["/jax/compilation_cache/cache_hits"],
                  "misses": events["/jax/compilation_cache/cache_misses"]}))
"""


def cli_cache_events(cache: Path) -> dict:
    spec = Path(__file__).resolve().parents[3] / "specs" / "double_integrator.spec"
    argv = ["run", str(spec), "--backend", "hj", "--spec", "safe", "--set", "hj.grid=21,21",
            "--set", "hj.accuracy=first", "--set", "hj.time_samples=3"]
    env = {**os.environ, "PYSPECT_CACHE_DIR": str(cache)}
    done = subprocess.run([sys.executable, "-c", COUNT_CACHE_EVENTS, *argv], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


def test_a_second_cli_run_loads_every_program_from_the_cache(tmp_path):
    first = cli_cache_events(tmp_path)
    second = cli_cache_events(tmp_path)
    assert first["code"] == second["code"] == 0
    assert first["hits"] == 0 and first["misses"] > 0  # compiled, and written to the cache
    assert second == {"code": 0, "hits": first["misses"], "misses": 0}  # nothing compiled
