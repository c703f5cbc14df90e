"""`pyspect ir` and `pyspect check --backend` (the issue's done-when)."""

import json
from pathlib import Path

from pyspect_compiler.cli import main

REPO = Path(__file__).resolve().parents[2]
DI = str(REPO / "specs" / "double_integrator.spec")


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_ir_prints_the_checked_program(capsys):
    code, out, _ = run(capsys, "ir", DI, "--backend", "hz", "--stage", "checked")
    assert code == 0
    assert out == (REPO / "tests/golden/ir/double_integrator.hz.checked.ir").read_text()
    assert "%0 = always_d %p : set<exact, temporal>" in out


def test_ir_one_spec_and_custom_passes(capsys):
    code, out, _ = run(capsys, "ir", DI, "--spec", "safe", "--stage", "lowered",
                       "--passes", "nnf,lower-ltl-ct")
    assert code == 0
    assert out == ("spec @safe logic=ltl_ct backend=hj {\n"
                   "  %p = prop x in [-50, 50] : set<exact, static>\n"
                   "  %0 = rci %p : set<exact, temporal>\n  return %0\n}\n")


def test_ir_unknown_pass_is_a_diagnostic(capsys):
    code, _, err = run(capsys, "ir", DI, "--passes", "nnf,inline")
    assert code == 2 and "unknown pass `inline`" in err


def test_ir_json_and_dot(capsys):
    code, out, _ = run(capsys, "ir", DI, "--backend", "hz", "--format", "json")
    data = json.loads(out)
    assert code == 0 and [s["name"] for s in data["specs"]] == ["safe", "recur"]
    assert data["specs"][0]["instrs"][0] == {
        "value": "%p", "op": "box", "operands": [], "attrs": {"bounds": {"x": [-50.0, 50.0]}},
        "type": "set<exact, static>", "approx": "exact", "kind": "static", "varying": False,
        "location": f"{DI}:15:10"}
    code, out, _ = run(capsys, "ir", DI, "--format", "dot")
    assert out.startswith("digraph ir {") and '"%p" -> "%0";' in out
    assert "peripheries=2" in out


def test_check_hz_accepts_safe_and_recur(capsys):
    code, out, _ = run(capsys, "check", DI, "--backend", "hz")
    assert code == 0
    assert out == ("safe: accepted on hz (logic ltl): set<exact, temporal>\n"
                   "recur: accepted on hz (logic ltl): set<exact, temporal>\n")


def test_check_hz_without_tubes_rejects_recur_with_the_explanation(capsys):
    code, out, _ = run(capsys, "check", DI, "--backend", "hz", "--set", "hz.tubes=false")
    assert code == 2
    lines = out.splitlines()
    assert lines[0] == "safe: accepted on hz (logic ltl): set<exact, temporal, tube=under>"
    assert lines[1] == "recur: rejected on hz (logic ltl): set<over, temporal, tube=invalid>"
    assert lines[2].endswith("error: spec `recur` is rejected for hz: %3 = always_d %2 :"
                             " set<over, temporal, tube=invalid> is not a certificate")
    assert "double_integrator.spec:18:14" in lines[2]
    assert lines[4].strip() == "^~~~~"
    assert any("fresh horizon (tubes = false) only over-approximates" in x for x in lines)


def test_check_allow_over_accepts_with_a_warning(capsys):
    code, out, _ = run(capsys, "check", DI, "--backend", "hz", "--set", "hz.tubes=false",
                       "--allow-over")
    assert code == 0 and "warning: spec `recur` is accepted as an over-approximation" in out


def test_check_json(capsys):
    code, out, _ = run(capsys, "check", DI, "--backend", "hj", "--json")
    data = json.loads(out)
    assert code == 0
    assert [(d["spec"], d["accepted"], d["type"]) for d in data] == [
        ("safe", True, "set<under, temporal>"), ("recur", True, "set<under, temporal>")]


def test_check_without_backend_runs_the_front_end_only(capsys):
    code, out, _ = run(capsys, "check", DI)
    assert code == 0 and out.endswith("ok\n") and "accepted" not in out


def test_check_hz_rejects_disturbances(capsys):
    code, out, _ = run(capsys, "check", str(REPO / "specs/disturbed.spec"), "--backend", "hz")
    assert code == 2
    assert "the hz backend does not support disturbances yet" in out
