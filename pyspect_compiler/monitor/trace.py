"""Sampled trajectories, checked and prepared for the monitor.

A batch of N traces shares one time axis: `times` (K,), strictly increasing,
the last sample at the horizon; `states` (N, K, n_states) in declaration order.
The state box is the universe: `in_box` says, per trace and sample, whether the
state lies in it. Which axes the box constrains is one function (`bounds_axis`),
so that a new kind of axis (`open`: a computational window of an unbounded axis)
only needs a line there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..diagnostics import CompileError
from ..frontend import ast as A

# A trajectory must end at the horizon; float time axes built by arange/cumsum
# land within rounding of it, never as far as this relative tolerance.
HORIZON_RTOL = 1e-6


@dataclass(frozen=True)
class Trace:
    """N sampled trajectories on one time axis, as the monitor reads them."""

    times: np.ndarray   # (K,) float
    values: np.ndarray  # (N, K, n) float; periodic axes wrapped into their interval
    in_box: np.ndarray  # (N, K) bool: inside the state box (the universe)
    index: dict[str, int]  # state name -> axis

    @property
    def shape(self) -> tuple[int, int]:
        return self.in_box.shape


def bounds_axis(var: A.VarDecl) -> bool:
    """Whether leaving [lo, hi] on this axis leaves the universe.

    A periodic axis wraps around instead; an `open` axis (a window of an
    unbounded axis, docs/semantics.md, "Semantics") may be left. `open` is read with getattr because
    the front end gains that field later; until then every axis has open=False.
    """
    return not var.periodic and not getattr(var, "open", False)


def system_of(spec_file: A.SpecFile) -> A.System:
    if spec_file.system is None:
        raise CompileError("the spec file declares no system, so a trajectory has no states",
                           spec_file.span, hint="declare `system NAME { state ...; }`")
    return spec_file.system


def make_trace(spec_file: A.SpecFile, times: np.ndarray, states: np.ndarray,
               batch: bool = True) -> Trace:
    """The checked Trace of `states` (N, K, n), or of one trajectory (K, n) if not batch,
    sampled at `times` (K,); ValueError if misshapen."""
    system = system_of(spec_file)
    times = check_times(times, spec_file.horizon)
    states = np.asarray(states, dtype=float)
    n, k = len(system.states), times.shape[0]
    names = ", ".join(v.name for v in system.states)
    if states.ndim != (3 if batch else 2) or states.shape[-2:] != (k, n):
        expected = f"(N, K, n) = (N, {k}, {n})" if batch else f"(K, n) = ({k}, {n})"
        other = {(True, 2): " (use monitor for one trajectory)",
                 (False, 3): " (use monitor_batch for (N, K, n))"}.get((batch, states.ndim), "")
        raise ValueError(f"states must have shape {expected} (K = len(times) samples of the "
                         f"states {names}), got {states.shape}{other}")
    states = states if batch else states[None]
    values = states.copy()
    in_box = np.ones(states.shape[:2], dtype=bool)
    for i, var in enumerate(system.states):
        axis = states[:, :, i]
        if var.periodic:
            values[:, :, i] = var.lo + np.mod(axis - var.lo, var.hi - var.lo)
        # a diverged (inf/nan) state is in no set: nan fails both bounds
        in_box &= ((axis >= var.lo) & (axis <= var.hi)) if bounds_axis(var) else np.isfinite(axis)
    index = {v.name: i for i, v in enumerate(system.states)}
    return Trace(times, values, in_box, index)


def check_times(times: np.ndarray, horizon: float | None) -> np.ndarray:
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.shape[0] < 1:
        raise ValueError(f"times must be a 1-D array of K >= 1 samples, got shape {times.shape}")
    if not np.isfinite(times).all() or (np.diff(times) <= 0).any():
        raise ValueError("times must be finite and strictly increasing")
    if horizon is not None and abs(times[-1] - horizon) > HORIZON_RTOL * max(1.0, abs(horizon)):
        raise ValueError(f"the last sample must be at the horizon {horizon:g}, got "
                         f"{times[-1]:g}: a shorter trace would leave obligations unchecked")
    return times
