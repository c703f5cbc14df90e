"""fuse-always-until: hz computes G (C U T) with static T and C as one op, always_until_d,
which `pyspect ir --stage checked` shows; the runtime only realizes it."""

from pathlib import Path

import numpy as np
from ir.spec_helpers import compile_formulas

from pyspect_compiler import compile_spec
from pyspect_compiler.backends.base import get_backend
from pyspect_compiler.ir.typing import Unsupported

DI = str(Path(__file__).resolve().parents[2] / "specs" / "double_integrator.spec")


def _ops(program, spec):
    return [i.op for i in program.cone(program.block(spec).root)]


def test_hz_checked_ir_shows_the_chain_and_lowered_does_not():
    compiled = compile_spec(DI, backend="hz")
    assert _ops(compiled.ir, "recur") == ["box", "universe", "always_until_d"]
    assert _ops(compiled.stages["lowered"], "recur")[-2:] == ["until_d", "always_d"]
    root = compiled.ir.block("recur").root
    assert str(root.type) == "set<exact, temporal>" and compiled.accepted["recur"][0]


def test_not_fused_without_tubes_nor_over_temporal_operands():
    no_tubes = compile_spec(DI, backend="hz", options={"tubes": False})
    assert "always_until_d" not in _ops(no_tubes.ir, "recur")
    assert not no_tubes.accepted["recur"][0]  # the paper's verdict, unchanged
    compiled = compile_formulas(backend="hz", s="G ((F q) U p)")
    assert "always_until_d" not in [i.op for i in compiled.ir.instrs()]


def test_a_shared_until_stays_for_its_other_reader():
    compiled = compile_formulas(backend="hz", f="F p", gf="G F p")
    assert _ops(compiled.ir, "f")[-1] == "until_d"
    assert _ops(compiled.ir, "gf")[-1] == "always_until_d"


def test_hj_declares_the_chain_unsupported():
    reason = get_backend("hj").capabilities({})["always_until_d"]
    assert isinstance(reason, Unsupported)
    assert reason.reason == ("HJ solves continuous-time problems; always_until_d is a"
                             " discrete-time op (logic ltl): use the hz backend")


def test_the_fused_program_realizes_the_exact_set():
    result = compile_spec(DI, backend="hz", spec="recur").run()
    assert "= rt.always_until_d(ctx, v_p, v_" in result.source
    assert "rt.always_d(" not in result.source and "rt.until_d(" not in result.source
    assert result.sizes()[1] == 0  # a plain Pre chain: no binaries
    assert result.contains(np.array([0.0, 0.0])) and not result.contains(np.array([95.0, 9.0]))
