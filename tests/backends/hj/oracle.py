"""hj_reachability as an oracle (tests only): the same problems on its solver."""

from __future__ import annotations

import hj_reachability as hj
import jax.numpy as jnp
import numpy as np

# our accuracy -> hj_reachability's preset (same spatial scheme and TVD-RK order)
PRESETS = {"first": "low", "eno2": "medium", "weno3": "high", "weno5": "very_high"}
INTEGRATOR = {"first": "rk1", "eno2": "rk2", "weno3": "rk3", "weno5": "rk3"}


class DoubleIntegrator(hj.ControlAndDisturbanceAffineDynamics):
    def __init__(self, a_max: float = 1.0):
        box = hj.sets.Box(jnp.array([-a_max]), jnp.array([a_max]))
        none = hj.sets.Box(jnp.zeros(1), jnp.zeros(1))
        super().__init__("min", "max", box, none)

    def open_loop_dynamics(self, state, time):
        return jnp.array([state[1], 0.0])

    def control_jacobian(self, state, time):
        return jnp.array([[0.0], [1.0]])

    def disturbance_jacobian(self, state, time):
        return jnp.zeros((2, 1))


def grid(lo, hi, shape) -> hj.Grid:
    return hj.Grid.from_lattice_parameters_and_boundary_conditions(
        hj.sets.Box(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)), tuple(shape))


class BackwardSolver:
    """hj_reachability built once, as its users run it.

    The dynamics, the settings and the postprocessor are made here, once:
    `hj.solve` is jitted with the dynamics as a static argument and the
    postprocessor among the settings' static fields, so building either anew
    per call (as a throwaway wrapper would) retraces and recompiles every time.
    post(time_to_go, v) is applied after every step; hj_reachability's own
    time runs 0 .. -T, so its t is minus the time to go.
    """

    def __init__(self, hj_grid, accuracy: str, horizon: float, samples: int, post) -> None:
        self.grid = hj_grid
        self.settings = hj.SolverSettings.with_accuracy(
            PRESETS[accuracy], value_postprocessor=lambda t, v: post(-t, v))
        self.dynamics = DoubleIntegrator()
        self.times = jnp.asarray(np.linspace(0.0, -horizon, samples))

    def __call__(self, initial, hj_grid=None):
        """Values at t = 0, dt, ..., T (our time order), as a JAX array.

        Inside a user's own jit, pass the grid as a traced argument (else its
        arrays are constants that XLA spends seconds folding)."""
        values = hj.solve(self.settings, self.dynamics, self.grid if hj_grid is None else hj_grid,
                          self.times, initial, progress_bar=False)
        return values[::-1]


def solve_backward(hj_grid, accuracy: str, horizon: float, samples: int, initial, post):
    """Values at t = 0, dt, ..., T (our time order) of one backward solve from T."""
    return np.asarray(BackwardSolver(hj_grid, accuracy, horizon, samples, post)(initial))


def interpolate_tube(tube, horizon: float, time_to_go):
    """A (samples, *grid) tube in our time order, read at a traced time to go."""
    samples = tube.shape[0]
    position = jnp.clip((horizon - time_to_go) / horizon * (samples - 1), 0, samples - 1)
    k = jnp.clip(jnp.floor(position).astype(int), 0, samples - 2)
    w = position - k
    tube = jnp.asarray(tube)
    return (1 - w) * tube[k] + w * tube[k + 1]


def air3d_solver(lo, hi, shape, horizon: float, radius: float = 5.0):
    """hj_reachability's quickstart, built once: a callable returning the Air3D capture
    set's backward reachable tube at t = 0 (V <= 0: the pursuer can capture within
    `horizon`), heading axis periodic, WENO5 + TVD-RK3 ("very_high"), its default boundary
    (extrapolation away from zero). Grid, dynamics and settings are made here once, so a
    second call reuses the compiled `hj.step` (its jit keys on them)."""
    hj_grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(
        hj.sets.Box(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)), tuple(shape),
        periodic_dims=2)
    capture = jnp.linalg.norm(hj_grid.states[..., :2], axis=-1) - radius
    settings = hj.SolverSettings.with_accuracy(
        "very_high", hamiltonian_postprocessor=hj.solver.backwards_reachable_tube)
    dynamics = hj.systems.Air3d()

    def solve() -> np.ndarray:
        values = hj.step(settings, dynamics, hj_grid, 0.0, capture, -horizon,
                         progress_bar=False)
        return np.asarray(values.block_until_ready())

    return solve


def air3d_brt(lo, hi, shape, horizon: float, radius: float = 5.0) -> np.ndarray:
    return air3d_solver(lo, hi, shape, horizon, radius)()


def sign_agreement(safe: np.ndarray, brt: np.ndarray) -> float:
    """Share of grid points where `safe` (V <= 0 inside) is the complement of the BRT."""
    return float(np.mean((np.asarray(safe) <= 0) == (np.asarray(brt) > 0)))
