"""Pictures of realized sets with matplotlib (the `plot` extra).

`plot_results` draws, for each spec, the set at a few times (t = 0 first) in
two chosen states, with the other states fixed by `--slice`; several backends
are overlaid in one axes per time, as in the paper's Fig. 2/3 (hj green, hz
blue). `plot_tube_3d` draws a set over (state, state, t) like Fig. 5.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .diagnostics import CompileError, Span
from .frontend.ast import SpecFile

COLORS = {"hj": "tab:green", "hz": "tab:blue"}
OBSTACLE = "tab:red"  # props drawn with --show, as D in the paper's Fig. 5


def _matplotlib():
    try:
        import matplotlib
    except ImportError:
        raise CompileError("plotting needs matplotlib", None,
                           hint="pip install 'pyspect-compiler[plot]'") from None
    matplotlib.use("Agg")  # files only: no display is needed or wanted
    import matplotlib.pyplot as plt

    return plt


def parse_slice(text: str | None, spec_file: SpecFile) -> tuple[tuple[int, int], dict[int, float]]:
    """(the two plotted state indices, {other index: fixed value}).

    Plotted: the first two states not fixed by `--slice`; a state that is not
    plotted and not given is fixed at the middle of its range.
    """
    states = spec_file.system.states
    names = [s.name for s in states]
    fixed: dict[int, float] = {}
    if text:
        span = Span("<--slice>", 1, 1, 1, len(text) + 1, source=text)
        for part in text.split(","):
            key, _, value = part.partition("=")
            try:
                fixed[names.index(key.strip())] = float(value)
            except ValueError:
                raise CompileError(f"bad --slice entry {part.strip()!r}", span,
                                   hint=f"write NAME=NUMBER with NAME one of {', '.join(names)}"
                                   ) from None
    free = [i for i in range(len(names)) if i not in fixed]
    if len(free) < 2:
        raise CompileError("--slice must leave two states to plot", None,
                           hint=f"states: {', '.join(names)}")
    dims = (free[0], free[1])
    for i in free[2:]:
        fixed[i] = 0.5 * (states[i].lo + states[i].hi)
    return dims, fixed


def hj_slice(result: Any, t: float, dims: tuple[int, int], fixed: Mapping[int, float]):
    """(axis0, axis1, V over them) at time t, other states at their nearest grid index."""
    values = np.asarray(result.at(t))
    axes = result.grid.axes
    index: list[Any] = []
    for i in range(values.ndim):
        if i in dims:
            index.append(slice(None))
        else:
            index.append(int(np.argmin(np.abs(np.asarray(axes[i]) - fixed[i]))))
    plane = values[tuple(index)]
    if dims[0] > dims[1]:
        plane = plane.T
    return np.asarray(axes[dims[0]]), np.asarray(axes[dims[1]]), plane


def hz_polygons(result: Any, t: float, dims: tuple[int, int], fixed: Mapping[int, float]):
    """The hz set at time t, in the plotted states, as a list of polygons (k x 2 arrays)."""
    from .backends.hz.runtime.project import slice_polygons

    return slice_polygons(result.at(float(t)), dims, fixed)


def plot_times(spec_file: SpecFile, count: int = 3) -> list[float]:
    """t = 0, then later times up to 7/8 of the horizon (the paper shows t=0 and t=35 of 40)."""
    horizon = float(spec_file.horizon or 0.0)
    return [0.0] if count == 1 or horizon == 0 else list(np.linspace(0, 0.875 * horizon, count))


def _draw(ax, backend: str, result: Any, t: float, dims, fixed, color: str | None = None
          ) -> None:
    color = color or COLORS.get(backend, "tab:orange")
    if backend == "hj":
        a0, a1, plane = hj_slice(result, t, dims, fixed)
        if np.any(plane <= 0):
            ax.contourf(a0, a1, plane.T, levels=[float(plane.min()) - 1.0, 0.0],
                        colors=[color], alpha=0.45)
            ax.contour(a0, a1, plane.T, levels=[0.0], colors=[color], linewidths=1.2)
    else:
        for poly in hz_polygons(result, t, dims, fixed):
            ax.fill(poly[:, 0], poly[:, 1], color=color, alpha=0.45, lw=1.2, ec=color)


def plot_results(results: Mapping[str, Mapping[str, Any]], spec_file: SpecFile, path: str,
                 times: Sequence[float] | None = None, slice_text: str | None = None,
                 shown: tuple[str, Mapping[str, Any]] | None = None) -> str:
    """Plot {backend: {spec: result}} to `path`: one row per spec, one column per time.

    `shown` = (backend, {prop: result}): props drawn in red on every panel.
    """
    plt = _matplotlib()
    dims, fixed = parse_slice(slice_text, spec_file)
    times = list(times) if times is not None else plot_times(spec_file)
    horizon = float(spec_file.horizon or 0.0)
    outside = [t for t in times if not 0.0 <= t <= horizon]
    if outside:
        raise CompileError(f"cannot plot at t = {outside[0]:g}: outside the horizon"
                           f" [0, {horizon:g}]", None,
                           hint="choose --times within the spec's horizon")
    present = {name for per in results.values() for name in per}
    specs = [s.name for s in spec_file.specs if s.name in present]
    states = spec_file.system.states
    fig, axes = plt.subplots(len(specs), len(times), squeeze=False,
                             figsize=(4.2 * len(times), 3.6 * len(specs)))
    for row, spec in enumerate(specs):
        for col, t in enumerate(times):
            ax = axes[row][col]
            for backend, per in results.items():
                if spec in per:
                    _draw(ax, backend, per[spec], t, dims, fixed)
            for prop in (shown[1].values() if shown else ()):
                _draw(ax, shown[0], prop, t, dims, fixed, color=OBSTACLE)
            ax.set_xlim(states[dims[0]].lo, states[dims[0]].hi)
            ax.set_ylim(states[dims[1]].lo, states[dims[1]].hi)
            ax.set_xlabel(states[dims[0]].name)
            ax.set_ylabel(states[dims[1]].name)
            ax.set_title(f"{spec} at t = {t:g}")
    handles = [plt.Rectangle((0, 0), 1, 1, color=COLORS.get(b, "tab:orange"), alpha=0.45)
               for b in results]
    fig.legend(handles, list(results), loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_tube_3d(result: Any, spec_file: SpecFile, path: str, slice_text: str | None = None,
                 obstacles: Sequence[Any] = ()) -> str:
    """An hj set over (state, state, t): its boundary at each time sample, stacked (Fig. 5)."""
    plt = _matplotlib()
    dims, fixed = parse_slice(slice_text, spec_file)
    states = spec_file.system.states
    fig = plt.figure(figsize=(7.5, 6))
    ax = fig.add_subplot(projection="3d")
    for res, color in [(result, COLORS["hj"])] + [(o, OBSTACLE) for o in obstacles]:
        for t in np.asarray(res.times):
            a0, a1, plane = hj_slice(res, float(t), dims, fixed)
            if np.any(plane <= 0) and np.any(plane > 0):
                ax.contour(a0, a1, plane.T, levels=[0.0], colors=[color], offset=float(t),
                           zdir="z", linewidths=0.9)
    ax.set_xlabel(states[dims[0]].name)
    ax.set_ylabel(states[dims[1]].name)
    ax.set_zlabel("t")
    ax.set_zlim(0, float(spec_file.horizon))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
