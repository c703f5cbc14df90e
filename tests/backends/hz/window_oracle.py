"""An exact oracle for bounded formulas over box props: the trace semantics unfolded into
a disjunction of LPs over the input sequence (docs/semantics.md, "Bounded operators").

A formula is a tuple: ("p", lo, hi) a box prop, ("and", f, g), ("or", f, g),
("F", a, b, f), ("G", a, b, f), ("U", a, b, f, g), ("R", a, b, f, g), windows in steps.
`disjuncts(f, t, N)` is a list of conjunctions, each a list of (step, lo, hi): z_0 satisfies
f at step t iff one conjunction is feasible for some inputs (with the state box at every
step it mentions, and at every step up to the window's end where the semantics say so).
"""

from __future__ import annotations

from itertools import product

import numpy as np

from .oracles import lp_feasible, unrolled

Conj = list[tuple[int, np.ndarray, np.ndarray]]


def _and(*parts: list[Conj]) -> list[Conj]:
    return [sum(combo, []) for combo in product(*parts)]


def disjuncts(f: tuple, t: int, N: int, box: tuple) -> list[Conj]:
    kind = f[0]
    if kind == "p":
        return [[(t, f[1], f[2])]]
    if kind == "and":
        return _and(disjuncts(f[1], t, N, box), disjuncts(f[2], t, N, box))
    if kind == "or":
        return disjuncts(f[1], t, N, box) + disjuncts(f[2], t, N, box)

    def stay(k0: int, k1: int) -> list[Conj]:
        return [[(k, *box) for k in range(k0, k1 + 1)]]

    a, b = f[1], f[2]
    window = range(t + a, min(t + b, N) + 1)
    if kind == "F":
        return [c for s in window for c in _and(stay(t, s), disjuncts(f[3], s, N, box))]
    if kind == "G":
        return _and(stay(t, min(t + b, N)), *(disjuncts(f[3], s, N, box) for s in window))
    if kind == "U":
        return [c for s in window for c in _and(
            stay(t, s), disjuncts(f[4], s, N, box), *(disjuncts(f[3], k, N, box)
                                                      for k in range(t, s)))]
    # R: the first release at s (psi at every window step up to s), or none (psi throughout)
    released = [c for s in range(t, min(t + b, N) + 1) for c in _and(
        stay(t, s), disjuncts(f[3], s, N, box),
        *(disjuncts(f[4], k, N, box) for k in window if k <= s))]
    return released + _and(stay(t, min(t + b, N)), *(disjuncts(f[4], k, N, box)
                                                     for k in window))


def satisfies(system, f: tuple, z0: np.ndarray, t: int, N: int) -> bool:
    """Whether some input sequence from z0 at step t makes f true (exact: one LP each)."""
    box = (np.asarray(system.state_lo, float), np.asarray(system.state_hi, float))
    steps = N - t
    Phi, Gamma, kappa = unrolled(system, steps)
    for conj in disjuncts(f, t, N, box):
        rows_u, rows_z, rhs = [], [], []
        for k, lo, hi in conj:
            j = k - t
            rows_u += [Gamma[j], -Gamma[j]]
            rows_z += [Phi[j], -Phi[j]]
            rhs += [hi - kappa[j], -(lo - kappa[j])]
        Au = np.vstack(rows_u) if steps else np.zeros((len(rhs) * system.n, 0))
        if steps == 0:
            if all(np.all(lo <= z0) and np.all(z0 <= hi) for _, lo, hi in conj):
                return True
            continue
        if lp_feasible(Au, np.vstack(rows_z), np.concatenate(rhs), z0,
                       float(system.u_lo[0]), float(system.u_hi[0])):
            return True
    return False
