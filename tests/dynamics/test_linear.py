"""(A, B, c) extraction, exact ZOH against closed forms, and the HZ rejections."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler.diagnostics import CompileError, Span
from pyspect_compiler.dynamics import linear_matrices, linear_system, zoh

from .exprs import FILE, col, system

DOUBLE_INTEGRATOR = dict(states={"x": (-100, 100), "v": (-10, 10)},
                         equations={"x": "v", "v": "u"}, inputs={"u": (-1, 1)})


def test_double_integrator_matrices() -> None:
    A, B, c = linear_matrices(system(**DOUBLE_INTEGRATOR))
    np.testing.assert_array_equal(A, [[0, 1], [0, 0]])
    np.testing.assert_array_equal(B, [[0], [1]])
    np.testing.assert_array_equal(c, [0, 0])
    assert A.dtype == B.dtype == c.dtype == np.float64


@pytest.mark.parametrize("dt", [0.1, 0.5, 2.0])
def test_double_integrator_zoh_matches_closed_form(dt: float) -> None:
    sys = linear_system(system(**DOUBLE_INTEGRATOR), dt)
    np.testing.assert_allclose(sys.A, [[1, dt], [0, 1]], atol=1e-14)
    np.testing.assert_allclose(sys.B, [[dt**2 / 2], [dt]], atol=1e-14)
    np.testing.assert_allclose(sys.c, [0, 0], atol=1e-14)
    assert sys.dt == dt and sys.state_names == ("x", "v") and sys.input_names == ("u",)
    np.testing.assert_array_equal(sys.state_lo, [-100, -10])
    np.testing.assert_array_equal(sys.u_hi, [1])


def test_coefficients_constants_and_offsets() -> None:
    sys = system(states={"x": (-1, 1), "y": (-1, 1)},
                 equations={"x": "-(2*x - y)/k + 3*u - 1", "y": "k*(x - u) + 0.5*y + 2*k"},
                 inputs={"u": (-1, 1)}, consts={"k": 4.0})
    A, B, c = linear_matrices(sys)
    np.testing.assert_allclose(A, [[-0.5, 0.25], [4, 0.5]])
    np.testing.assert_allclose(B, [[3], [-4]])
    np.testing.assert_allclose(c, [-1, 8])


def test_zoh_of_a_rotation_with_offset_matches_closed_form() -> None:
    # x' = y, y' = -x + u + 1: Ad is a rotation, and Bd = cd = [1 - cos dt, sin dt]
    A, B, c = np.array([[0.0, 1], [-1, 0]]), np.array([[0.0], [1]]), np.array([0.0, 1])
    dt = 0.7
    Ad, Bd, cd = zoh(A, B, c, dt)
    np.testing.assert_allclose(Ad, [[np.cos(dt), np.sin(dt)], [-np.sin(dt), np.cos(dt)]])
    np.testing.assert_allclose(Bd[:, 0], [1 - np.cos(dt), np.sin(dt)])
    np.testing.assert_allclose(cd, [1 - np.cos(dt), np.sin(dt)])


def test_zoh_of_a_stable_scalar_system() -> None:
    Ad, Bd, cd = zoh(np.array([[-2.0]]), np.array([[3.0]]), np.array([1.0]), 0.25)
    decay = np.exp(-0.5)
    np.testing.assert_allclose([Ad[0, 0], Bd[0, 0], cd[0]],
                               [decay, 3 * (1 - decay) / 2, (1 - decay) / 2])


def test_discrete_system_is_taken_as_written() -> None:
    sys = linear_system(system(states={"x": (-5, 5)}, equations={"x": "0.9*x + 0.1*u"},
                               inputs={"u": (-1, 1)}, kind="+"), dt=0.2)
    np.testing.assert_allclose(sys.A, [[0.9]])
    np.testing.assert_allclose(sys.B, [[0.1]])
    assert sys.dt == 0.2
    assert linear_system(system(states={"x": (-5, 5)}, equations={"x": "x"}, kind="+")).dt == 1.0


def test_nonlinear_term_is_named_at_its_span() -> None:
    text = "v*cos(theta)"
    sys = system(states={"x": (-1, 1), "theta": (-3, 3), "v": (0, 1)},
                 equations={"x": text, "theta": "u", "v": "0"}, inputs={"u": (-1, 1)})
    with pytest.raises(CompileError) as info:
        linear_matrices(sys)
    assert info.value.message == "the state 'theta' enters non-linearly through cos(theta)"
    assert info.value.span == col(text, "cos(theta)")
    assert info.value.hint == "the hz backend needs linear dynamics; use backend hj"


def test_product_of_state_and_input_is_rejected() -> None:
    text = "x + v*u"
    sys = system(states={"x": (-1, 1), "v": (0, 1)}, equations={"x": text, "v": "0"},
                 inputs={"u": (-1, 1)})
    with pytest.raises(CompileError) as info:
        linear_matrices(sys)
    assert info.value.message == "the state 'v' enters non-linearly through v*u"
    assert info.value.span == col(text, "v*u")


def test_disturbance_is_rejected_at_its_declaration() -> None:
    sys = system(states={"x": (-1, 1), "v": (-1, 1)}, equations={"x": "v", "v": "u + d"},
                 inputs={"u": (-1, 1)}, dists={"d": (-0.1, 0.1)})
    with pytest.raises(CompileError) as info:
        linear_system(sys, 0.5)
    assert info.value.message == ("the hz backend does not support disturbances yet (system"
                                  " `sys` declares disturbance `d`)")
    assert info.value.span == sys.disturbances[0].span == Span(FILE, 2, 1, 2, 10)


def test_time_varying_dynamics_are_rejected_at_t() -> None:
    text = "x + 2*t"
    sys = system(states={"x": (-1, 1)}, equations={"x": text})
    with pytest.raises(CompileError) as info:
        linear_matrices(sys)
    assert info.value.message == "the dynamics of 'x' depend on the time 't'"
    assert info.value.span == col(text, "t")


def test_non_positive_dt_is_a_compile_error() -> None:
    with pytest.raises(CompileError, match="dt must be positive"):
        linear_system(system(**DOUBLE_INTEGRATOR), 0.0)
