"""Policies realized once per test session, on small grids."""

import functools

import pytest

from pyspect_compiler.compiler import compile_spec
from pyspect_compiler.synthesis import realize_policy

SMALL = {"specs/double_integrator.spec": {"grid": (41, 41)},
         "specs/disturbed.spec": {"grid": (41, 41)},
         "specs/dubins_reach_avoid.spec": {"grid": (31, 31, 21), "time_samples": 13},
         "specs/overtaking.spec": {"grid": (41, 9, 9, 9), "time_samples": 11}}


@functools.cache
def policy_of(path: str, spec: str, backend: str = "hj"):
    options = SMALL.get(path) if backend == "hj" else None
    return realize_policy(compile_spec(path, backend, options=options), spec)


@pytest.fixture(scope="session")
def policies():
    return policy_of
