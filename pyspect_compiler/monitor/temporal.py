"""The temporal operators on sampled traces, vectorized over N traces.

Every operator is written with one primitive, `first_from(mask)`: for each trace
and sample k, the first sample k' >= k where mask holds (K if none), a backward
running minimum. Unbounded operators compare such indices; a windowed operator
(F[a,b], G[a,b], U[a,b], R[a,b]) compares them with the window's ends, the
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


def window_ends(times: np.ndarray, window: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) per sample k: the first sample at or after t_k + a (K if none) and the last
    at or before min(t_k + b, T); the window is empty where lo > hi."""
    a, b = window
    eps = 1e-9 * max(1.0, float(times[-1]))
    lo = np.searchsorted(times, times + a - eps, side="left")
    hi = np.searchsorted(times, times + b + eps, side="right") - 1
    return lo, hi


def _at(index: np.ndarray, where: np.ndarray) -> np.ndarray:
    """index[n, where[k]] (where may be K: then K, "none")."""
    k = index.shape[1]
    padded = np.concatenate([index, np.full((index.shape[0], 1), k)], axis=1)
    return padded[:, np.minimum(where, k)]


def always_within(a: np.ndarray, box: np.ndarray, ends) -> np.ndarray:
    """G[a,b] φ at k: φ at every window sample, in the box from k to the window's end."""
    lo, hi = ends
    return (_at(first_from(~a), lo) > hi) & (first_from(~box) > hi)


def until_within(a: np.ndarray, b: np.ndarray, ends) -> np.ndarray:
    """a U[a,b] b at k: b at some window sample k', a on k..k'-1."""
    lo, hi = ends
    return _at(first_from(b), lo) <= np.minimum(hi, first_from(~a))


def release_within(a: np.ndarray, b: np.ndarray, box: np.ndarray, ends) -> np.ndarray:
    """a R[a,b] b at k: b at every window sample up to the first sample r >= k with a
    (inclusive), in the box from k to min(r, the window's end)."""
    lo, hi = ends
    last = np.minimum(hi, first_from(a))
    return (_at(first_from(~b), lo) > last) & (first_from(~box) > last)


BINARY = {"U": until, "W": weak_until, "R": release}
