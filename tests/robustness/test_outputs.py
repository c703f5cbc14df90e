"""Output paths and `--at`/`--from` states are refused before any solve, with the flag at
fault; outputs are written atomically (pyspect_compiler/outputs.py)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.outputs import check_output, save_npz, write_atomic

from .conftest import assert_one_error, env, run_batch

# (argv after FILE, what the one error line must name); {d}: a scratch directory
BAD = [
    (["run", "--backend", "hz", "--save", "{d}/missing/x.npz"], "--save: cannot write"),
    (["run", "--backend", "hz", "--save", "{d}"], "it is a directory"),
    (["run", "--backend", "hz", "--save", "{d}/ro/x.npz"], "is not writable"),
    (["run", "--backend", "hz", "--save", "{file}"], "it is the source file"),
    (["run", "--backend", "hz", "--save", "/proc/x.npz"], "--save: cannot write"),
    (["run", "--backend", "hj", "--plot", "{d}/missing/p.png"], "--plot: cannot write"),
    (["run", "--backend", "hz", "--plot", "{d}"], "--plot: cannot write"),
    (["compare", "--spec", "safe", "--plot", "{d}/missing/p.png"], "--plot: cannot write"),
    (["emit", "--backend", "hz", "-o", "{d}/missing/p.py"], "-o: cannot write"),
    (["emit", "--backend", "hz", "-o", "{d}"], "-o: cannot write"),
    (["emit", "--backend", "hz", "-o", "{file}"], "it is the source file"),
    (["emit", "--backend", "hz", "-o", "{d}/ro/p.py"], "is not writable"),
    (["run", "--backend", "hz", "--at", "x=0"], "--at misses v"),
    (["run", "--backend", "hj", "--at", "x=nan,v=0"], "not a finite number"),
    (["run", "--backend", "hz", "--at", "x=nan,v=0"], "not a finite number"),
    (["run", "--backend", "hz", "--at", "x=inf,v=0"], "not a finite number"),
    (["run", "--backend", "hz", "--at", "x=1e400,v=0"], "not a finite number"),
    (["run", "--backend", "hz", "--at", "x=0,v=0,w=1"], "no state named 'w'"),
    (["run", "--backend", "hz", "--at", "x=0,x=1,v=0"], "given twice"),
    (["run", "--backend", "hz", "--at", "x=zero,v=0"], "bad --at entry"),
    (["run", "--backend", "hz", "--at", "x=" + "9" * 5000 + ",v=0"], "not a finite number"),
    (["compare", "--spec", "safe", "--at", "v=0"], "--at misses x"),
    (["simulate", "--backend", "hz", "--from", "x=0"], "--from misses v"),
    (["simulate", "--backend", "hz", "--from", "x=nan,v=0"], "not a finite number"),
    (["simulate", "--backend", "hz", "--from", "x=0,v=0", "--save", "{d}/no/s.npz"],
     "--save: cannot write"),
]


@pytest.fixture(scope="module")
def bad_results(small_spec: Path, tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    scratch = tmp_path_factory.mktemp("out")
    (scratch / "ro").mkdir()
    (scratch / "ro").chmod(0o555)
    argvs = []
    for argv, _ in BAD:
        filled = [a.format(d=scratch, file=small_spec) for a in argv]
        argvs.append([filled[0], str(small_spec), *filled[1:]])
    results = run_batch(argvs, scratch)
    (scratch / "ro").chmod(0o755)
    results.append({"left": sorted(str(p.relative_to(scratch)) for p in scratch.rglob("*")
                                   if p.is_file())})
    return results


@pytest.mark.parametrize("index", range(len(BAD)), ids=[" ".join(a)[:60] for a, _ in BAD])
def test_bad_output_or_state_is_one_error_before_the_solve(bad_results, index):
    result = bad_results[index]
    assert_one_error(result, BAD[index][1])
    # refused before anything was solved or printed: no report on stdout
    assert "accepted on" not in result["stdout"], result["stdout"]


def test_no_bad_input_left_a_file(bad_results, small_spec):
    assert bad_results[-1]["left"] == []
    assert small_spec.read_text().startswith("system car")  # the source is untouched


def test_good_save_still_writes_npz_with_the_suffix(small_spec, tmp_path):
    from pyspect_compiler.cli import main

    assert main(["run", str(small_spec), "--backend", "hz", "--spec", "safe",
                 "--save", str(tmp_path / "set")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["set.npz"]
    assert set(np.load(tmp_path / "set.npz").files) >= {"Gc", "c"}


def test_check_output_refuses_a_non_path():
    with pytest.raises(TypeError, match="expected a path"):
        check_output(5, "--save")
    with pytest.raises(CompileError, match="a file name is needed"):
        check_output("", "--save")


def test_concurrent_saves_to_one_path_leave_a_valid_file(tmp_path):
    target = tmp_path / "same.npz"
    arrays = [{"a": np.full(200_000, k, dtype=float)} for k in range(8)]
    threads = [threading.Thread(target=save_npz, args=(target, a)) for a in arrays]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    loaded = np.load(target)["a"]
    assert loaded.shape == (200_000,) and len(set(loaded)) == 1  # one writer's whole file
    assert [p.name for p in tmp_path.iterdir()] == ["same.npz"]  # no temporary files left


def test_two_cli_saves_at_once_leave_a_valid_file(small_spec, tmp_path):
    argv = [sys.executable, "-m", "pyspect_compiler.cli", "run", str(small_spec),
            "--backend", "hz", "--spec", "safe", "--save", str(tmp_path / "same.npz")]
    procs = [subprocess.Popen(argv, env=env(), cwd=tmp_path, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE) for _ in range(2)]
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read()
    assert {"Gc", "c"} <= set(np.load(tmp_path / "same.npz").files)
    assert [p.name for p in tmp_path.iterdir()] == ["same.npz"]


INTERRUPTED = """
import sys, time
from pyspect_compiler.cli import exit_on_sigterm
from pyspect_compiler.outputs import write_atomic
exit_on_sigterm()
def slow(f):
    f.write(b"partial" * 1000)
    f.flush()
    print("writing", flush=True)
    time.sleep(60)
write_atomic(sys.argv[1], slow)
"""


def test_sigterm_during_a_save_leaves_the_previous_file(tmp_path):
    target = tmp_path / "result.npz"
    save_npz(target, {"a": np.arange(5.0)})
    proc = subprocess.Popen([sys.executable, "-c", INTERRUPTED, str(target)], env=env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=30) == 128 + signal.SIGTERM
    assert "Traceback" not in proc.stderr.read()
    assert np.load(target)["a"].tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert [p.name for p in tmp_path.iterdir()] == ["result.npz"]


def test_a_failing_writer_leaves_no_file(tmp_path):
    def broken(f):
        f.write(b"half")
        raise RuntimeError("disk gone")

    with pytest.raises(RuntimeError):
        write_atomic(tmp_path / "x.bin", broken)
    assert list(tmp_path.iterdir()) == []


def test_generated_program_refuses_a_bad_out_before_solving(small_spec, tmp_path):
    from pyspect_compiler.cli import main

    prog = tmp_path / "prog.py"
    assert main(["emit", str(small_spec), "--backend", "hz", "-o", str(prog)]) == 0
    done = subprocess.run([sys.executable, str(prog), "--out", str(tmp_path / "no" / "r.npz")],
                          capture_output=True, text=True, env=env(), timeout=120)
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr and done.stdout == ""
    assert done.stderr.splitlines()[0].startswith("pyspect: error: --out: cannot write")
    assert os.listdir(tmp_path) == ["prog.py"]
