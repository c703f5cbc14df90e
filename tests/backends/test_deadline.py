"""specs/deadline.spec end to end: `pyspect run --json` on hz (both specs exact, each set
equal to the exact oracle on sampled states), hj's reach_dock against the double
integrator's minimum time to the dock, and hj's refusal of dock_then_stay."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.cli import main

from .hz.window_oracle import satisfies

SPEC = str(Path(__file__).resolve().parents[2] / "specs" / "deadline.spec")
DOCK = ("p", np.array([-5.0, -1.0]), np.array([5.0, 1.0]))
NEAR = ("p", np.array([-20.0, -5.0]), np.array([20.0, 5.0]))
# in steps of dt = 0.5: F[0, 10] is 20 steps, G[0, 20] 40
FORMULAS = {"reach_dock": ("F", 0, 20, DOCK),
            "dock_then_stay": ("F", 0, 20, ("and", DOCK, ("G", 0, 40, NEAR)))}


def test_run_json_reports_both_specs_exact(capsys):
    assert main(["run", SPEC, "--backend", "hz", "--json"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(r["spec"], r["approx"]) for r in rows] == [("reach_dock", "exact"),
                                                        ("dock_then_stay", "exact")]
    assert "reads the temporal" in rows[1]["windows"][-1]  # the sliding window's cost


@pytest.fixture(scope="module")
def hz_results():
    results = compile_spec(SPEC, "hz").run()
    return results["reach_dock"].ctx, results


@pytest.mark.parametrize("spec", sorted(FORMULAS))
def test_hz_sets_equal_the_exact_oracle(hz_results, spec):
    ctx, results = hz_results
    rng = np.random.default_rng(3)
    points = np.vstack([rng.uniform([-25, -5], [25, 5], size=(10, 2)),
                        rng.uniform([-40, -5], [40, 5], size=(4, 2))])
    got = [results[spec].contains(z) for z in points]
    want = [satisfies(ctx.system, FORMULAS[spec], z, 0, ctx.steps) for z in points]
    assert got == want
    assert 0 < sum(want) < len(want)


def min_time_to_dock(x0: np.ndarray, v0: np.ndarray, horizon: float) -> np.ndarray:
    """x' = v, v' = u, |u| <= 1, without the state box: the first t at which some final
    velocity w in [-1, 1] (|w - v0| <= t) has x(t) in [-5, 5]; inf if none up to horizon.
    For fixed t and w, x(t) spans (v0 + w) t / 2 -+ (t^2 - (w - v0)^2) / 4 around x0."""
    best = np.full(x0.shape, np.inf)
    for t in np.linspace(0.0, horizon, 801)[::-1]:
        for w in np.linspace(-1.0, 1.0, 41):
            d = w - v0
            spread = (t * t - d * d) / 4.0
            mid = x0 + (v0 + w) * t / 2.0
            ok = (np.abs(d) <= t) & (mid + spread >= -5.0) & (mid - spread <= 5.0)
            best = np.where(ok, t, best)
    return best


def test_hj_reach_dock_is_under_the_minimum_time_set():
    compiled = compile_spec(SPEC, "hj", spec="reach_dock")
    assert str(compiled.roots["reach_dock"][1]) == "set<under, temporal>"
    result = compiled.run()["reach_dock"]
    axes = [np.asarray(a) for a in result.grid.axes]
    x, v = np.meshgrid(*axes, indexing="ij")
    t_min = min_time_to_dock(x, v, horizon=12.0)
    inside = result.values <= 0
    away = np.abs(x) <= 30  # the box's faces (x = +-40, v = +-5) do not bind there
    cell = 0.6               # ~ a cell of x over the slowest speed: the grid's blur
    assert not np.any(inside & away & (t_min > 10 + cell)), "hj set outside the truth"
    clear = away & (t_min < 10 - cell) & (np.abs(v) < 4)
    assert inside[clear].mean() > 0.95  # under, but close to the truth


def test_hj_rejects_dock_then_stay_with_the_reason(capsys):
    assert main(["check", SPEC, "--backend", "hj"]) == 2
    out = capsys.readouterr().out
    assert "reach_dock: accepted on hj (logic ltl_ct): set<under, temporal>" in out
    assert "dock_then_stay: rejected on hj" in out
    assert ("the hj backend computes until_for only over static, time-invariant operands"
            " and %5 is not") in out
