"""Shared pytest configuration.

Golden files (tests/golden/...) are compared, never silently rewritten: pass
`--regen-golden` (or set PYSPECT_REGEN_GOLDEN=1) to rewrite them after a
deliberate change, then review the diff.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent

# The CLI keeps JAX's compilation cache on disk; tests leave the user's cache alone.
os.environ.setdefault("PYSPECT_CACHE_DIR", "off")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--regen-golden", action="store_true", default=False,
                     help="rewrite golden files instead of comparing against them")


@pytest.fixture
def regen_golden(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--regen-golden")
                or os.environ.get("PYSPECT_REGEN_GOLDEN") == "1")


@pytest.fixture
def repo_root() -> Path:
    return REPO
