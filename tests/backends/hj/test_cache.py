"""Where the CLI keeps JAX's compilation cache, and that it can be turned off."""

from __future__ import annotations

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
