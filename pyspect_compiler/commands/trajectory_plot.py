"""Pictures of closed-loop trajectories (the `plot` extra), with plot.py's helpers.

Two states: the trajectories over the spec's set at t = 0 (black: satisfied,
red: failed by the monitor). More states: the (x, y) view of the first two
states, as in the paper's Fig. 5, with obstacles (props the spec negates, such
as the slow car `d`) drawn at a few times next to the car's position then.
A trajectory is drawn until its spec is discharged (a reach's static target
reached): past that the spec does not constrain it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..frontend import ast as A
from ..outputs import save_figure
from ..plot import _draw, _matplotlib, color_of, parse_slice
from ..synthesis import Simulation

MAX_DRAWN = 200


def negated_props(formula: A.Formula) -> list[str]:
    """Props that appear under a `!` in the formula (obstacles, in the examples)."""
    found: list[str] = []

    def walk(f: A.Formula, negated: bool) -> None:
        if isinstance(f, A.PropRef) and negated and f.name not in found:
            found.append(f.name)
        elif isinstance(f, A.Unary):
            walk(f.arg, negated != (f.op == "not"))
        elif isinstance(f, A.Binary):
            walk(f.left, negated)
            walk(f.right, negated)

    walk(formula, False)
    return found


def plot_simulation(sim: Simulation, spec_file: A.SpecFile, root_result, backend: str,
                    path: str, show: Sequence[str] = ()) -> str:
    plt = _matplotlib()
    states = spec_file.system.states
    fig, ax = plt.subplots(figsize=(7.5, 4.8) if len(states) > 2 else (6, 4.8))
    pick = np.linspace(0, len(sim.z) - 1, min(MAX_DRAWN, len(sim.z))).astype(int)
    if len(states) == 2:
        dims, fixed = parse_slice(None, spec_file)
        try:
            _draw(ax, root_result.plane(0.0, dims, fixed), color_of(backend))
        except ValueError as err:  # e.g. an hz set with too many binaries to enumerate
            ax.text(0.02, 0.02, f"set not drawn: {err}", transform=ax.transAxes, fontsize=7)
        title = f"{sim.spec}: {len(sim.z)} closed-loop trajectories over the set at t = 0"
    else:
        dims = (0, 1)
        _obstacles(ax, sim, spec_file, show, pick[0])
        title = (f"{sim.spec}: the (x, y) view, drawn until the spec is discharged; "
                 f"{', '.join(show) or 'no props'} at the marked times")
    ends = sim.discharged_at
    for n in pick:
        color = "black" if sim.satisfied[n] else "tab:red"
        end = ends[n] + 1  # past the discharge the spec says nothing: not drawn
        ax.plot(sim.z[n, :end, dims[0]], sim.z[n, :end, dims[1]], color=color, lw=0.8,
                alpha=0.8)
        ax.plot(sim.z[n, 0, dims[0]], sim.z[n, 0, dims[1]], "o", color=color, ms=3)
        if ends[n] < len(sim.t) - 1:  # discharged before the horizon: where and when
            ax.plot(sim.z[n, ends[n], dims[0]], sim.z[n, ends[n], dims[1]], "*", color=color,
                    ms=7 if len(pick) == 1 else 4)
    ax.set_xlim(states[dims[0]].lo, states[dims[0]].hi)
    ax.set_ylim(states[dims[1]].lo, states[dims[1]].hi)
    ax.set_xlabel(states[dims[0]].name)
    ax.set_ylabel(states[dims[1]].name)
    failed = int((~sim.satisfied).sum())
    ax.set_title(f"{title}\n{int(sim.satisfied.sum())} satisfied, {failed} failed "
                 "(monitor)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def _obstacles(ax, sim: Simulation, spec_file: A.SpecFile, show: Sequence[str],
               first: int, count: int = 4) -> None:
    """Each shown prop at `count` times, in the (x, y) plane through the first trajectory."""
    from ..monitor.predicates import holds
    from ..monitor.trace import Trace

    states = spec_file.system.states
    props = {p.name: p.body for p in spec_file.props}
    xs = np.linspace(states[0].lo, states[0].hi, 400)
    ys = np.linspace(states[1].lo, states[1].hi, 120)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    indices = np.linspace(0, sim.discharged_at[first], count).astype(int)
    shades = np.linspace(0.25, 0.6, count)
    index = {s.name: i for i, s in enumerate(states)}
    masks: dict[str, list[np.ndarray]] = {name: [] for name in show}
    for k in indices:
        values = np.broadcast_to(sim.z[first, k], (X.size, len(states))).copy()
        values[:, 0], values[:, 1] = X.ravel(), Y.ravel()
        trace = Trace(np.array([float(sim.t[k])]), values[:, None, :],
                      np.ones((X.size, 1), bool), index)
        for name in show:
            masks[name].append(holds(A.PropRef(name), False, trace, props)[:, 0]
                               .reshape(X.shape))
    for name, per_time in masks.items():
        moving = any(not np.array_equal(m, per_time[0]) for m in per_time)
        for k, shade, mask in zip(indices, shades, per_time, strict=True):
            if mask.any():
                ax.contourf(X, Y, mask.astype(float), levels=[0.5, 1.5], colors=["tab:red"],
                            alpha=shade if moving else 0.6)
                label = f"{name} at {float(sim.t[k]):.1f}" if moving else name
                ax.annotate(label, (X[mask].mean(), Y[mask].mean()), ha="center", fontsize=7)
            if not moving:
                break  # a prop that does not move is drawn once, untimed
    for k in indices:
        point = sim.z[first, k]
        ax.plot(point[0], point[1], "k^", ms=6)
        ax.annotate(f"t={float(sim.t[k]):.1f}", (point[0], point[1]),
                    textcoords="offset points", xytext=(3, 5), fontsize=7)
