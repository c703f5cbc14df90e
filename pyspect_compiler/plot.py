"""Pictures of realized sets with matplotlib (the `plot` extra).

`plot_results` draws, for each spec, the set at a few times (t = 0 first) in
two chosen states, with the other states fixed by `--slice`; several backends
are overlaid in one axes per time, as in the paper's Fig. 2/3 (hj green, hz
blue). `plot_tube_3d` draws a set over (state, state, t) like Fig. 5. A
result is drawn from the 2-D slices it gives through the result protocol
(backends/result.py): values on a grid (a filled level set) or polygons.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .backends.result import GridPlane, Plane, Polygons, SetResult
from .diagnostics import CompileError, Span
from .frontend.ast import SpecFile
from .outputs import save_figure

COLORS = {"hj": "tab:green", "hz": "tab:blue"}  # by backend name; others orange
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


def plot_times(spec_file: SpecFile, count: int = 3) -> list[float]:
    """t = 0, then later times up to 7/8 of the horizon (the paper shows t=0 and t=35 of 40)."""
    horizon = float(spec_file.horizon or 0.0)
    return [0.0] if count == 1 or horizon == 0 else list(np.linspace(0, 0.875 * horizon, count))


def color_of(backend: str) -> str:
    return COLORS.get(backend, "tab:orange")


def _draw(ax, plane: Plane, color: str) -> None:
    if isinstance(plane, GridPlane):
        values = plane.values
        if np.any(values <= 0):
            ax.contourf(plane.axis0, plane.axis1, values.T,
                        levels=[float(values.min()) - 1.0, 0.0], colors=[color], alpha=0.45)
            ax.contour(plane.axis0, plane.axis1, values.T, levels=[0.0], colors=[color],
                       linewidths=1.2)
    elif isinstance(plane, Polygons):
        for poly in plane.polygons:
            ax.fill(poly[:, 0], poly[:, 1], color=color, alpha=0.45, lw=1.2, ec=color)


def plot_results(results: Mapping[str, Mapping[str, SetResult]], spec_file: SpecFile,
                 path: str, times: Sequence[float] | None = None,
                 slice_text: str | None = None,
                 shown: Mapping[str, SetResult] | None = None) -> str:
    """Plot {backend: {spec: result}} to `path`: one row per spec, one column per time.

    `shown` = {prop: result}: props drawn in red on every panel.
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
                    _draw(ax, per[spec].plane(float(t), dims, fixed), color_of(backend))
            for prop in (shown or {}).values():
                _draw(ax, prop.plane(float(t), dims, fixed), OBSTACLE)
            ax.set_xlim(states[dims[0]].lo, states[dims[0]].hi)
            ax.set_ylim(states[dims[1]].lo, states[dims[1]].hi)
            ax.set_xlabel(states[dims[0]].name)
            ax.set_ylabel(states[dims[1]].name)
            ax.set_title(f"{spec} at t = {t:g}")
    handles = [plt.Rectangle((0, 0), 1, 1, color=color_of(b), alpha=0.45) for b in results]
    fig.legend(handles, list(results), loc="upper right")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def plot_tube_3d(result: SetResult, spec_file: SpecFile, path: str,
                 slice_text: str | None = None, obstacles: Sequence[SetResult] = (),
                 backend: str = "") -> str:
    """A set over (state, state, t): its boundary at each of its time samples, stacked
    (Fig. 5); `obstacles` (props) in red."""
    plt = _matplotlib()
    dims, fixed = parse_slice(slice_text, spec_file)
    states = spec_file.system.states
    fig = plt.figure(figsize=(7.5, 6))
    ax = fig.add_subplot(projection="3d")
    for res, color in [(result, color_of(backend))] + [(o, OBSTACLE) for o in obstacles]:
        for t in res.time_samples():
            _outline_at(ax, res.plane(float(t), dims, fixed), float(t), color)
    ax.set_xlabel(states[dims[0]].name)
    ax.set_ylabel(states[dims[1]].name)
    ax.set_zlabel("t")
    ax.set_zlim(0, float(spec_file.horizon))
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def _outline_at(ax, plane: Plane, t: float, color: str) -> None:
    """The slice's boundary drawn in the plane z = t of 3-D axes."""
    if isinstance(plane, GridPlane):
        values = plane.values
        if np.any(values <= 0) and np.any(values > 0):
            ax.contour(plane.axis0, plane.axis1, values.T, levels=[0.0], colors=[color],
                       offset=t, zdir="z", linewidths=0.9)
    elif isinstance(plane, Polygons):
        for poly in plane.polygons:
            closed = np.vstack([poly, poly[:1]])
            ax.plot(closed[:, 0], closed[:, 1], np.full(len(closed), t), color=color, lw=0.9)
