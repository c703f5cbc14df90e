"""simplify, diff, free_vars, affine_decompose on hand-built expressions."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.dynamics import affine_decompose, diff, free_vars, simplify
from pyspect_compiler.dynamics.text import to_text

from .exprs import col, expr
from .jaxgen import to_jax

INPUTS = {"u": "input", "w": "input", "delta": "input", "d": "disturbance"}


@pytest.mark.parametrize("text, simplified", [
    ("x + 0", "x"), ("0 + x", "x"), ("x*1", "x"), ("0*sin(x)", "0"), ("x - 0", "x"),
    ("0 - x", "-x"), ("--x", "x"), ("x^1", "x"), ("x^0", "1"), ("2*3 + 1", "7"),
    ("x - -y", "x + y"), ("(-x)*(-y)", "x*y"), ("-x*y", "-(x*y)"), ("2*(3*x)", "6*x"),
    ("sqrt(4) + cos(0)", "3"), ("1/0 + x", "1/0 + x"), ("sqrt(0 - 1)", "sqrt(-1)"),
])
def test_simplify(text: str, simplified: str) -> None:
    assert to_text(simplify(expr(text))) == simplified


def test_simplify_keeps_the_span_of_what_it_replaces() -> None:
    text = "v*tan(delta + 0)"
    out = simplify(expr(text, INPUTS))
    assert out.span == col(text, text)
    assert out.right.span == col(text, "tan(delta + 0)")


def test_free_vars() -> None:
    assert free_vars(expr("v*cos(theta) + 2*u - 3", INPUTS)) == {"v", "theta", "u"}
    assert free_vars(expr("2*pi", consts={"pi": np.pi})) == frozenset()


@pytest.mark.parametrize("text, var, derivative", [
    ("v^3", "v", "3*v^2"),
    ("sin(x)*y", "x", "cos(x)*y"),
    ("v*tan(delta)/L", "delta", "v/cos(delta)^2/2.5"),
    ("x/y", "y", "-(x/y^2)"),
    ("exp(2*x)", "x", "exp(2*x)*2"),
    ("y*z + 3", "x", "0"),
])
def test_diff_text(text: str, var: str, derivative: str) -> None:
    e = expr(text, INPUTS, consts={"L": 2.5})
    assert to_text(diff(e, var)) == derivative


# (expression, variable, numpy function of (x, y)); derivatives are checked
# against central differences of the numpy function, an independent computation.
NUMERIC = [
    ("x^3 - 2*x*y", "x", lambda x, y: x**3 - 2 * x * y),
    ("sin(x)*cos(y) + tan(x/4)", "x", lambda x, y: np.sin(x) * np.cos(y) + np.tan(x / 4)),
    ("sqrt(x^2 + 1)/exp(y)", "y", lambda x, y: np.sqrt(x**2 + 1) / np.exp(y)),
    ("abs(x - 0.5)*y", "x", lambda x, y: np.abs(x - 0.5) * y),
    ("min(x, y) + max(x^2, y)", "x", lambda x, y: np.minimum(x, y) + np.maximum(x**2, y)),
    ("2^x + (x^2 + 1)^y", "x", lambda x, y: 2**x + (x**2 + 1) ** y),
    ("(x^2 + 1)^(y*x)", "y", lambda x, y: (x**2 + 1) ** (y * x)),
]


@pytest.mark.parametrize("text, var, fn", NUMERIC)
def test_diff_matches_finite_differences(text: str, var: str, fn) -> None:
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-1.5, 1.5, 200), rng.uniform(-1.5, 1.5, 200)
    h = 1e-6
    if var == "x":
        numeric = (fn(x + h, y) - fn(x - h, y)) / (2 * h)
    else:
        numeric = (fn(x, y + h) - fn(x, y - h)) / (2 * h)
    symbolic = np.asarray(to_jax(diff(expr(text), var))({"x": x, "y": y}))
    # keep away from the kinks of abs/min/max, where the derivative jumps
    smooth = (np.abs(x - 0.5) > 1e-3) & (np.abs(x - y) > 1e-3) & (np.abs(x**2 - y) > 1e-3)
    np.testing.assert_allclose(symbolic[smooth], numeric[smooth], rtol=2e-4, atol=2e-4)


def _value(e, **env) -> float:
    return float(to_jax(e)(env))


def test_affine_decompose_splits_coefficients_and_rest() -> None:
    e = expr("v*cos(theta) + 2*u - d/4 + (1 + x^2)*w - u", INPUTS)
    coeffs, rest = affine_decompose(e, ["u", "w", "d", "delta"])
    assert to_text(coeffs["u"]) == "1"
    assert to_text(coeffs["w"]) == "1 + x^2"
    assert _value(coeffs["d"]) == -0.25
    assert to_text(coeffs["delta"]) == "0"
    assert to_text(rest) == "v*cos(theta)"


def test_affine_decompose_reconstructs_the_expression() -> None:
    text = "-(3*u - x*w)/2 + sin(x)*(u + 1) - w*(y - 2)"
    e = expr(text, INPUTS)
    coeffs, rest = affine_decompose(e, ["u", "w"])
    rng = np.random.default_rng(1)
    env = {k: rng.uniform(-2, 2, 50) for k in ("u", "w", "x", "y")}
    rebuilt = (np.asarray(to_jax(rest)(env)) + np.asarray(to_jax(coeffs["u"])(env)) * env["u"]
               + np.asarray(to_jax(coeffs["w"])(env)) * env["w"])
    np.testing.assert_allclose(rebuilt, np.asarray(to_jax(e)(env)), rtol=1e-5, atol=1e-5)
    assert free_vars(rest) | free_vars(coeffs["u"]) | free_vars(coeffs["w"]) <= {"x", "y"}


@pytest.mark.parametrize("text, term, message", [
    ("v*tan(delta)/L", "tan(delta)", "the input 'delta' enters non-linearly through tan(delta)"),
    ("x + u*w", "u*w", "the input 'u' enters non-linearly through u*w"),
    ("3*u^2", "u^2", "the input 'u' enters non-linearly through u^2"),
    ("x/(u + 1)", "x/(u + 1)", "the input 'u' enters non-linearly through x/(u + 1)"),
    ("sin(x + 2*d)", "sin(x + 2*d)",
     "the disturbance 'd' enters non-linearly through sin(x + 2*d)"),
    ("cos(u^2)", "u^2", "the input 'u' enters non-linearly through u^2"),
])
def test_affine_decompose_errors_name_the_term_at_its_span(text, term, message) -> None:
    with pytest.raises(CompileError) as info:
        affine_decompose(expr(text, INPUTS, {"L": 2.5}), ["u", "w", "d", "delta"], hint="H")
    assert info.value.message == message
    assert info.value.span == col(text, term)
    assert info.value.hint == "H"
