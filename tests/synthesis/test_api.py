"""The Python API: result.policy(), compiled.policy(), compiled.simulate()."""

import numpy as np
import pytest

from pyspect_compiler import CompileError
from pyspect_compiler.compiler import compile_spec
from pyspect_compiler.synthesis import Policy

DI = "specs/double_integrator.spec"


@pytest.fixture(scope="module")
def compiled():
    return compile_spec(DI, "hz", spec="safe")


def test_result_policy_is_the_compiled_policy(compiled):
    policy = compiled.run()["safe"].policy()
    assert isinstance(policy, Policy) and policy is compiled.policy("safe")
    u, mode = policy(0.0, np.array([45.0, 3.0]))
    # brakes, keeps G p; the clock says when the mode was entered (used by windows only)
    assert u.shape == (1,) and u[0] < 0 and mode == (policy.machine.start, 0.0)
    us, (modes, since) = policy(0.0, np.array([[45.0, 3.0], [-45.0, -3.0]]))
    assert us.shape == (2, 1) and us[1, 0] > 0 and modes.tolist() == [mode[0]] * 2
    assert since.tolist() == [0.0, 0.0]


def test_the_only_spec_and_its_name_are_one_policy(compiled):
    """compiled has one spec: policy() is policy("safe"), realized once; a bad size is
    refused even when the policy is kept."""
    assert compiled.policy() is compiled.policy("safe")
    with pytest.raises(CompileError, match="max_memory: expected a size like 2G"):
        compiled.policy(max_memory="lots")


def test_simulate_mirrors_the_cli(compiled):
    sim = compiled.simulate("safe", samples=4, seed=1)
    assert sim.summary()["trajectories"] == 4 and sim.failures == 0 and sim.satisfied.all()
    one = compiled.simulate("safe", start={"x": 0.0, "v": 0.0})
    assert one.z.shape == (1, 81, 2) and one.satisfied[0]
    with pytest.raises(ValueError, match="exactly one of start= and samples="):
        compiled.simulate("safe")


def test_a_result_realized_elsewhere_has_no_policy(compiled):
    from pyspect_compiler.backends.codegen import load_module
    from pyspect_compiler.backends.execute import emit

    module = load_module(emit(compiled, ["safe"]))
    result = module.realize()["safe"]
    with pytest.raises(ValueError, match="did not come from compiled.run"):
        result.policy()
