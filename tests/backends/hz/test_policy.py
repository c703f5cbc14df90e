"""The hz NodeController (runtime/policy.py) on specs/double_integrator.spec, horizon
shortened to 10 s (N = 20 steps of dt = 0.5): every check is against an independent
LP over the remaining inputs (oracles.py), never against the tube itself."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest
from scipy.optimize import linprog

from pyspect_compiler.backends.hz import runtime as rt
from pyspect_compiler.backends.hz.runtime import policy
from pyspect_compiler.backends.hz.runtime.inner import inner_polytope, inside_polytope
from pyspect_compiler.backends.hz.runtime.policy import SteeringError
from pyspect_compiler.backends.hz.runtime.sets import NotErodible
from pyspect_compiler.backends.policy import NodeController
from pyspect_compiler.compiler import compile_spec

from .oracles import double_integrator, lp_feasible, lp_max_ray, stay_lp

SPEC = pathlib.Path(__file__).parents[3] / "specs" / "double_integrator.spec"
STEPS, DT = 20, 0.5
BOX_LO, BOX_HI = np.array([-100.0, -10.0]), np.array([100.0, 10.0])
P_LO, P_HI = np.array([-50.0, -10.0]), np.array([50.0, 10.0])


@pytest.fixture(scope="module")
def realized(tmp_path_factory):
    """spec name -> (its node name, its result). The generated program returns the roots
    under the spec names, so those name the nodes: the controller reruns the program
    with eroded predicates (policy.py) and finds its nodes by these names."""
    text = SPEC.read_text().replace("horizon 40;", f"horizon {STEPS * DT:g};")
    assert text != SPEC.read_text()
    path = tmp_path_factory.mktemp("spec") / "double_integrator.spec"
    path.write_text(text)
    results = compile_spec(str(path), "hz").run()
    return {spec: (spec, results[spec]) for spec in ("safe", "recur")}


def _controller(realized, spec: str):
    node, res = realized[spec]
    return node, rt.controller(res.ctx, {node: res})


@pytest.fixture(scope="module")
def controllers(realized):
    return {spec: _controller(realized, spec) for spec in realized}


def _bounds(spec: str):
    """The constraint on z_j of each spec over a trace of `steps` steps (j = 0..steps)."""
    if spec == "safe":                                   # G p: p at every step
        return lambda steps: (lambda j: P_LO, lambda j: P_HI)
    return lambda steps: (lambda j: P_LO if j == steps else BOX_LO,   # G F p: the box, p at N
                          lambda j: P_HI if j == steps else BOX_HI)


def _oracle(spec: str, k: int, erosion: float = 0.0):
    """The exact LP of 'z_k satisfies the spec over the remaining N - k steps', with
    every bound moved inwards by `erosion` of the state box's widths."""
    left = STEPS - k
    lo, hi = _bounds(spec)(left)
    e = erosion * (BOX_HI - BOX_LO)
    return stay_lp(double_integrator(DT), left, lambda j: lo(j) + e, lambda j: hi(j) - e)


def _satisfies(spec: str, k: int, z: np.ndarray) -> bool:
    """z_k satisfies the spec over the remaining steps (at k = N: the last step's bounds)."""
    if k == STEPS:
        lo, hi = (f(0) for f in _bounds(spec)(0))
        return bool(np.all((z >= lo - 1e-9) & (z <= hi + 1e-9)))
    return lp_feasible(*_oracle(spec, k), z)


