"""`pyspect simulate`, `pyspect controls` and `pyspect emit --policy` from the command line."""

import json
import subprocess
import sys

import numpy as np
import pytest

from pyspect_compiler.cli import main

DI = "specs/double_integrator.spec"
SMALL = ["--set", "hj.grid=41,41"]


def _json(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, [json.loads(line) for line in captured.out.splitlines() if line.startswith("{")]


def test_simulate_samples_report_and_save(capsys, tmp_path):
    save = tmp_path / "traj.npz"
    code, (r,) = _json(capsys, "simulate", DI, "--spec", "safe", "--backend", "hj",
                       "--samples", "40", "--seed", "3", "--json", "--save", str(save), *SMALL)
    assert code == 0
    assert (r["trajectories"], r["failed"], r["satisfied"] + r["failed_within_margin"]) == \
        (40, 0, 40)
    assert r["steps"] == 240 and r["ns_per_trajectory_step"] > 0
    data = np.load(save)
    assert set(data.files) >= {"t", "z", "u", "d", "satisfied", "value0", "margin"}
    assert data["z"].shape == (40, 241, 2)


def test_simulate_from_one_state_prints_the_verdict(capsys):
    code = main(["simulate", DI, "--spec", "safe", "--backend", "hz", "--from", "x=0,v=0"])
    out = capsys.readouterr().out
    assert code == 0
    assert "safe: hz, from x=0,v=0, disturbance worst" in out
    assert "monitor: 1 satisfied, 0 failed\n" in out   # hz: no grid margin to report


def test_simulate_from_outside_says_so_and_fails(capsys):
    code, (r,) = _json(capsys, "simulate", DI, "--spec", "safe", "--backend", "hj",
                       "--from", "x=49,v=9", "--json", *SMALL)
    assert code == 0 and not r["inside_at_start"] and r["failed"] + \
        r["failed_within_margin"] == 1
    assert r["failure"]["subformula"] == "p"
    assert r["failure"]["location"].endswith("17:16")  # the p of `G p`


@pytest.mark.parametrize("argv, message", [
    (["--samples", "0"], "expected a positive whole number, got '0'"),
    (["--from", "x=0"], "--from misses v"),
    (["--from", "x=0,w=1"], "--from: no state named 'w'"),
    (["--from", "x=0,v=0", "--samples", "3"], "not allowed with argument"),
    (["--samples", "3", "--disturbance", "strong"], "invalid choice: 'strong'"),
    (["--samples", "3", "--save", "/no/such/dir/t.npz"],
     "--save: cannot write '/no/such/dir/t.npz'"),
])
def test_simulate_bad_flags(capsys, argv, message):
    with pytest.raises(SystemExit) as exit_info:
        code = main(["simulate", DI, "--spec", "safe", "--backend", "hj", *argv])
        raise SystemExit(code)
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err


def test_simulate_hz_from_outside_is_an_error_not_a_traceback(capsys):
    code = main(["simulate", DI, "--spec", "safe", "--backend", "hz", "--from", "x=49,v=9"])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert "safe: the state (x=49, v=9) is outside the set" in err


def test_controls_deep_inside_every_input_is_admissible(policies):
    for backend in ("hj", "hz"):
        adm = policies(DI, "safe", backend).admissible({"x": 0.0, "v": 0.0})
        assert adm.inside and (adm.lo[0], adm.hi[0]) == (-1.0, 1.0), backend


def test_controls_on_the_boundary_only_brake_on_both_backends(capsys):
    # (45, 3) is just inside both sets (hj 41x41, hz dt = 0.5): 45 + 9/2 = 49.5 <= 50
    answers = {}
    for backend in ("hj", "hz"):
        code, (r,) = _json(capsys, "controls", DI, "--spec", "safe", "--backend", backend,
                           "--at", "x=45,v=3", "--json", *SMALL)
        assert code == 0 and r["inside"]
        answers[backend] = r
    for backend, r in answers.items():
        lo, hi = r["bounds"]["u"]
        assert lo == -1.0 and hi < 0.0, backend                # braking only, one-sided
    assert answers["hj"]["halfspace"]["normal"]["u"] > 0     # u <= offset / a
    assert answers["hz"]["halfspace"] is None                # hz: bounds of the polytope


def test_controls_outside_and_bad_time(capsys):
    assert main(["controls", DI, "--spec", "safe", "--backend", "hz", "--at", "x=49,v=9"]) == 0
    assert "this state is outside the set" in capsys.readouterr().out
    assert main(["controls", DI, "--spec", "safe", "--backend", "hz", "--at", "x=0,v=0",
                 "--time", "41"]) == 2
    assert "--time 41 is outside the horizon [0, 40]" in capsys.readouterr().err


def test_emitted_policy_runs_on_its_own(tmp_path, policies):
    prog = tmp_path / "prog.py"
    assert main(["emit", DI, "--backend", "hz", "--spec", "safe", "--policy", "-o",
                 str(prog)]) == 0
    states = [[0.0, 0.0], [45.0, 3.0], [-30.0, -6.0], [12.0, 4.5]]
    script = ("import json, sys; sys.path.insert(0, sys.argv[1]); import prog; "
              f"u, m = prog.control(2.0, {states!r}, prog.START_MODE); "
              "print(json.dumps(u.tolist()))")
    out = subprocess.run([sys.executable, "-c", script, str(tmp_path)], capture_output=True,
                         text=True, check=True).stdout
    policy = policies(DI, "safe", "hz")
    api, _ = policy(2.0, np.array(states), policy.machine.start)
    np.testing.assert_array_equal(np.array(json.loads(out)), api)


def test_emit_policy_needs_one_spec(capsys):
    assert main(["emit", DI, "--backend", "hj", "--policy"]) == 2
    assert "emit --policy emits the controller of one spec" in capsys.readouterr().err
