"""End to end: spec text -> generated module -> sets, through the API, the
standalone module and the CLI; the same spec on both backends."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.backends.execute import emit
from pyspect_compiler.cli import main

from .hz.oracles import double_integrator, lp_max_ray, stay_lp

REPO = Path(__file__).resolve().parents[2]
DI = str(REPO / "specs" / "double_integrator.spec")
SMALL_HJ = {"grid": (41, 41), "accuracy": "first", "integrator": "rk1", "time_samples": 11}


def analytic_safe(x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """docs/semantics.md: (x, v) can stay in |x| <= 50 iff |x| <= 50 and |x + v|v|/2| <= 50."""
    return (np.abs(x) <= 50) & (np.abs(x + v * np.abs(v) / 2.0) <= 50)


@pytest.fixture(scope="module")
def hj_safe():
    compiled = compile_spec(DI, backend="hj", spec="safe", options=SMALL_HJ)
    return compiled, compiled.run(specs=["safe"]).results["safe"]


def run_generated(compiled, tmp_path: Path) -> tuple[subprocess.CompletedProcess, Path]:
    """Emit `safe` as a module, run it as its own process with --out; (process, npz path)."""
    program, out = tmp_path / "prog.py", tmp_path / "result.npz"
    program.write_text(emit(compiled, ["safe"]))
    done = subprocess.run([sys.executable, str(program), "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done, out


def test_generated_hj_module_runs_alone_and_its_set_is_the_analytic_one(hj_safe, tmp_path):
    """The standalone module's saved set, checked against the analytic set (not against
    the API, which runs the very same text): a bound emitted wrong shows here."""
    compiled, api_result = hj_safe
    done, out = run_generated(compiled, tmp_path)
    assert done.stdout.startswith("safe: fraction inside at t=0: ")
    saved = np.load(out)
    assert sorted(saved.files) == ["axis_v", "axis_x", "times", "tube", "value"]
    np.testing.assert_allclose(saved["axis_x"], np.linspace(-100, 100, 41))
    x, v = np.meshgrid(saved["axis_x"], saved["axis_v"], indexing="ij")
    inside = saved["value"] <= 0
    assert not np.any(inside & (np.abs(x) > 50))  # G p lies in p, with no grid slack
    assert np.mean(inside == analytic_safe(x, v)) > 0.99  # a 10 % wider p agrees on 0.95
    np.testing.assert_allclose(saved["value"], api_result.values, atol=1e-6)


def test_hj_safe_set_is_sound_against_the_analytic_set(hj_safe):
    _, result = hj_safe
    x, v = np.meshgrid(*result.grid.axes, indexing="ij")
    inside = result.at(0.0) <= 0
    assert not np.any(inside & (np.abs(x) > 50))  # inside p exactly: the box bound is no slack
    # under-approximation: a point inside must be truly safe, up to one cell of the grid
    hx, hv = 200 / 40, 20 / 40
    truly_outside = ~(analytic_safe(x - hx, v) | analytic_safe(x + hx, v)
                      | analytic_safe(x, v - hv) | analytic_safe(x, v + hv))
    assert not np.any(inside & truly_outside)
    assert np.mean(inside == analytic_safe(x, v)) > 0.99


def saved_hz_contains(saved: Mapping[str, np.ndarray], z: np.ndarray) -> bool:
    """Membership in a saved hz set without binaries, read from the file format alone:
    is there xi in [-1, 1]^ng with Gc xi + c = z and Ac xi = b? (one LP)"""
    from scipy.optimize import linprog

    assert saved["Gb"].shape[1] == 0 and saved["Ab"].shape[1] == 0
    A_eq = np.vstack([saved["Gc"], saved["Ac"]])
    b_eq = np.concatenate([z - saved["c"], saved["b"]])
    res = linprog(np.zeros(A_eq.shape[1]), A_eq=A_eq, b_eq=b_eq, bounds=(-1, 1),
                  method="highs")
    return res.status == 0


def test_generated_hz_module_runs_alone_and_its_set_is_the_exact_one(tmp_path):
    """The standalone module's saved set against an exact LP over u_0..u_79 (docs/semantics.md), at
    points 0.5 % inside and outside its boundary: a bound emitted wrong shows here."""
    compiled = compile_spec(DI, backend="hz", spec="safe")
    api = compiled.run(specs=["safe"]).results["safe"]
    done, out = run_generated(compiled, tmp_path)
    assert done.stdout.splitlines()[0] == (
        "safe: 242 continuous generators, 0 binary generators, 160 constraints")
    saved = np.load(out)
    Au, Az, rhs = stay_lp(double_integrator(), 80, lambda k: np.array([-50.0, -10.0]),
                          lambda k: np.array([50.0, 10.0]))
    for theta in np.linspace(0, 2 * np.pi, 24, endpoint=False):
        direction = np.array([50 * np.cos(theta), 10 * np.sin(theta)])
        r = lp_max_ray(Au, Az, rhs, direction)
        assert saved_hz_contains(saved, 0.995 * r * direction), theta
        assert not saved_hz_contains(saved, 1.005 * r * direction), theta
    for key, matrix in api.set.dense().items():
        np.testing.assert_array_equal(saved[key], matrix)


def test_emitted_hz_program_has_one_line_per_instruction():
    compiled = compile_spec(DI, backend="hz", spec="safe")
    source = emit(compiled, ["safe"])
    body = source.split("def program(ctx, nodes=()):\n", 1)[1].split("\n\n", 1)[0]
    body = body.split('"""\n', 1)[1].splitlines()  # after the docstring
    assert body == [
        "    v_p = rt.box(ctx, {'x': (-50.0, 50.0)})  # 15:10 x in [-50, 50]",
        "    v_0 = rt.always_d(ctx, v_p)  # 17:14 G p",
        "    kept = locals()",
        "    return {'safe': v_0, **{n: kept['v_' + n[1:]] for n in nodes}}",
    ]
    assert "B=np.array([[0.125], [0.5]], dtype=float)" in source  # ZOH with dt = 0.5


