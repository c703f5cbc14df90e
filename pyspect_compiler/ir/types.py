"""Set types: `set<approx, static|temporal>` plus time dependence.

Textual form (one type per instruction):

    set<exact, static>                 a state set, the same at every time
    set<exact, static, varying>        a state set that depends on time `t`
    set<under, temporal>               a tube computed by a temporal operator
    set<exact, temporal, tube=over>    with hz `tubes = false`: the one set
                                       computed over a fresh horizon is exact
                                       at t = 0 but only over-approximates the
                                       tube that a consumer sees at later times

`approx` is the direction of the set at the start of the horizon (what a root
certifies); `tube` is the direction of the set as a tube over the horizon,
which is what a temporal consumer reads. They differ only when a backend
computes temporal operators without tubes.
"""

from __future__ import annotations

from dataclasses import dataclass

from .approx import Approx

STATIC = "static"
TEMPORAL = "temporal"
KINDS = (STATIC, TEMPORAL)


@dataclass(frozen=True)
class SetType:
    approx: Approx = Approx.EXACT
    kind: str = STATIC
    varying: bool = False
    tube: Approx | None = None  # None: the same as approx

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown set kind {self.kind!r}")
        if self.tube is self.approx:
            object.__setattr__(self, "tube", None)

    @property
    def temporal(self) -> bool:
        return self.kind == TEMPORAL

    @property
    def tube_approx(self) -> Approx:
        return self.approx if self.tube is None else self.tube

    def __str__(self) -> str:
        parts = [str(self.approx), self.kind]
        if self.varying:
            parts.append("varying")
        if self.tube is not None:
            parts.append(f"tube={self.tube}")
        return f"set<{', '.join(parts)}>"
