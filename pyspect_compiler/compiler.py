"""The compiler's Python API: spec text (or a resolved SpecFile) -> a checked program.

    compiled = compile_spec("specs/double_integrator.spec", backend="hz")
    print(compiled.text())               # the typed IR
    compiled.accepted["recur"]           # (True, ())

Stages: `parsed` (logic level, straight from the AST), `simplified` (still logic
level, after the passes before lowering: nnf, desugar, simplify), `lowered` (after the
pass pipeline; types under the ideal backend, where every op is exact) and
`checked` (after the backend's own rewrites, types under the chosen backend:
what `.ir` holds).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .arguments import check_compile_args, check_stage, max_memory_bytes, spec_names
from .backends.base import get_backend, program_problem, typing_context
from .diagnostics import CompileError
from .frontend import parse
from .frontend.ast import SpecFile
from .frontend.overrides import apply_overrides, backend_options
from .frontend.params import Decisions
from .frontend.windows import check_windows
from .ir.build import build_program
from .ir.checker import Verdict, check
from .ir.core import Program, Value
from .ir.hashes import HashContext, hash_context, value_hashes
from .ir.printer import format_program
from .ir.types import SetType
from .options import SCHEMA
from .passes import default_pipeline, run_pipeline, split_at_lowering

STAGES = ("parsed", "simplified", "lowered", "checked")


@dataclass(frozen=True)
class Compiled:
    spec_file: SpecFile
    backend: str
    options: Mapping[str, Any]
    logic: str
    stages: Mapping[str, Program]
    verdicts: Mapping[str, Verdict] = field(default_factory=dict)
    allow_over: bool = False
    warnings: tuple[CompileError, ...] = ()  # e.g. a window clipped at the horizon
    guards: tuple[tuple[str, bool], ...] = ()  # param comparisons it relied on (frontend/params)
    # why nothing of this file can be realized (no system or horizon, options that do not
    # fit the horizon: backends.base.program_problem): every verdict carries it; commands
    # raise it once
    problem: CompileError | None = None
    # the loaded program and its context per run() request: a second run() reuses them
    kept: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def ir(self) -> Program:
        return self.stages["checked"]

    def text(self, stage: str = "checked", hashes: bool = False) -> str:
        """The IR at `stage`; `hashes` ends each instruction with its content hash."""
        program = self.stages[check_stage(stage, tuple(self.stages))]
        return format_program(program, value_hashes(program, self.hash_context)
                              if hashes else None)

    @property
    def hash_context(self) -> HashContext:
        static = tuple(k for k, s in SCHEMA[self.backend].items() if s.static)
        return hash_context(self.backend, self.options, static, self.spec_file.system,
                            self.spec_file.horizon)

    @property
    def hashes(self) -> dict[Value, str]:
        """Every checked value -> its content hash (ir/hashes.py): what online updates key on."""
        return value_hashes(self.ir, self.hash_context)

    @property
    def roots(self) -> dict[str, tuple[Value, SetType]]:
        return {b.name: (b.root, b.root.type) for b in self.ir.blocks}

    @property
    def accepted(self) -> dict[str, tuple[bool, tuple[str, ...]]]:
        return {name: (v.accepted, v.reasons) for name, v in self.verdicts.items()}

    def run(self, backend: str | None = None, specs: Sequence[str] | None = None,
            max_memory: int | str | None = None) -> Any:
        """Generate the program and realize it: a `Realized` (spec name -> backend result).

        `backend` other than the compiled one recompiles the same spec file for
        it, so one spec runs on both: `compiled.run(backend="hz")`. A rejected
        spec raises its CompileError, and so does a program whose pre-flight estimate
        needs more than `max_memory` (bytes, or a size like "2G"; default: the memory
        the devices have), before anything is allocated.
        """
        specs = spec_names(specs)
        limit = max_memory_bytes(max_memory)
        if backend is not None and backend != self.backend:
            names = [b.name for b in self.ir.blocks]
            only = names[0] if len(names) == 1 else None
            other = compile_spec(self.spec_file, backend, spec=only, allow_over=self.allow_over)
            return other.run(specs=specs, max_memory=limit)
        from .backends.execute import run_compiled
        from .backends.policy import offer_policy

        realized = run_compiled(self, specs, kept=self.kept, max_memory=limit)
        for name, result in realized.results.items():
            offer_policy(result, lambda name=name: self.policy(name))
        return realized

    def policy(self, spec: str | None = None, max_memory: int | str | None = None) -> Any:
        """The feedback policy of one accepted spec, callable as policy(t, z, mode=None)
        -> (u, mode): the program realized keeping the nodes its mode machine reads
        (docs/semantics.md, "From the set to a controller"). Kept: a second call is free.
        `max_memory` as in run() (a kept policy allocates nothing more, so it is returned)."""
        from .synthesis import realize_policy
        from .synthesis.policy import policy_spec

        limit = max_memory_bytes(max_memory, "policy")
        key = ("policy", policy_spec(self, spec))  # policy() and policy("safe"): one policy
        if key not in self.kept:
            self.kept[key] = realize_policy(self, key[1], limit)
        return self.kept[key]

    def simulate(self, spec: str | None = None, *, start: Any = None,
                 samples: int | None = None, seed: int = 0, disturbance: str = "worst",
                 inputs: str = "policy", max_memory: int | str | None = None) -> Any:
        """What `pyspect simulate` does: the closed loop from `start` (a state as a mapping
        or vector, or states (N, n)) or from `samples` states drawn inside the set at t = 0,
        judged by the monitor; a synthesis.Simulation (.summary(), .save(path)).
        `max_memory` as in run()."""
        import numpy as np

        from .synthesis import sample_inside, simulate

        if (start is None) == (samples is None):
            raise ValueError("give exactly one of start= and samples=")
        policy = self.policy(spec, max_memory)
        if samples is not None:
            z0 = sample_inside(policy, samples, seed)
        elif isinstance(start, Mapping):
            z0 = policy.state_vector(start)[None]
        else:
            z0 = np.atleast_2d(np.asarray(start, dtype=float))
        return simulate(policy, z0, disturbance, seed, inputs)


def compile_spec(source: str | SpecFile, backend: str = "hj", spec: str | None = None,
                 options: Mapping[str, Any] | None = None, allow_over: bool = False,
                 passes: str | None = None, verify_each: bool = False) -> Compiled:
    """Parse (when given text or a path), lower and type-check for `backend`.

    `options` override the spec's backend block (e.g. {"tubes": False});
    `passes` replaces the default pipeline; `spec` compiles one spec only.
    """
    check_compile_args(source, backend, spec, options, allow_over, passes, verify_each)
    spec_file = source if isinstance(source, SpecFile) else parse(source)
    if options:
        spec_file = apply_overrides(spec_file, [f"{backend}.{k}={_option_text(v)}"
                                                for k, v in options.items()])
    impl = get_backend(backend)
    opts = backend_options(spec_file, backend)
    logic = spec_file.logic or impl.default_logic
    warnings = check_windows(spec_file, *impl.window_step(opts, spec_file.system,
                                                          spec_file.horizon), only=spec)
    with Decisions() as decided:  # comparisons of params that the passes and checker make
        parsed = build_program(spec_file, backend, logic, spec)
        logic_passes, lowering = split_at_lowering(passes or default_pipeline(logic))
        simplified = run_pipeline(parsed, logic_passes, verify_each)
        lowered = run_pipeline(simplified, lowering, verify_each)
        rewrites = impl.passes(opts)  # the backend's own (hz: G (C U T) as one chain)
        realized = run_pipeline(lowered, rewrites, verify_each) if rewrites else lowered
        checked, verdicts = check(realized, typing_context(impl, opts, spec_file.system),
                                  allow_over)
    unfit = program_problem(spec_file, backend, opts)
    problem = impl.system_problem(spec_file.system) or unfit
    error = None if problem is None else CompileError(problem.message, problem.span,
                                                      hint=problem.hint)
    if error is not None:
        verdicts = {n: v if problem is not unfit and _unrepresentable(checked, n, v, impl)
                    else Verdict(n, v.root, False, error) for n, v in verdicts.items()}
    stages = {"parsed": parsed, "simplified": simplified, "lowered": lowered,
              "checked": checked}
    guards = tuple(dict.fromkeys(spec_file.guards + decided.guards))
    return Compiled(spec_file, backend, opts, logic, stages, verdicts, allow_over,
                    warnings=warnings, guards=guards,
                    problem=error if problem is unfit else None)


def _unrepresentable(program: Program, spec: str, verdict: Verdict, impl: Any) -> bool:
    """A spec rejected for a set the backend cannot represent whatever the system (an op its
    registration refuses with a reason: a nonlinear predicate on hz) keeps that reason, at
    that predicate; otherwise the system's problem is the one to fix first."""
    if verdict.accepted:
        return False
    refused = impl.registry.unsupported
    return any(i.op in refused for i in program.cone(program.block(spec).root))


def _option_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple | list):
        return ",".join(str(v) for v in value)
    return str(value)
