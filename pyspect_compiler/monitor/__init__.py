"""An independent monitor: does a sampled trajectory satisfy a spec's formula?

It reads the resolved AST (pyspect_compiler.frontend), never the IR or a pass,
so that a bug in NNF, lowering or a backend cannot hide in it too.

Sampled finite-horizon semantics (docs/semantics.md, "Semantics"; docs/monitor.md). A trace is
z_0..z_{K-1} at times t_0 < ... < t_{K-1} = T (the horizon); a continuous-time
trajectory is judged at its samples only. The state box B is the universe: every
set lies in B (`true` is B, a predicate p is p ∩ B, a negated predicate the closed
complement of p within B), so leaving B falsifies whatever is still in force.
Periodic axes wrap and never leave B. At sample k:

- p:        z_k ∈ p ∩ B, p evaluated at t = t_k (time-varying predicates);
- G φ:      φ at every k' in k..K-1;
- φ U ψ:    some k' >= k has ψ at k', and φ at k..k'-1 (ψ at the last sample counts);
- F φ:      true U φ: φ at some k' >= k, in B at k..k'-1;
- φ W ψ:    (φ U ψ) | G φ;   φ R ψ: ψ W (φ & ψ);
- X φ:      z_k ∈ B and φ at k+1; false at the last sample (strong next);
- &, |, ->, <->: pointwise (a -> b = !a | b, a <-> b = (a & b) | (!a & !b));
- !φ:       by §4's dualities, not as a Boolean complement of traces (which
            would count leaving B as satisfying !G p): !G φ = F !φ, !F φ = G !φ,
            !(φ U ψ) = !φ R !ψ, !(φ R ψ) = !φ U !ψ, !(φ W ψ) = !ψ U (!φ & !ψ),
            !X φ = weak next of !φ (true at the last sample), De Morgan, !!φ = φ.

A trace satisfies the spec when its formula holds at k = 0. When it does not,
the verdict names the first failing time and subformula, defined operator by
operator in monitor/blame.py: the earliest sample by which the trace has certainly
falsified the formula (whatever follows), found from the obligations in force, and
the innermost subformula whose failure decides it then (`G p`: the first sample
where p or the box fails, subformula `p`; `F p` never reached: the horizon,
subformula `F p`). A negated subformula is printed with
its `!`; a negated predicate that the negation reached through another operator
(`!(p | q)` fails because p holds) is printed `!p` with the span of p.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..diagnostics import Span
from ..frontend import ast as A
from .blame import first_failure
from .evaluate import Evaluation
from .trace import Trace, make_trace
from .tree import Label, read

__all__ = ["Verdict", "monitor", "monitor_batch"]


@dataclass(frozen=True)
class Verdict:
    satisfied: bool
    time: float | None        # the first failing time; None when satisfied
    subformula: str | None    # the failing subformula as spec text; None when satisfied
    span: Span | None         # its span in the spec file; None when satisfied


SATISFIED = Verdict(True, None, None, None)


def monitor(spec_file: A.SpecFile, spec: str, times: np.ndarray,
            states: np.ndarray) -> Verdict:
    """The verdict of one trajectory: `times` (K,), `states` (K, n_states) in declaration order."""
    decl = find_spec(spec_file, spec)
    return judge(spec_file, decl, make_trace(spec_file, times, states, batch=False))[0]


def monitor_batch(spec_file: A.SpecFile, spec: str, times: np.ndarray,
                  states: np.ndarray) -> list[Verdict]:
    """The verdicts of N trajectories on one time axis: `times` (K,), `states` (N, K, n)."""
    decl = find_spec(spec_file, spec)
    return judge(spec_file, decl, make_trace(spec_file, times, states))


def judge(spec_file: A.SpecFile, decl: A.SpecDecl, trace: Trace) -> list[Verdict]:
    root = read(decl.body)
    ev = Evaluation(trace, {p.name: p.body for p in spec_file.props})
    satisfied = ev(root)[:, 0]
    failing = np.flatnonzero(~satisfied)
    when, who, labels = first_failure(ev, root, failing)
    verdicts = [SATISFIED] * satisfied.size
    shared: dict[tuple[int, int], Verdict] = {}  # one (frozen) Verdict per time and subformula
    for n, k, label in zip(failing.tolist(), when.tolist(), who.tolist(), strict=True):
        if (k, label) not in shared:
            shared[k, label] = failure(trace.times[k], labels[label])
        verdicts[n] = shared[k, label]
    return verdicts


def failure(time: float, label: Label) -> Verdict:
    return Verdict(False, float(time), label.text(), label.span)


def find_spec(spec_file: A.SpecFile, name: str) -> A.SpecDecl:
    return spec_file.spec(name)
