"""Bounded operators on hz against the exact oracle (window_oracle.py): every op, discrete
and zero-order hold, at t = 0 and near the horizon where the windows clip."""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.dynamics.model import LinearSystem

from .window_oracle import satisfies

BOX_LO, BOX_HI = np.array([-10.0, -2.0]), np.array([10.0, 2.0])
SYSTEMS = {  # (system block, horizon, unit: seconds per step)
    "zoh": ("x' = v; v' = u;", 4.0, 0.5),
    "discrete": ("x+ = x + v; v+ = v + u;", 8.0, 1.0),
}
PROPS = {"q": (np.array([-1.0, -0.5]), np.array([1.0, 0.5])),
         "s": (np.array([-6.0, -2.0]), np.array([6.0, 2.0]))}
# name: (spec text with windows in steps, the oracle's formula)
q, s = ("p", *PROPS["q"]), ("p", *PROPS["s"])
SPECS = {
    "f": ("F[{2}, {6}] q", ("F", 2, 6, q)),
    "g": ("G[{2}, {4}] s", ("G", 2, 4, s)),
    "ut": ("s U[{2}, {6}] q", ("U", 2, 6, s, q)),
    "r": ("q R[{2}, {5}] s", ("R", 2, 5, q, s)),
    "nest": ("F[{0}, {3}] (q & G[{0}, {3}] s)", ("F", 0, 3, ("and", q, ("G", 0, 3, s)))),
}


def _system(kind: str) -> tuple[str, float, float]:
    eqs, horizon, unit = SYSTEMS[kind]
    return (f"system cart {{ state x in [-10, 10]; state v in [-2, 2]; input u in [-1, 1];"
            f" {eqs} }}\nprop q = x in [-1, 1] & v in [-0.5, 0.5];\nprop s = x in [-6, 6];\n"
            f"horizon {horizon:g};\nbackend hz {{ dt = 0.5; }}\n"), horizon, unit


def _spec_text(template: str, unit: float) -> str:
    import re
    return re.sub(r"\{(\d+)\}", lambda m: f"{int(m[1]) * unit:g}", template)


@pytest.fixture(scope="module", params=sorted(SYSTEMS))
def realized(request):
    head, horizon, unit = _system(request.param)
    text = head + "".join(f"spec {n} = {_spec_text(t, unit)};\n" for n, (t, _) in SPECS.items())
    compiled = compile_spec(text, "hz")
    assert all(ok for ok, _ in compiled.accepted.values()), compiled.accepted
    assert {str(b.root.type.approx) for b in compiled.ir.blocks} == {"exact"}
    results = compiled.run()
    ctx = results[next(iter(SPECS))].ctx
    return ctx.system, ctx.steps, results


def _points(count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    near_dock = rng.uniform([-4, -2], [4, 2], size=(count // 2, 2))  # where answers differ
    anywhere = rng.uniform(BOX_LO, BOX_HI, size=(count - count // 2, 2))
    return np.vstack([near_dock, anywhere])


@pytest.mark.parametrize("name", sorted(SPECS))
def test_bounded_op_equals_the_exact_oracle(realized, name):
    system, N, results = realized
    formula = SPECS[name][1]
    mismatches, inside = [], 0
    for step in (0, N - 4, N - 1):  # N - 4 and N - 1: windows clipped by the horizon
        for z in _points(14, seed=step):
            got = results[name].contains(z, t=float(step * system.dt))
            want = satisfies(system, formula, z, step, N)
            inside += want
            if got != want:
                mismatches.append((step, z.tolist(), got, want))
    assert not mismatches, mismatches
    assert 0 < inside < 3 * 14  # the sample sees both sides of the set


def test_past_the_horizon_the_window_is_empty(realized):
    """F with its window past the horizon is false, G true (in the box up to T)."""
    system, N, results = realized
    z = np.zeros(2)
    assert not results["f"].contains(z, t=float((N - 1) * system.dt))
    assert results["g"].contains(z, t=float((N - 1) * system.dt))


def test_sliding_window_shares_chains_over_static_operands():
    """Over a static operand the until_for tube holds m + 1 distinct sets (the clipped
    windows), not one per step: the memo shares the suffixes of the chains."""
    from pyspect_compiler.backends.hz import runtime as rt

    system = LinearSystem(("x", "v"), ("u",), np.array([[1.0, 1.0], [0.0, 1.0]]),
                          np.array([[0.0], [1.0]]), np.zeros(2), BOX_LO, BOX_HI,
                          np.array([-1.0]), np.array([1.0]), 1.0)
    ctx = rt.HZContext(system, horizon=12)
    tube = rt.until_for(ctx, rt.box(ctx, {"x": (-1, 1)}), rt.universe(ctx), 4.0)
    assert len({id(S) for S in tube.sets}) == 5
