"""Hand-written traces for the monitor's tests, as words of samples.

A discrete system with two states a, b in [-10, 10]; p = a >= 1, q = b >= 1.
A word is one token per sample: the letters it contains hold there, `-` for
neither, and `o` puts a outside the box (a = 20, where p's inequality holds but
the box does not), so `oq` is "out of the box, b >= 1".
"""

from __future__ import annotations

import numpy as np

from pyspect_compiler.frontend import ast as A
from pyspect_compiler.frontend import parse
from pyspect_compiler.monitor import Verdict, monitor

SYSTEM = """logic ltl;
system s {
  state a in [-10, 10];
  state b in [-10, 10];
  input u in [-1, 1];
  a+ = a + u;
  b+ = b;
}
prop p = a >= 1;
prop q = b >= 1;
"""


def spec_file(formula: str, samples: int) -> A.SpecFile:
    """A file with `spec s = formula;` over `samples` samples (horizon = samples - 1 steps)."""
    return parse(SYSTEM + f"spec s = {formula};\nhorizon {samples - 1};\n")


def states(word: str) -> np.ndarray:
    """(K, 2) states of a word such as "p pq - oq"."""
    rows = []
    for token in word.split():
        a = 20.0 if "o" in token else 5.0 if "p" in token else -5.0
        b = 5.0 if "q" in token else -5.0
        rows.append((a, b))
    return np.array(rows)


def check(formula: str, word: str) -> Verdict:
    z = states(word)
    return monitor(spec_file(formula, len(z)), "s", np.arange(len(z), dtype=float), z)


def fails(formula: str, word: str) -> tuple[float, str]:
    """(first failing time, failing subformula) of a trace that must fail."""
    verdict = check(formula, word)
    assert not verdict.satisfied, f"{formula} on {word!r} should fail"
    return verdict.time, verdict.subformula
