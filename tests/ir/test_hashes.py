"""Content hashes: an edit changes exactly the hashes downstream of what it touched."""

from __future__ import annotations

import subprocess
import sys

from pyspect_compiler import compile_spec

TWO_SPECS = """
system s {{ state x in [-10, 10]; state v in [-2, 2]; input u in [-1, 1]; x' = v; v' = u; }}
prop p = x in [-5, 5];   // the first prop
prop q = v in [{q_lo}, 1];
spec a = G p;
spec b = p U q;
horizon 2;
backend hj {{ grid = [11, 11]; accuracy = {accuracy}; }}
"""


def hashes(q_lo="-1", accuracy="weno5", comment="") -> dict[str, tuple[str, str]]:
    """Value name -> (op, hash)."""
    text = TWO_SPECS.format(q_lo=q_lo, accuracy=accuracy).replace("the first prop", comment
                                                                   or "the first prop")
    compiled = compile_spec(text, "hj")
    defs = compiled.ir.defs
    return {v.name: (defs[v].op, h) for v, h in compiled.hashes.items()}


def changed(a: dict, b: dict) -> set[str]:
    assert a.keys() == b.keys()
    return {n for n in a if a[n][1] != b[n][1]}


def test_comment_edit_changes_no_hash():
    assert changed(hashes(), hashes(comment="a different comment, longer")) == set()


def test_prop_edit_changes_exactly_its_downstream_values():
    before, after = hashes(), hashes(q_lo="-0.5")
    box_q = next(n for n, (op, _) in before.items() if op == "box" and n == "q")
    reach = next(n for n, (op, _) in before.items() if op == "reach")
    assert changed(before, after) == {box_q, reach}  # G p and its box keep their hashes


def test_numerics_option_changes_the_dynamic_ops_only():
    before, after = hashes(), hashes(accuracy="eno2")
    dynamic = {n for n, (op, _) in before.items() if op in ("reach", "rci")}
    assert dynamic and changed(before, after) == dynamic


def test_grid_changes_static_values_too():
    compiled = compile_spec(TWO_SPECS.format(q_lo="-1", accuracy="weno5"), "hj")
    other = compile_spec(TWO_SPECS.format(q_lo="-1", accuracy="weno5"), "hj",
                         options={"grid": [13, 13]})
    assert set(compiled.hashes.values()).isdisjoint(other.hashes.values())


def test_same_ir_on_two_backends_hashes_apart():
    text = TWO_SPECS.format(q_lo="-1", accuracy="weno5")
    hj = compile_spec(text, "hj").hashes
    hz = compile_spec(text, "hz").hashes
    assert set(hj.values()).isdisjoint(hz.values())


def test_ir_hashes_flag_prints_each_instruction_hash(tmp_path):
    path = tmp_path / "two.spec"
    path.write_text(TWO_SPECS.format(q_lo="-1", accuracy="weno5"))
    out = subprocess.run([sys.executable, "-m", "pyspect_compiler.cli", "ir", str(path),
                          "--hashes"], capture_output=True, text=True, check=True).stdout
    compiled = compile_spec(str(path), "hj")
    for value, digest in compiled.hashes.items():
        line = next(ln for ln in out.splitlines() if ln.strip().startswith(f"%{value.name} "))
        assert line.endswith(f"// {digest}")


def test_the_state_box_enters_static_hashes():
    text = TWO_SPECS.format(q_lo="-1", accuracy="weno5")
    wider = text.replace("state x in [-10, 10]", "state x in [-12, 10]")
    assert set(hashes_of(text)).isdisjoint(hashes_of(wider))


def hashes_of(text: str) -> list[str]:
    return list(compile_spec(text, "hz").hashes.values())
