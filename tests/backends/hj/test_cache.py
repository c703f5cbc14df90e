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


# Runs the CLI in a fresh process; with "count" first, counts JAX's own cache events
# (jax.monitoring), which needs JAX loaded before the CLI starts.
CLI_IN_A_FRESH_PROCESS = """
import json, sys
from collections import Counter
events = Counter()
if sys.argv[1] == "count":
    import jax.monitoring
    jax.monitoring.register_event_listener(lambda name, **kw: events.update([name]))
from pyspect_compiler.cli import main
code = main(sys.argv[2:])
print(json.dumps({"code": code, "hits": events["/jax/compilation_cache/cache_hits"],
                  "misses": events["/jax/compilation_cache/cache_misses"]}))
"""


def cli_run(cache: Path, mode: str) -> dict:
    spec = Path(__file__).resolve().parents[3] / "specs" / "double_integrator.spec"
    argv = ["run", str(spec), "--backend", "hj", "--spec", "safe", "--set", "hj.grid=21,21",
            "--set", "hj.accuracy=first", "--set", "hj.time_samples=3"]
    env = {**os.environ, "PYSPECT_CACHE_DIR": str(cache)}
    done = subprocess.run([sys.executable, "-c", CLI_IN_A_FRESH_PROCESS, mode, *argv],
                          env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


def test_a_second_cli_run_loads_every_program_from_the_cache(tmp_path):
    """The first run, as the CLI runs (JAX not loaded before it), fills the cache; the
    second compiles nothing: every XLA program is a cache hit."""
    assert cli_run(tmp_path, "plain")["code"] == 0
    assert list((tmp_path / "jax").iterdir())
    second = cli_run(tmp_path, "count")
    assert second["code"] == 0 and second["hits"] > 0 and second["misses"] == 0
