"""Workspace: realize only what an edit changed; runs without compiling when nothing did."""

from __future__ import annotations

import numpy as np

from pyspect_compiler import Workspace, compile_spec

from .conftest import spec_text


def downstream(compiled, changed_names: set[str]) -> set[str]:
    """Values that depend (transitively) on the named ones, those included."""
    out: set[str] = set()
    for instr in compiled.ir.instrs():
        if instr.result.name in changed_names or any(f"%{o.name}" in out
                                                     for o in instr.operands):
            out.add(str(instr.result))
    return out


def names_of(compiled, op_names: set[str]) -> set[str]:
    return {str(i.result) for i in compiled.ir.instrs() if i.op in op_names}


def test_second_run_compiles_nothing_and_agrees(text):
    ws = Workspace(text, backend="hj")
    first = ws.run()
    assert set(ws.stats.recomputed) == {str(i.result) for i in ws.compiled.ir.instrs()}
    second = ws.run()
    assert ws.stats.compilations == 0 and ws.stats.recomputed == ()
    for name in first:
        np.testing.assert_array_equal(first[name].tube, second[name].tube)


def test_editing_one_spec_recomputes_only_its_values(text):
    ws = Workspace(text, backend="hj")
    ws.run()
    before = ws.run()["safe"]
    edited = text.replace("spec reach = p U q;", "spec reach = p U (q & x in [-2, 2]);")
    after = ws.update(edited)
    safe_cone = {str(i.result) for i in ws.compiled.ir.cone(ws.compiled.ir.block("safe").root)}
    assert ws.stats.recomputed and not set(ws.stats.recomputed) & safe_cone
    np.testing.assert_array_equal(before.tube, after["safe"].tube)


def test_editing_a_prop_recomputes_exactly_its_downstream_values(text):
    ws = Workspace(text, backend="hz")
    ws.run()
    ws.update(text.replace("prop q = v in [-1, 1];", "prop q = v in [-1, 2];"))
    expected = downstream(ws.compiled, {"q"})
    assert expected >= {"%q"} and set(ws.stats.recomputed) == expected


def test_a_comment_edit_recomputes_nothing(text):
    ws = Workspace(text, backend="hj")
    ws.run()
    ws.update("// a new first line\n" + text.replace("// a comment", "// another comment"))
    assert ws.stats.recomputed == () and ws.stats.compilations == 0


def test_a_numerics_option_recomputes_the_dynamic_ops_only(text):
    ws = Workspace(text, backend="hj")
    ws.run()
    ws.update(spec_text(accuracy="eno2"))
    assert set(ws.stats.recomputed) == names_of(ws.compiled, {"reach", "rci"})


def test_set_param_equals_the_const_and_compiles_nothing(text):
    ws = Workspace(text, backend="hj")
    full = ws.run()["reach"]
    changed = ws.set(a_max=0.8)["reach"]
    assert ws.stats.compilations == 0
    const = compile_spec(spec_text("const a_max = 0.8;"), "hj").run()["reach"]
    np.testing.assert_array_equal(changed.tube <= 0, const.tube <= 0)
    np.testing.assert_allclose(changed.tube, const.tube, atol=1e-4)
    assert changed.fraction() < full.fraction()  # less control authority: a smaller set


def test_set_param_on_hz_equals_the_const(text):
    ws = Workspace(text, backend="hz")
    ws.run()
    changed = ws.set(a_max=0.5)["reach"]
    const = compile_spec(spec_text("const a_max = 0.5;"), "hz").run()["reach"]
    points = np.array([[x, v] for x in np.linspace(-9, 9, 7) for v in np.linspace(-3, 3, 7)])
    np.testing.assert_array_equal(changed.inside(points), const.inside(points))
    assert "%p" in ws.stats.reused  # the prop does not depend on a_max
