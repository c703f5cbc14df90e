"""to_jax against numpy on random points, broadcasting, integer powers."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyspect_compiler.dynamics import to_jax

from .exprs import expr

CASES = [
    ("v*cos(theta) - 2*sin(theta)^2", lambda v, theta: v * np.cos(theta) - 2 * np.sin(theta) ** 2),
    ("v*tan(theta/3)/2.5", lambda v, theta: v * np.tan(theta / 3) / 2.5),
    ("sqrt(abs(v)) + exp(-theta^2)", lambda v, theta: np.sqrt(np.abs(v)) + np.exp(-theta**2)),
    ("min(v, theta) - max(v, 2*theta)",
     lambda v, theta: np.minimum(v, theta) - np.maximum(v, 2 * theta)),
    ("v^3 + theta^-2", lambda v, theta: v**3 + theta**-2.0),
    ("(v^2 + 1)^0.5 - -v", lambda v, theta: (v**2 + 1) ** 0.5 + v),
    ("2^theta / (1 + v^4)", lambda v, theta: 2**theta / (1 + v**4)),
]


@pytest.mark.parametrize("text, reference", CASES)
def test_to_jax_matches_numpy(text: str, reference) -> None:
    rng = np.random.default_rng(2)
    v, theta = rng.uniform(-3, 3, 500), rng.uniform(-3, 3, 500)
    got = np.asarray(to_jax(expr(text))({"v": v, "theta": theta}))
    np.testing.assert_allclose(got, reference(v, theta), rtol=2e-5, atol=2e-5)


@settings(max_examples=50, deadline=None)
@given(st.floats(-10, 10), st.integers(0, 7))
def test_integer_power_of_negative_base_is_exact_in_sign(base: float, n: int) -> None:
    got = float(to_jax(expr(f"x^{n}"))({"x": np.float32(base)}))
    assert got == pytest.approx(np.float32(base) ** n, rel=1e-5, abs=1e-6)


def test_results_broadcast_like_numpy() -> None:
    fn = to_jax(expr("x*y + 1"))
    out = fn({"x": np.arange(3.0).reshape(3, 1), "y": np.arange(4.0).reshape(1, 4)})
    assert out.shape == (3, 4)
    np.testing.assert_allclose(out, np.arange(3.0)[:, None] * np.arange(4.0)[None, :] + 1)


def test_constant_expression_is_a_scalar() -> None:
    assert np.asarray(to_jax(expr("2*3 - 1"))({})).shape == ()
    assert float(to_jax(expr("2*3 - 1"))({})) == 5.0
