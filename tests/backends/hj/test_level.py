"""Nonlinear predicates on hj: level sets evaluated on the grid (docs/language.md, Predicates).

A static one is exact as a set (its grid value is the implicit function), so is its
complement; a moving one is imposed over each solver step by interval arithmetic in t.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler import compile_spec

PLANE = """
system di {{
  state x in [-6, 6];
  state v in [-6, 6];
  input u in [-1, 1];
  x' = v;
  v' = u;
}}
{body}
horizon {horizon};
backend hj {{ grid = [{n}, {n}]; accuracy = {accuracy}; time_samples = 3; }}
"""


def run(body: str, horizon: float = 0.5, n: int = 61, accuracy: str = "first"):
    return compile_spec(PLANE.format(body=body, horizon=horizon, n=n, accuracy=accuracy),
                        "hj").run()


def mesh(result):
    x, v = (np.asarray(a) for a in result.grid.axes)
    return np.meshgrid(x, v, indexing="ij")


@pytest.mark.parametrize(("pred", "truly"), [
    ("x^2 + v^2 <= 4", lambda x, v: x**2 + v**2 <= 4),
    ("(x - 3)^2/4 + v^2 <= 1", lambda x, v: (x - 3) ** 2 / 4 + v**2 <= 1),
    ("sqrt(x^2 + v^2) >= 2", lambda x, v: np.hypot(x, v) >= 2),
    ("abs(v) <= 0.5", lambda x, v: np.abs(v) <= 0.5),
    ("1 <= x^2 + v^2 <= 9", lambda x, v: (x**2 + v**2 >= 1) & (x**2 + v**2 <= 9)),
    ("x * v in [-1, 1]", lambda x, v: np.abs(x * v) <= 1),
])
def test_a_static_nonlinear_set_and_its_complement_are_exact_on_the_grid(pred, truly):
    result = run(f"prop p = {pred};\nspec s = p;\nspec c = !p;")
    x, v = mesh(result["s"])
    expected = truly(x, v)
    on_boundary = np.isclose(result["s"].values, 0.0, atol=1e-5)
    np.testing.assert_array_equal((result["s"].values <= 0)[~on_boundary],
                                  expected[~on_boundary])
    np.testing.assert_array_equal((result["c"].values <= 0)[~on_boundary],
                                  ~expected[~on_boundary])


def test_the_disk_value_is_the_implicit_function_lhs_minus_rhs():
    result = run("prop disk = x^2 + v^2 <= 4;\nspec s = disk;\nspec o = x^2 + v^2 >= 4;")
    x, v = mesh(result["s"])
    np.testing.assert_allclose(result["s"].values, x**2 + v**2 - 4, atol=1e-4)
    np.testing.assert_allclose(result["o"].values, 4 - x**2 - v**2, atol=1e-4)


def test_always_outside_a_disk_in_the_double_integrators_plane():
    """G !disk (radius 2): inside !disk; every state with |v| > 2 keeps |v| > 2 with
    u = sign(v), so it never enters, and stays in the box (the universe) when
    x + v + 1/2 (resp. -x - v + 1/2) stays inside; a state in the disk is not safe."""
    result = run("prop disk = x^2 + v^2 <= 4;\nspec safe = G !disk;", horizon=1.0,
                 accuracy="weno5")["safe"]
    x, v = mesh(result)
    inside = result.values <= 0
    assert not np.any(inside & (x**2 + v**2 < 4))
    stays = (np.sign(v) * x + np.abs(v) + 0.5 < 5.5) & (np.abs(v) < 4.5)
    assert np.all(inside[(np.abs(v) > 2.3) & stays])
    assert result.contains({"x": -2.2, "v": -1.6})  # moving away (u = -1 keeps it so)
    assert not result.contains({"x": 0.5, "v": 1.0})  # in the disk


def test_a_disk_moving_past_standing_states_removes_what_it_sweeps():
    """x' = v' = 0 (u has no effect): G !{(x - 4t)^2 + v^2 <= 1} over [0, 1] holds exactly
    outside the stadium that the unit disk sweeps from (0, 0) to (4, 0); with 3 time
    samples the disk jumps 2 units per sample, so the sweep between samples must count."""
    text = PLANE.replace("x' = v;", "x' = 0*u;").replace("v' = u;", "v' = 0*u;")
    text = text.format(body="spec safe = G !{(x - 4*t)^2 + v^2 <= 1};", horizon=1.0, n=81,
                       accuracy="first")
    result = compile_spec(text, "hj").run()["safe"]
    x, v = mesh(result)
    distance = np.hypot(x - np.clip(x, 0.0, 4.0), v)  # to the segment [0, 4] x {0}
    clear = np.abs(distance - 1.0) > 0.2
    np.testing.assert_array_equal((result.values <= 0)[clear], (distance > 1.0)[clear])
    assert not result.contains({"x": 1.0, "v": 0.0})  # covered at t = 0.25 only


def test_a_param_in_a_nonlinear_predicate_is_an_argument_of_the_program(capsys, tmp_path):
    from pyspect_compiler.cli import main

    path = tmp_path / "p.spec"
    path.write_text("param r = 2;\n" + PLANE.format(
        body="prop disk = x^2 + v^2 <= r*r;\nspec safe = G !disk;", horizon=0.5, n=21,
        accuracy="first"))
    assert main(["emit", str(path), "--backend", "hj"]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines() if "rt.level" in ln)
    assert "('-', (P['r'] * P['r']), ('+', ('^', 'x', 2.0), ('^', 'v', 2.0)))" in line
