"""HJContext: the grid, time samples and solver options of one program; realize()."""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping, Sequence

import jax
import jax.numpy as jnp
import numpy as np

from ....dynamics.model import HJSystem
from ....options import SCHEMA
from ..layout import shard_axis
from .distributed import to_host
from .grid import Grid
from .hamiltonian import build_hamiltonian
from .integrators import INTEGRATORS, cfl_substeps
from .result import HJResult
from .rows import VECTOR_BITS, Rows, step_width
from .sharding import Layout
from .timefn import sample

ACCURACIES = SCHEMA["hj"]["accuracy"].choices  # the option schema names them; GHOSTS has each
DTYPES = SCHEMA["hj"]["dtype"].choices


class HJContext:
    """Everything a generated program needs before it builds sets.

    The Hamiltonian, its Lax-Friedrichs bounds and the CFL step count are
    computed here, once, on the host; nothing about them depends on the sets.
    `progress(solve, done, total)`, if given, is called on the host after each
    time sample of every reach or rci that is big enough to take a while
    (`solve` numbers those solves from 1 in program order; small ones never
    call it, so a short run carries no callback). `devices` (a count or
    "all") and `shard` (a state name, default the largest non-periodic axis)
    lay the grid out over several devices (sharding.py).
    """

    def __init__(self, system: HJSystem, horizon: float, grid: Sequence[int],
                 accuracy: str = "weno5", integrator: str = "rk3", time_samples: int = 41,
                 cfl: float = 0.75, dtype: str = "float32",
                 progress: Callable[[int, int, int], None] | None = None,
                 devices: int | str = 1, shard: str | Sequence[str] | None = None,
                 params: Mapping[str, float] | None = None) -> None:
        if accuracy not in ACCURACIES:
            raise ValueError(f"unknown accuracy {accuracy!r}; "
                             f"expected one of {', '.join(ACCURACIES)}")
        if integrator not in INTEGRATORS:
            raise ValueError(f"unknown integrator {integrator!r}; "
                             f"expected one of {', '.join(INTEGRATORS)}")
        if dtype not in DTYPES:
            raise ValueError(f"unknown dtype {dtype!r}; expected one of {', '.join(DTYPES)}")
        if not horizon > 0 or int(time_samples) < 2:
            raise ValueError("need horizon > 0 and time_samples >= 2, "
                             f"got {horizon}, {time_samples}")
        if dtype == "float64" and not jax.config.jax_enable_x64:
            jax.config.update("jax_enable_x64", True)  # float64 arrays need x64 mode in JAX
        self.system = system
        self.accuracy, self.integrator, self.dtype = accuracy, integrator, dtype
        self.grid = Grid.over_box(system.state_names, system.state_lo, system.state_hi,
                                  grid, system.periodic, dtype, system.open_axes)
        shard = (shard,) if isinstance(shard, str) else shard
        self.layout = Layout(self.grid.names, self.grid.shape, devices,
                             shard_axis(self.grid.names, self.grid.shape, self.grid.periodic,
                                        shard))
        self.horizon = float(horizon)
        self.times = np.linspace(0.0, self.horizon, int(time_samples)).astype(dtype)
        self.hamiltonian = build_hamiltonian(system, self.grid, dtype)
        interval = self.horizon / (int(time_samples) - 1)
        self.substeps, self.dt = cfl_substeps(interval, self.hamiltonian.cfl_rate, cfl)
        # depth of the universe (and height of the empty set): beyond any distance in the box
        self.far = float(sum(h - lo for lo, h in zip(self.grid.lo, self.grid.hi, strict=True)))
        self._axes: Sequence | None = None
        self._times: object | None = None
        self.progress = progress
        self._solves = 0
        self._compiled: dict = {}
        self._placed: tuple | None = None  # the coordinates as program inputs (placed())
        self.xla_compile_s = 0.0  # of the last program compiled on this context
        self.params = dict(params or {})  # a program's `param`s (ctx.params, read as P)

    def mesh(self) -> list:
        """Coordinate arrays (traced inside realize) broadcasting to the grid."""
        return self.grid.mesh(self._axes)

    @property
    def steps_in_place(self) -> bool:
        """Whether time steps write into spare buffers in place (integrators.Buffers), which
        keeps XLA from splitting the step over threads: where that was measured faster, on
        one CPU device, at first order, on a grid of one or two axes (the 2-core machine of
        the benchmarks: 361x361 0.16 s against 0.32 s). Elsewhere the split step is faster:
        WENO5 is many fusions, and in place its last one runs alone (361x361 3.8 s against
        2.6 s); in 3-D and 4-D the in-place kernel is slower (121x121x81 first order 0.84 s
        against 0.59 s, the 4-D overtaking grid 101x11x13x31 4.1 s against 2.2 s)."""
        return self.accuracy == "first" and self.grid.ndim <= 2 and self._on_one_cpu

    @property
    def _on_one_cpu(self) -> bool:
        """The whole grid on one CPU device: where the step-layout choices were measured."""
        return self.layout.count == 1 and self.layout.devices[0].platform == "cpu"

    @property
    def rows(self) -> Rows:
        """The rows the time steps run on (rows.py): a few cells wider than the grid's
        where that vectorizes the step (float32, two axes, one CPU device; a grid split
        over devices keeps its rows, the split being by the grid's shape)."""
        n = self.grid.shape[-1]
        wide = self.grid.ndim == 2 and self.dtype == "float32" and self._on_one_cpu
        return Rows(n, step_width(n, self.accuracy) if wide else n)

    def placed(self) -> tuple:
        """(grid axes, time samples) as program inputs on the devices, placed on the first
        realize and kept: placing them again cost a warm 91x91 first-order solve 3 %."""
        if self._placed is None:
            self._placed = (tuple(self.layout.replicate(a) for a in self.grid.axes),
                            self.layout.replicate(self.times))
        return self._placed

    def count_solve(self) -> int:
        """Number the solves of the program being traced (for progress reports)."""
        self._solves += 1
        return self._solves

    def times_array(self):
        return self.times if self._times is None else self._times

    def state_index(self, name: str) -> int:
        try:
            return self.grid.names.index(name)
        except ValueError:
            raise ValueError(f"unknown state {name!r}; states are {', '.join(self.grid.names)}") \
                from None

    def cast(self, value):
        """A set value as a full grid array or a full tube, in the context's dtype."""
        value = jnp.asarray(value, dtype=self.dtype)
        if value.ndim == self.grid.ndim + 1:
            return self.layout.place(jnp.broadcast_to(value, (len(self.times), *self.grid.shape)))
        return self.layout.place(jnp.broadcast_to(value, self.grid.shape))

    def bind(self, axes: Sequence, times, lifted: Mapping | None = None) -> HJContext:
        """A view of this context whose coordinates are the given (traced) arrays, and, for
        a program with params, whose params and param-dependent numbers are (`lifted`)."""
        view = copy.copy(self)
        view._axes, view._times = tuple(axes), times
        if lifted is not None:
            view.params = lifted["params"]
            view.hamiltonian = self.hamiltonian.with_data(lifted["data"], lifted["alphas"])
            view.host_substeps = self.substeps
            view.substeps, view.dt = lifted["steps"], lifted["dt"]
        return view

    def lifted(self) -> dict | None:
        """What a param can change, as arguments of the XLA program: the params, the
        Hamiltonian's numbers, the step count and size (None without params: constants)."""
        if not self.params:
            return None
        return {"params": {k: np.asarray(v, self.dtype) for k, v in self.params.items()},
                "data": self.hamiltonian.data, "alphas": self.hamiltonian.alphas,
                "steps": np.int32(self.substeps), "dt": np.asarray(self.dt, self.dtype)}


