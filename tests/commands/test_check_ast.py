"""`pyspect check` and `pyspect ast`: exit codes, output, diagnostics without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
import types
from pathlib import Path

import pytest

from pyspect_compiler.cli import main

REPO = Path(__file__).resolve().parents[2]
DI = str(REPO / "specs" / "double_integrator.spec")


def test_check_prints_the_summary_and_ok(capsys):
    assert main(["check", DI]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1] == "ok"
    text = "\n".join(out)
    assert "  logic:    backend default (hj: ltl_ct, hz: ltl)" in text
    assert "  system:   vehicle, continuous time" in text
    assert "            2 states (x, v)" in text
    assert "            1 input (u)" in text
    assert "  props:    p = x in [-50, 50]" in text
    assert "  specs:    safe = G p" in text and "            recur = G F p" in text
    assert "  horizon:  40 s" in text
    assert ("  backend hj: grid=[91, 91] accuracy=weno5 integrator=rk3 time_samples=41 "
            "cfl=0.75 dtype=float32") in text
    assert "  backend hz: dt=0.5 tubes=true reduction=exact" in text


def test_check_json_with_overrides(capsys):
    assert main(["check", DI, "--json", "--set", "hj.grid=181,181", "--set", "hz.tubes=false"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["backends"]["hj"]["grid"] == [181, 181]
    assert summary["backends"]["hz"]["tubes"] is False
    assert summary["system"]["states"] == ["x", "v"] and summary["ok"] is True


def test_syntax_error_gives_location_caret_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.spec"
    bad.write_text("prop p = true;\nspec s = G (p &);\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0] == f"{bad}:2:16: error: unexpected ')'; expected a formula"
    assert err[1:3] == ["    spec s = G (p &);", "                   ^"]
    assert err[3].startswith("hint: ")


def test_subprocess_reports_without_traceback(tmp_path):
    bad = tmp_path / "bad.spec"
    bad.write_text("spec s = G (p &);\n")
    run = subprocess.run([sys.executable, "-m", "pyspect_compiler.cli", "check", str(bad)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert f"{bad}:1:16: error:" in run.stderr and "^" in run.stderr
    assert "Traceback" not in run.stderr


def test_missing_file_is_a_spec_error(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nope.spec")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_ast_dump_is_deterministic(capsys):
    assert main(["ast", DI]) == 0
    first = capsys.readouterr().out
    assert main(["ast", DI]) == 0
    assert capsys.readouterr().out == first
    assert first == (REPO / "tests" / "golden" / "ast" / "double_integrator.txt").read_text()


@pytest.mark.parametrize("command", ["check", "ast"])
def test_help(command, capsys):
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    assert "FILE" in capsys.readouterr().out


def test_backend_check_compiles_the_file_with_its_overrides(monkeypatch, capsys):
    calls = []

    def fake_compile(spec_file, backend, allow_over=False):
        calls.append((spec_file, backend, allow_over))
        return types.SimpleNamespace(verdicts={}, warnings=())

    monkeypatch.setattr("pyspect_compiler.commands.check.compile_spec", fake_compile)
    assert main(["check", DI, "--backend", "hz", "--allow-over", "--set", "hz.dt=0.25"]) == 0
    spec_file, backend, allow_over = calls[0]
    assert spec_file.backend("hz").as_dict() == {"dt": 0.25}
    assert backend == "hz" and allow_over