def _inside_states(spec: str, count: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    Au, Az, rhs = _oracle(spec, 0)
    states = []
    while len(states) < count:
        z = rng.uniform(BOX_LO, BOX_HI)
        if lp_feasible(Au, Az, rhs, z):
            states.append(z)
    return np.array(states)


def _boundary_state(spec: str, direction: np.ndarray, shrink: float) -> np.ndarray:
    Au, Az, rhs = _oracle(spec, 0)
    return shrink * lp_max_ray(Au, Az, rhs, direction) * direction


def _first_input_range(spec: str, z: np.ndarray, sense: float, erosion: float = 0.0
                       ) -> float:
    """min (sense = 1) or max (sense = -1) of u_0 over all feasible input sequences."""
    Au, Az, rhs = _oracle(spec, 0, erosion)
    cost = np.zeros(Au.shape[1])
    cost[0] = sense
    res = linprog(cost, A_ub=Au, b_ub=rhs - Az @ z, bounds=(-1, 1), method="highs")
    assert res.status == 0
    return float(res.x[0])


def test_is_a_node_controller(controllers):
    _node, ctl = controllers["safe"]
    assert isinstance(ctl, NodeController)
    assert ctl.control_period == DT
    np.testing.assert_allclose(ctl.times, np.arange(STEPS + 1) * DT)
    assert ctl.adversary("safe", 0.0, np.zeros((3, 2)), np.zeros((3, 1))).shape == (3, 0)


@pytest.mark.parametrize("spec", ["safe", "recur"])
def test_inside_matches_the_exact_lp(controllers, spec):
    node, ctl = controllers[spec]
    rng = np.random.default_rng(1)
    z = rng.uniform(BOX_LO * 1.1, BOX_HI * 1.1, size=(40, 2))
    Au, Az, rhs = _oracle(spec, 0)
    expected = np.array([np.all((p >= BOX_LO) & (p <= BOX_HI)) and lp_feasible(Au, Az, rhs, p)
                         for p in z])
    assert 0 < expected.sum() < len(z)
    np.testing.assert_array_equal(ctl.inside(node, 0.0, z), expected)
    values = ctl.value(node, 0.0, z)
    assert np.all(values[expected] == 0) and np.all(values[~expected] > 0)


@pytest.mark.parametrize("spec", ["safe", "recur"])
def test_steered_states_stay_in_the_tube(controllers, spec):
    """From states inside S_0, steer + step keeps z_k in S_k (by the exact LP) for every k."""
    node, ctl = controllers[spec]
    z = _inside_states(spec, 6)
    # states on the boundary too, where the least-norm input has to brake hard
    z = np.vstack([z, _boundary_state(spec, np.array([40.0, 6.0]), 0.999),
                   _boundary_state(spec, np.array([-40.0, -8.0]), 0.999)])
    trace = [z]
    for k in range(STEPS):
        u = ctl.steer(node, k * DT, z)
        assert u.shape == (len(z), 1) and np.all(np.abs(u) <= 1.0)
        z = ctl.step(k * DT, z, u, np.zeros((len(z), 0)), DT)
        trace.append(z)
        assert all(_satisfies(spec, k + 1, p) for p in z), f"left the tube at step {k + 1}"
        # the controller agrees, though least-norm inputs ride the boundary (to ~1e-13)
        assert ctl.inside(node, (k + 1) * DT, z).all()
    trace = np.array(trace)                                   # (N + 1, states, 2)
    x = trace[..., 0]
    # the spec itself, compared exactly as a monitor does: the policy keeps a margin
    # (policy.EROSION), so rounding on the boundary cannot decide the verdict
    if spec == "safe":
        assert np.all(np.abs(x) <= 50)
    else:
        assert np.all(np.abs(x[-1]) <= 50) and np.all(np.abs(x) <= 100)
    assert np.abs(x).max() > 50 - 1e-3 if spec == "safe" else np.abs(x[-1]).max() > 50 - 1e-3


def test_least_norm_input_is_zero_deep_inside(controllers):
    for spec in ("safe", "recur"):
        node, ctl = controllers[spec]
        u = ctl.steer(node, 0.0, np.array([[0.0, 0.0], [10.0, -1.0], [-20.0, 2.0]]))
        np.testing.assert_array_equal(u, 0.0)


def test_least_norm_input_matches_the_lp(controllers):
    """Near the boundary |u_0| is the least over every input sequence that keeps the
    spec with the policy's margin (every bound eroded by policy.EROSION of the box)."""
    node, ctl = controllers["safe"]
    e = policy.EROSION
    for direction in (np.array([40.0, 6.0]), np.array([-30.0, -9.0]), np.array([45.0, 2.0])):
        z = _boundary_state("safe", direction, 0.999)
        u = ctl.steer(node, 0.0, z[None])[0, 0]
        lo, hi = _first_input_range("safe", z, 1.0, e), _first_input_range("safe", z, -1.0, e)
        least = 0.0 if lo <= 0 <= hi else (lo if lo > 0 else hi)
        assert u != 0.0
        assert u == pytest.approx(least, abs=1e-6)


def test_admissible_inputs(controllers):
    node, ctl = controllers["safe"]
    deep = ctl.admissible(node, 0.0, np.array([0.0, 0.0]))
    assert deep.inside and not deep.empty
    np.testing.assert_allclose([deep.lo[0], deep.hi[0]], [-1.0, 1.0])
    # on the boundary with v > 0 only braking: a one-sided interval [-1, hi], hi < 0
    z = _boundary_state("safe", np.array([40.0, 6.0]), 0.9999)
    edge = ctl.admissible(node, 0.0, z)
    assert edge.inside and edge.lo[0] == pytest.approx(-1.0) and edge.hi[0] < 0
    assert edge.hi[0] == pytest.approx(_first_input_range("safe", z, -1.0), abs=1e-6)
    assert edge.input_names == ("u",)


def test_outside_states_get_no_input(controllers):
    node, ctl = controllers["safe"]
    z = _boundary_state("safe", np.array([40.0, 6.0]), 1.01)
    assert not ctl.inside(node, 0.0, z[None])[0]
    with pytest.raises(SteeringError, match=r"outside the set of safe at t = 0"):
        ctl.steer(node, 0.0, np.vstack([[0.0, 0.0], z]))
    adm = ctl.admissible(node, 0.0, z)
    assert not adm.inside and adm.empty and np.all(np.isnan(adm.lo))


def test_inactive_rows_are_not_solved(controllers):
    node, ctl = controllers["safe"]
    outside = _boundary_state("safe", np.array([40.0, 6.0]), 1.01)
    z, active = np.vstack([outside, [0.0, 0.0]]), np.array([False, True])
    u = ctl.steer(node, 0.0, z, active=active)          # no SteeringError for row 0
    assert u[1, 0] == 0.0
    np.testing.assert_array_equal(ctl.inside(node, 0.0, z, active=active), [False, True])
    assert ctl.value(node, 0.0, z, active=active)[1] == 0.0
    assert ctl.margin(node, z) is None


def test_step_is_the_exact_zoh_model(controllers):
    _node, ctl = controllers["safe"]
    z, u = np.array([[1.0, 2.0], [-3.0, 0.5]]), np.array([[0.5], [-1.0]])
    one = ctl.step(0.0, z, u, np.zeros((2, 0)), DT)
    x, v = z[:, 0], z[:, 1]
    np.testing.assert_allclose(one[:, 0], x + v * DT + u[:, 0] * DT ** 2 / 2)
    np.testing.assert_allclose(one[:, 1], v + u[:, 0] * DT)
    two = ctl.step(0.0, z, u, np.zeros((2, 0)), 2 * DT)     # held over two steps
    np.testing.assert_allclose(two[:, 0], x + v * 2 * DT + u[:, 0] * (2 * DT) ** 2 / 2)
    with pytest.raises(ValueError, match="whole multiples of dt = 0.5"):
        ctl.step(0.0, z, u, np.zeros((2, 0)), 0.3)


def test_after_the_horizon_nothing_is_steered(controllers):
    node, ctl = controllers["safe"]
    np.testing.assert_array_equal(ctl.steer(node, STEPS * DT, np.array([[49.0, 9.0]])), 0.0)


def test_pre_lands_in_its_target():
    """X q: the steered next state is in q (not merely in the pre tube's next set)."""
    system = double_integrator(DT)
    ctx = rt.HZContext(system, horizon=4 * DT)
    q = rt.box(ctx, {"x": (10, 12), "v": (0, 1)})
    nxt = rt.pre(ctx, q, strong=True)
    ctl = rt.controller(ctx, {"%1": nxt})
    z = np.array([[9.5, 1.5], [10.5, 0.0], [11.8, -0.3]])
    assert ctl.inside("%1", 0.0, z).all()
    after = ctl.step(0.0, z, ctl.steer("%1", 0.0, z), np.zeros((3, 0)), DT)
    assert np.all((after >= [10 - 1e-9, -1e-9]) & (after <= [12 + 1e-9, 1 + 1e-9]))
    assert not ctl.inside("%1", 0.0, np.array([[0.0, 0.0]]))[0]


def test_a_state_within_the_margin_is_still_steered(realized, monkeypatch):
    """Within the margin of the boundary steer falls back to the exact set. The real
    margin (1e-6 of the box) is near the solver's tolerance: the test widens it to 1 %."""
    monkeypatch.setattr(policy, "EROSION", 0.01)
    node, ctl = _controller(realized, "safe")
    assert len(ctl._targets(node, 0)) == 2
    z = _boundary_state("safe", np.array([40.0, 6.0]), 0.999)[None]
    u = ctl.steer(node, 0.0, z)
    assert u[0, 0] == pytest.approx(_first_input_range("safe", z[0], -1.0), abs=1e-6)
    assert ctl.inside(node, DT, ctl.step(0.0, z, u, np.zeros((1, 0)), DT))[0]


def test_inner_polytope_lies_inside_the_set(realized):
    """The u = 0 certificate (inner.py): every point of the polygon is in S_1 by the exact LP."""
    node, res = realized["safe"]
    S1 = res.value.sets[1]
    polytope = inner_polytope(S1, (BOX_HI - BOX_LO) / 2, batch=512)
    assert polytope is not None
    z = np.random.default_rng(3).uniform(BOX_LO, BOX_HI, size=(300, 2))
    certified = inside_polytope(polytope, z)
    oracle = _oracle("safe", 1)
    truth = np.array([lp_feasible(*oracle, p) for p in z])
    assert np.all(truth[certified])
    assert certified.sum() >= 0.9 * truth.sum()       # 96 directions: a tight polygon


def test_large_batches_coast_without_a_solve_and_get_the_same_inputs(controllers, monkeypatch):
    monkeypatch.setattr(policy, "MIN_BATCH", 32)              # 40 states count as large
    node, ctl = controllers["recur"]
    z = _inside_states("recur", 40, seed=4)
    fast = ctl.steer(node, 0.0, z)
    S = ctl._targets(node, 0)[0]                                # the eroded S_1
    assert ("inner_polytope", 24) in S.cache                    # the certificate was used
    monkeypatch.setattr(policy, "MIN_BATCH", 10 ** 9)
    np.testing.assert_allclose(ctl.steer(node, 0.0, z), fast, atol=1e-9)
    assert np.sum(fast == 0) > 0


def test_until_with_binaries_arrives_strictly_inside_its_target():
    """`safe U home` of specs/discrete_next.spec (an until tube: binaries, MILPs): steered
    until in home, every trace reaches home and is safe before, compared exactly. The
    least-norm input arrives on home's boundary; only the eroded tube's margin keeps
    the solver's tolerance from deciding the verdict."""
    path = pathlib.Path(__file__).parents[3] / "specs" / "discrete_next.spec"
    res = compile_spec(str(path), "hz", spec="park").run()["park"]
    ctl = rt.controller(res.ctx, {"park": res})
    z = np.random.default_rng(5).uniform([-8, -2], [8, 2], size=(60, 2))
    z = z[ctl.inside("park", 0, z)][:8]
    assert len(z) == 8 and res.value.sets[0].ngb > 0
    home = np.zeros(len(z), dtype=bool)
    for k in range(res.ctx.steps + 1):
        home |= (np.abs(z[:, 0]) <= 1) & (np.abs(z[:, 1]) <= 0.5)
        assert np.all(home | (np.abs(z[:, 0]) <= 8))
        if home.all() or k == res.ctx.steps:
            break
        u = ctl.steer("park", k, z, active=~home)
        z = np.where(home[:, None], z, ctl.step(k, z, u, np.zeros((len(z), 0)), 1.0))
    assert home.all()


def test_eroded_predicates():
    """HZContext(erosion=e): boxes, halfspaces and the state box shrink by e of the box."""
    ctx = rt.HZContext(double_integrator(DT), horizon=DT, erosion=0.01)   # 2 in x, 0.2 in v
    np.testing.assert_allclose(ctx.state_box.box[0], [-98.0, -9.8])
    np.testing.assert_allclose(rt.box(ctx, {"x": (-50, 50)}).box[1], [48.0, 9.8])
    h = rt.halfspace(ctx, {"x": 1.0, "v": -2.0}, 10.0)       # x - 2 v <= 10 - (2 + 0.4)
    assert rt.HZContext(double_integrator(DT), DT).erode_by.tolist() == [0.0, 0.0]
    inside = rt.controller(ctx, {"h": h}).inside
    assert inside("h", 0, np.array([[7.6, 0.0]]))[0]
    assert not inside("h", 0, np.array([[7.7, 0.0]]))[0]
    with pytest.raises(NotErodible):
        rt.complement(ctx, h)