def realize(ctx: HJContext, program_fn: Callable[..., dict],
            inputs: Mapping[str, object] | None = None, static: bool = False
            ) -> dict[str, HJResult]:
    """Run program_fn(ctx) -> {name: set value} under one jax.jit; results on the host.

    The coordinates enter as arguments (not constants) so that XLA does not
    try to fold the whole program at compile time. The compiled function is
    kept on the context: realizing the same program again does not retrace.
    `inputs` (name -> grid array or tube: values realized before, see
    pyspect_compiler/workspace.py) are arguments too, passed as program_fn(ctx, inputs).
    `static`: the program solves nothing (only set algebra on given or new static sets), so
    it runs op by op, without compiling a program for it.
    """
    axes, times = ctx.placed()
    given = {k: ctx.layout.replicate(np.asarray(v)) for k, v in (inputs or {}).items()}
    lifted = ctx.lifted()
    if static:
        view = ctx.bind(axes, times, lifted)
        values = program_fn(view) if inputs is None else program_fn(view, given)
        outputs = to_host({name: ctx.layout.even(sample(view, v)) for name, v in values.items()})
        return {name: restore(ctx, ctx.layout.trim(np.asarray(v))) for name, v in outputs.items()}
    key = (program_fn, inputs is not None, jax.tree_util.tree_structure(lifted))
    compiled = ctx._compiled.get(key)
    if compiled is None:
        def run(axes, times, given, lifted):
            view = ctx.bind(axes, times, lifted)
            values = program_fn(view) if inputs is None else program_fn(view, given)
            return {name: ctx.layout.even(sample(view, v)) for name, v in values.items()}

        start = time.perf_counter()  # tracing + XLA compilation, reported apart from solving
        lowered = jax.jit(run).lower(axes, times, given, lifted)
        compiled = ctx._compiled[key] = lowered.compile(compiler_options(ctx.layout.devices))
        ctx.xla_compile_s = time.perf_counter() - start
    outputs = to_host(compiled(axes, times, given, lifted))
    return {name: restore(ctx, ctx.layout.trim(np.asarray(v))) for name, v in outputs.items()}


def compiler_options(devices: Sequence) -> dict[str, int | str]:
    """XLA options for a program on these devices.

    On CPU, 512-bit vectors: XLA's default of 256 bits (kept for old parts that slow
    their clock on wide vectors) leaves half of an AVX-512 core idle on the fused
    stencil steps, which run from cache and are bound by arithmetic; 512 gives the
    same values (no reassociation) about 1.3x faster. LLVM caps it on narrower CPUs.

    And no while-loop invariant code motion: the one thing it finds invariant in a step
    is the grid's boundary masks (an iota compared with the axis' ends), which it then
    computes once and the step loads from memory, per row and column, where inside the
    fused step they are compares LLVM simplifies (first order 91x91: 10.0 us a step
    hoisted, 6.8 us not; 361x361 WENO5 1.58 ms and 1.46 ms). Nothing costly is left to
    hoist: the solvers build every static operand before their loops. Same values.
    """
    if all(d.platform == "cpu" for d in devices):
        return {"xla_cpu_prefer_vector_width": VECTOR_BITS,
                "xla_disable_hlo_passes": "while-loop-invariant-code-motion"}
    return {}


def restore(ctx: HJContext, value: np.ndarray) -> HJResult:
    """The result of a realized grid array or tube (what `kept` gives back)."""
    tube = value if value.ndim == ctx.grid.ndim + 1 else None
    return HJResult(ctx.grid, ctx.times, value[0] if tube is not None else value, tube)


def kept(result: HJResult) -> np.ndarray:
    """What a workspace keeps of a result, and passes back as an input: the array as realized."""
    return result.values if result.tube is None else result.tube
