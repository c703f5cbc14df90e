"""One registration per (backend, op): its direction and the runtime function that realizes
it. The capability table and the generated calls derive from it; these tests tie it to the
runtimes and to the reasons the checker shows for every op a backend lacks."""

import inspect
import subprocess
import sys

import pytest

from pyspect_compiler.backends.base import BACKEND_NAMES, get_backend
from pyspect_compiler.ir.attrs import KINDS
from pyspect_compiler.ir.ops import OPS
from pyspect_compiler.ir.typing import Unsupported

RUNTIMES = {"hj": "pyspect_compiler.backends.hj.runtime",
            "hz": "pyspect_compiler.backends.hz.runtime"}


@pytest.mark.parametrize("name", BACKEND_NAMES)
def test_every_registered_op_has_a_runtime_function_that_takes_its_call(name):
    runtime = pytest.importorskip(RUNTIMES[name])
    for op, rule in get_backend(name).registry.rules.items():
        fn = getattr(runtime, rule.function, None)
        assert callable(fn), f"{name}: rt.{rule.function} (for {op}) is missing"
        opdef = OPS[op]
        operands = ["v"] * (2 if opdef.nary else len(opdef.operands))
        positional = [key for key, kind in opdef.attrs if not KINDS[kind].keyword]
        keywords = {key: None for key, kind in opdef.attrs if KINDS[kind].keyword}
        # the very call codegen emits: rt.fn(ctx, operands..., attributes...)
        inspect.signature(fn).bind("ctx", *operands, *positional, **keywords)


@pytest.mark.parametrize("name", BACKEND_NAMES)
def test_every_op_without_a_rule_is_declared_unsupported_with_a_reason(name):
    registry = get_backend(name).registry
    for op in OPS:
        if op not in registry.rules:
            assert registry.reason(op), f"{name} neither realizes {op} nor says why"


@pytest.mark.parametrize(("name", "op", "reason"), [
    ("hj", "pre", "HJ solves continuous-time problems; pre is a discrete-time op (logic ltl):"
                  " use the hz backend"),
    ("hj", "tl.next", "X (next) is not in ltl_ct, hj's logic: hj has no pre (use the hz backend)"),
    ("hz", "rci", "hz works in discrete time; rci is a continuous-time op (logic ltl_ct): use the"
                  " hj backend, or logic ltl"),
])
def test_the_checker_shows_the_declared_reason(name, op, reason):
    direction = get_backend(name).capabilities({})[op]
    assert isinstance(direction, Unsupported) and direction.reason == reason


def test_registrations_import_neither_jax_nor_scipy():
    code = ("import sys\n"
            "import pyspect_compiler.backends.hj.capabilities\n"
            "import pyspect_compiler.backends.hz.capabilities\n"
            "print(sorted(m for m in ('jax', 'scipy') if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_generated_calls_come_from_the_registration():
    calls = get_backend("hz").registry.calls()
    assert calls["always_d"] == "always_d" and "reach" not in calls
    assert set(get_backend("hj").registry.calls()) == {
        "box", "halfspace", "level", "universe", "empty", "complement", "intersect", "union",
        "reach", "rci", "until_for", "always_for", "pre_for"}


def test_option_choices_come_from_the_schema_and_every_one_is_implemented():
    from pyspect_compiler.backends.hz.capabilities import REDUCTIONS
    from pyspect_compiler.options import SCHEMA

    assert tuple(REDUCTIONS) == SCHEMA["hz"]["reduction"].choices
    hz = pytest.importorskip("pyspect_compiler.backends.hz.runtime.context")
    assert SCHEMA["hz"]["reduction"].choices == hz.REDUCTIONS
    schemes = pytest.importorskip("pyspect_compiler.backends.hj.runtime.schemes")
    integrators = pytest.importorskip("pyspect_compiler.backends.hj.runtime.integrators")
    assert set(schemes.GHOSTS) == set(SCHEMA["hj"]["accuracy"].choices)
    assert all(callable(integrators.tvd_rk(c)) for c in SCHEMA["hj"]["integrator"].choices)
