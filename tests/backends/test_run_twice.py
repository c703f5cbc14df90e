"""`compiled.run()` a second time neither retraces nor XLA-compiles, and gives the same set."""

from __future__ import annotations

import numpy as np

from pyspect_compiler import compile_spec
from pyspect_compiler.backends.xla_count import start_counting, xla_compilations

SPEC = "specs/double_integrator.spec"


def test_second_run_compiles_nothing_and_agrees():
    compiled = compile_spec(SPEC, "hj", spec="safe", options={"grid": [21, 21],
                                                              "time_samples": 5})
    start_counting()
    first = compiled.run()
    count = xla_compilations()
    second = compiled.run()
    assert xla_compilations() == count
    assert second.backend_setup_s < first.backend_setup_s
    np.testing.assert_array_equal(first["safe"].tube, second["safe"].tube)


def test_hz_run_twice_agrees():
    compiled = compile_spec(SPEC, "hz", spec="safe", options={"dt": 2.0})
    first, second = compiled.run(), compiled.run()
    assert first["safe"].sizes() == second["safe"].sizes()
    assert first["safe"].contains({"x": 0, "v": 0}) == second["safe"].contains({"x": 0, "v": 0})
