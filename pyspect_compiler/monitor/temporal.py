"""The temporal operators on sampled traces, vectorized over N traces.

Every operator is written with one primitive, `first_from(mask)`: for each trace
and sample k, the first sample k' >= k where mask holds (K if none), a backward
running minimum. Unbounded operators compare such indices; a windowed operator
(DESIGN §12: F[a,b], G[a,b], U[a,b]) compares them with the window's ends, the
first and last sample with t_k + a <= t_k' <= min(t_k + b, T), found once per k
by `np.searchsorted(times, times + a)`: no new recursion is needed.

Arrays are (N, K) bool; every operand already lies in the box (a leaf is
intersected with it), so "φ holds at k" implies "the state is in the box at k".
"""

from __future__ import annotations

import numpy as np


def first_from(mask: np.ndarray) -> np.ndarray:
    """(N, K) int: the first k' >= k with mask[n, k'], or K where there is none."""
    k = mask.shape[1]
    index = np.where(mask, np.arange(k), k)
    return np.minimum.accumulate(index[:, ::-1], axis=1)[:, ::-1]


def always(a: np.ndarray) -> np.ndarray:
    """G a at k: a at every sample k..K-1."""
    return first_from(~a) == a.shape[1]


def until(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a U b at k: b at some k' >= k, a at k..k'-1 (b may come at the last sample)."""
    reach = first_from(b)
    return (reach < b.shape[1]) & (reach <= first_from(~a))


def weak_until(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a W b = (a U b) | G a: b comes no later than a first fails (never failing included)."""
    return first_from(b) <= first_from(~a)


def release(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a R b = b W (a & b): b holds up to and including the first sample where a & b does."""
    return first_from(a & b) <= first_from(~b)


def next_step(a: np.ndarray, box: np.ndarray, strong: bool) -> np.ndarray:
    """X a at k: in the box at k and a at k+1. At the last sample there is no next step:
    the strong next is false there, the weak next (from `!X`) true."""
    later = np.empty_like(a)
    later[:, :-1] = a[:, 1:]
    later[:, -1] = not strong
    return box & later


BINARY = {"U": until, "W": weak_until, "R": release}