def run_json(capsys, *argv: str) -> tuple[int, list[dict]]:
    code = main(list(argv))
    out = capsys.readouterr().out
    return code, [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def test_cli_run_hz_reports_sizes_and_membership(capsys, tmp_path):
    save = tmp_path / "safe.npz"
    code, (report,) = run_json(capsys, "run", DI, "--backend", "hz", "--spec", "safe",
                               "--json", "--at", "x=0,v=0", "--save", str(save))
    assert code == 0
    assert report["accepted"] and report["approx"] == "exact"
    assert (report["n_gc"], report["n_gb"], report["n_c"]) == (242, 0, 160)
    assert report["contains"] is True
    assert sorted(np.load(save).files) == ["Ab", "Ac", "Gb", "Gc", "b", "c"]


def test_cli_run_hz_without_tubes_rejects_recur_with_exit_2(capsys):
    code = main(["run", DI, "--backend", "hz", "--spec", "recur", "--set", "hz.tubes=false"])
    out = capsys.readouterr().out
    assert code == 2
    assert "recur: rejected on hz" in out
    assert "18:14: error: spec `recur` is rejected for hz" in out


def test_cli_run_hj_json_keys(capsys):
    code, reports = run_json(capsys, "run", DI, "--backend", "hj", "--json", "--at", "x=60,v=0",
                             "--set", "hj.grid=31,31", "--set", "hj.accuracy=first",
                             "--set", "hj.time_samples=5")
    assert code == 0
    assert [r["spec"] for r in reports] == ["safe", "recur"]
    for r in reports:
        assert {"spec", "backend", "accepted", "approx", "compile_s", "realize_s", "fraction",
                "contains"} <= set(r)
        assert r["accepted"] and r["approx"] == "under"
    assert reports[0]["contains"] is False  # x = 60 is outside the strip
    assert 0.35 < reports[0]["fraction"] < 0.45


def test_bad_at_is_a_diagnostic_not_a_traceback(capsys):
    code = main(["run", DI, "--backend", "hz", "--spec", "safe", "--at", "x=0,w=1"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.splitlines()[0] == "<--at>:1:5: error: --at: no state named 'w'"
    assert err.splitlines()[-1] == "hint: write NAME=NUMBER for each of x, v"


def png_is_drawn(path: Path) -> bool:
    import matplotlib.image

    pixels = matplotlib.image.imread(str(path))
    return pixels.ndim == 3 and float(pixels[..., :3].std()) > 0.02


def test_compare_agrees_on_g_p_and_plots(capsys, tmp_path):
    plot = tmp_path / "cmp.png"
    code = main(["compare", DI, "--spec", "safe", "--backends", "hj,hz", "--json",
                 "--set", "hj.grid=51,51", "--set", "hj.time_samples=11",
                 "--plot", str(plot)])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0
    assert [r["backend"] for r in summary["backends"]] == ["hj", "hz"]
    assert summary["agreement"] >= 0.97
    assert png_is_drawn(plot)


def test_hj_rejects_a_discrete_system_at_its_first_equation(capsys):
    code = main(["check", str(REPO / "specs" / "discrete_next.spec"), "--backend", "hj"])
    out = capsys.readouterr().out
    assert code == 2
    assert "specs/discrete_next.spec:13:3: error: HJ needs continuous-time dynamics" in out
    assert "hint: write the equations as x' = ..., or use backend hz" in out


def test_discrete_spec_with_next_runs_on_hz(capsys):
    code, reports = run_json(capsys, "run", str(REPO / "specs" / "discrete_next.spec"),
                             "--backend", "hz", "--json")
    assert code == 0
    assert all(r["accepted"] and r["approx"] == "exact" for r in reports)


def two_steps_lp(x0: np.ndarray) -> bool:
    """Brute force for `safe & X (safe & X home)`: an LP over u0, u1 (docs/semantics.md)."""
    from scipy.optimize import linprog

    A = np.array([[1.0, 0.5], [0.0, 1.0]])
    B = np.array([0.125, 0.5])
    rows, rhs = [], []

    def within(M, c, lo, hi):  # lo <= M u + c <= hi, componentwise
        for i in range(len(c)):
            rows.extend([M[i], -M[i]])
            rhs.extend([hi[i] - c[i], c[i] - lo[i]])

    M1 = np.array([[B[0], 0.0], [B[1], 0.0]])
    c1 = A @ x0
    M2 = np.column_stack([A @ B, B])
    c2 = A @ c1
    within(M1, c1, [-8, -2], [8, 2])
    within(M2, c2, [-1, -0.5], [1, 0.5])
    if not (-8 <= x0[0] <= 8 and -2 <= x0[1] <= 2):
        return False
    res = linprog(np.zeros(2), A_ub=np.array(rows), b_ub=np.array(rhs), bounds=[(-1, 1)] * 2)
    return res.status == 0


def test_next_spec_matches_brute_force_near_its_boundary():
    compiled = compile_spec(str(REPO / "specs" / "discrete_next.spec"), backend="hz",
                            spec="two_steps")
    result = compiled.run(specs=["two_steps"]).results["two_steps"]
    rng = np.random.default_rng(1)
    points = np.column_stack([rng.uniform(-3, 3, 250), rng.uniform(-2, 2, 250)])
    truth = np.array([two_steps_lp(p) for p in points])
    assert 20 < truth.sum() < 230  # the sample straddles the boundary
    assert [result.contains(p) for p in points] == truth.tolist()


def test_one_compiled_spec_runs_on_the_other_backend_through_the_api():
    compiled = compile_spec(DI, backend="hj", spec="safe", options=SMALL_HJ)
    on_hz = compiled.run(backend="hz")
    assert list(on_hz) == ["safe"]
    assert on_hz.sizes() == (242, 0, 160)  # a single spec answers directly
    assert on_hz.contains({"x": 0.0, "v": 0.0}) and not on_hz.contains({"x": 49.0, "v": 9.0})


def test_plot_times_outside_the_horizon_are_a_diagnostic(capsys, tmp_path):
    code = main(["run", DI, "--backend", "hz", "--spec", "safe", "--times", "0,50",
                 "--plot", str(tmp_path / "p.png")])
    err = capsys.readouterr().err.splitlines()
    assert code == 2
    assert err == ["pyspect: error: cannot plot at t = 50: outside the horizon [0, 40]",
                   "hint: choose --times within the spec's horizon"]


def test_hz_refuses_a_dt_that_does_not_divide_the_horizon(capsys):
    code = main(["run", DI, "--backend", "hz", "--spec", "safe", "--set", "hz.dt=0.3"])
    err = capsys.readouterr().err.splitlines()
    assert code == 2
    assert err[0].endswith("double_integrator.spec:20:1: error: the horizon 40 is not a whole"
                           " number of hz steps of dt = 0.3")
    assert err[-1] == "hint: choose a dt that divides the horizon, e.g. --set hz.dt=0.5"


def test_hz_under_reduction_runs_and_stays_inside_the_exact_set():
    under = compile_spec(DI, backend="hz", spec="safe",
                         options={"reduction": "under", "max_generators": 200})
    assert str(under.roots["safe"][1]) == "set<under, temporal>"
    small = under.run()
    exact = compile_spec(DI, backend="hz", spec="safe").run()
    assert small.sizes()[0] == 200
    rng = np.random.default_rng(2)
    points = np.column_stack([rng.uniform(-60, 60, 150), rng.uniform(-10, 10, 150)])
    inside = [p for p in points if small.contains(p)]
    assert len(inside) > 10
    assert all(exact.contains(p) for p in inside)


def test_show_draws_a_prop_in_red_without_reporting_it(capsys, tmp_path):
    import matplotlib.image

    plot = tmp_path / "shown.png"
    code, reports = run_json(capsys, "run", DI, "--backend", "hz", "--spec", "safe", "--json",
                             "--plot", str(plot), "--show", "p", "--times", "0")
    assert code == 0 and [r["spec"] for r in reports] == ["safe"]
    pixels = matplotlib.image.imread(str(plot))[..., :3]
    reddish = (pixels[..., 0] > 0.85) & (pixels[..., 1] < 0.75) & (pixels[..., 2] < 0.75)
    assert reddish.sum() > 500  # the strip p, drawn over the G p set


def test_show_of_an_unknown_prop_is_a_diagnostic(capsys):
    code = main(["run", DI, "--backend", "hz", "--spec", "safe", "--show", "obstacle"])
    err = capsys.readouterr().err.splitlines()
    assert code == 2
    assert err[0] == "<--show>:1:1: error: no prop named 'obstacle' to show"
    assert err[-1] == "hint: props in this file: p"
