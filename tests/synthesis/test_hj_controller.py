"""The hj controller on `G p` of the double integrator (41x41): inputs and admissible sets.

Ground truth (docs/semantics.md, "The paper's example"): (x, v) can stay in |x| <= 50
iff |x + v|v|/2| <= 50;
on the boundary with v > 0 the car must brake at full force.
"""

import numpy as np
import pytest

DI = "specs/double_integrator.spec"


def _boundary_state(policy, v: float) -> np.ndarray:
    """The state (x, v) with the root's V = 0 at t = 0, by bisection on x."""
    lo, hi = 0.0, 60.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        inside = policy.inside(np.array([[mid, v]]))[0]
        lo, hi = (mid, hi) if inside else (lo, mid)
    return np.array([lo, v])


@pytest.fixture(scope="module")
def safe(policies):
    return policies(DI, "safe")


def test_value_matches_the_result(safe):
    z = np.array([[0.0, 0.0], [45.0, 3.0], [-40.0, -5.0], [12.3, -4.4]])
    got = safe.controller.value("%0", 0.0, z)
    want = [safe.result.value_at(p) for p in z]
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-5)


def test_boundary_is_near_the_analytic_one(safe):
    for v in (2.0, 4.0, 6.0):
        x = _boundary_state(safe, v)[0]
        assert abs(x - (50 - v * v / 2)) < 3.0  # within about one cell (5 m) of the truth


def test_on_the_boundary_it_brakes_at_full_force(safe):
    z = np.stack([_boundary_state(safe, v) for v in (2.0, 4.0, 6.0)])
    u = safe.controller.steer("%0", 0.0, z)
    np.testing.assert_array_equal(u, -np.ones((3, 1)))
    mirrored = safe.controller.steer("%0", 0.0, -z)
    np.testing.assert_array_equal(mirrored, np.ones((3, 1)))


def test_deep_inside_every_input_is_admissible(safe):
    adm = safe.admissible({"x": 0.0, "v": 0.0})
    assert adm.inside and adm.lo[0] == -1.0 and adm.hi[0] == 1.0


def test_on_the_boundary_only_braking_is_admissible(safe):
    z = _boundary_state(safe, 3.0) - np.array([1e-3, 0.0])  # just inside
    adm = safe.admissible(z)
    assert adm.inside and adm.lo[0] == -1.0
    assert adm.hi[0] < 0.0                     # one-sided: braking inputs only
    assert adm.normal is not None and adm.normal[0] > 0.0   # the cut is u <= offset / a
    assert adm.hi[0] == pytest.approx(adm.offset / adm.normal[0])


def test_outside_the_set_nothing_is_admissible(safe):
    adm = safe.admissible({"x": 49.0, "v": 9.0})
    assert not adm.inside and adm.empty and np.isnan(adm.lo).all()


def test_step_integrates_the_double_integrator_exactly(safe):
    z = np.array([[1.0, 2.0], [-3.0, 0.5]])
    u = np.array([[1.0], [-0.5]])
    got = safe.controller.step(0.0, z, u, np.zeros((2, 0)), 0.7)
    want = np.stack([z[:, 0] + 0.7 * z[:, 1] + 0.245 * u[:, 0], z[:, 1] + 0.7 * u[:, 0]], 1)
    np.testing.assert_allclose(got, want, rtol=1e-5)


def test_margin_is_one_cell_of_slope(safe):
    # near x = 0, v = 0 V is |x| - 50 in x (slope 1) and flat in v: L h ~ the cell diagonal
    margin = safe.controller.margin("%0", np.array([[10.0, 0.1]]))[0]
    diagonal = np.hypot(200 / 40, 20 / 40)
    assert diagonal * 0.9 <= margin <= diagonal * 1.6
