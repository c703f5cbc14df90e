"""Type inference for one instruction under a typing context (docs/semantics.md, "Type rules").

The same function types instructions as passes build them (under the IDEAL
context: every op exact, no disturbance, tubes) and re-types a program for a
backend in the checker; it also says *why*, for rejection messages.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from .approx import Approx, join
from .attrs import KINDS
from .ops import OPS, Operand, RuleContext, is_final_forcing
from .types import STATIC, TEMPORAL, SetType


@dataclass(frozen=True)
class Unsupported:
    """A backend's declaration that it does not implement an op, and why."""

    reason: str


@dataclass(frozen=True)
class StaticOnly:
    """A backend's declaration that it realizes an op with `direction` only when the
    operands at `operands` (None: all) are static and time-invariant; any other instance
    is invalid, for `reason`."""

    direction: Approx
    reason: str
    operands: tuple[int, ...] | None = None


Direction = Approx | Unsupported | StaticOnly


@dataclass(frozen=True)
class TypingContext:
    backend: str = "ideal"
    directions: Mapping[str, Direction] = field(default_factory=dict)  # missing: exact
    disturbance: bool = False
    tubes: bool = True


IDEAL = TypingContext()


def attrs_mention_time(op_name: str, attrs: dict) -> bool:
    """Whether the op's attributes depend on time t (each kind's codec knows)."""
    opdef = OPS[op_name]
    return opdef.timed and any(KINDS[kind].mentions_time(attrs[key])
                               for key, kind in opdef.attrs if key in attrs)


def structural_type(opdef, attrs: tuple, operands: tuple) -> SetType:
    """Kind and time dependence only (every direction exact): what passes need."""
    temporal, varying = opdef.temporal, False
    for v in operands:  # a plain loop: this runs for every instruction of every pass
        ty = v.type
        temporal = temporal or ty.kind == TEMPORAL
        varying = varying or ty.varying
    if not varying and attrs and opdef.timed:
        varying = attrs_mention_time(opdef.name, dict(attrs))
    return _TYPES[temporal, varying]


_RULE_CONTEXTS = {d: RuleContext(disturbance=d) for d in (False, True)}
_TYPES = {(t, v): SetType(Approx.EXACT, TEMPORAL if t else STATIC, v)
          for t in (False, True) for v in (False, True)}


def infer(ctx: TypingContext, op_name: str, attrs: dict, operands: tuple,
          defn: Callable) -> tuple[SetType, str]:
    """The type of `op_name(operands; attrs)` and the reason for its direction.

    `defn(value)` returns the instruction that defines an operand (for the
    final-forcing test). Plain loops and interned types: the checker calls this
    for every instruction, twice per compile.
    """
    opdef = OPS[op_name]
    temporal, varying, tubes = opdef.temporal, False, False
    for v in operands:
        ty = v.type
        temporal = temporal or ty.kind == TEMPORAL
        varying = varying or ty.varying
        tubes = tubes or ty.tube is not None
    if not varying and opdef.timed:
        varying = attrs_mention_time(op_name, attrs)
    kind = TEMPORAL if temporal else STATIC
    direction = ctx.directions.get(op_name, _EXACT)
    if type(direction) is StaticOnly:
        which = direction.operands
        bad = [v for k, v in enumerate(operands) if (which is None or k in which)
               and (v.type.kind == TEMPORAL or v.type.varying)]
        if bad:
            which = ", ".join(f"%{v.name}" for v in bad)
            return (_set_type(Approx.INVALID, kind, varying),
                    f"the {ctx.backend} backend computes {op_name} only over static,"
                    f" time-invariant operands and {which} is not: {direction.reason}")
        direction = direction.direction
    if isinstance(direction, Unsupported):
        return (_set_type(Approx.INVALID, kind, varying),
                f"the {ctx.backend} backend does not implement {op_name}: {direction.reason}")
    rctx = _RULE_CONTEXTS[ctx.disturbance]
    forcing = opdef.reads_forcing  # only rci/always_d ask whether operands force
    dynamic = opdef.dynamic
    core, why = opdef.rule(_read(operands, dynamic, forcing, defn), attrs, rctx)
    approx = core if direction is _EXACT else join(direction, core)
    if dynamic:
        tube = approx
        if not ctx.tubes and opdef.fresh_horizon is not None:
            # One set over a fresh horizon stands for its tube only if nothing in it
            # depends on t: a time-varying input is read from t = 0 again, not from t_k.
            tube = Approx.INVALID if varying else join(approx, opdef.fresh_horizon(attrs))
    elif tubes:
        tube = join(direction, opdef.rule(_read(operands, True, forcing, defn), attrs, rctx)[0])
    else:
        tube = approx
    reason = why
    if direction is not _EXACT:
        reason += f"; {ctx.backend} computes {op_name} as {direction}"
    if dynamic and varying and not ctx.tubes:
        reason += ("; computed over a fresh horizon (tubes = false) it depends on t, so its"
                   " one set does not stand for its tube at later times")
    if dynamic and tubes:
        for v in operands:
            if v.type.tube is not None:
                reason += (f"; {v} is read as a tube, which its one set computed over a fresh"
                           f" horizon (tubes = false) only {_approximates(v.type.tube)}")
    return _set_type(approx, kind, varying, tube), reason


def _read(operands: tuple, tube: bool, forcing: bool, defn: Callable) -> tuple[Operand, ...]:
    """What the transfer rule sees of each operand (as a tube for a dynamic op)."""
    return tuple([_new_tuple(Operand, ("%" + v.name,
                                       v.type.tube_approx if tube else v.type.approx,
                                       v.type.kind == TEMPORAL,
                                       forcing and _final_forcing(defn(v))))
                  for v in operands])


_EXACT = Approx.EXACT
_new_tuple = tuple.__new__  # Operand(...) without the namedtuple's Python-level __new__
_SET_TYPES: dict[tuple, SetType] = {}


def _set_type(approx: Approx, kind: str, varying: bool, tube: Approx | None = None) -> SetType:
    """SetType(...), interned: a few distinct types, built once each."""
    key = (approx, kind, varying, tube)
    ty = _SET_TYPES.get(key)
    if ty is None:
        ty = _SET_TYPES[key] = SetType(approx, kind, varying, tube)
    return ty


def _approximates(tube: Approx) -> str:
    return {Approx.OVER: "over-approximates", Approx.UNDER: "under-approximates"}.get(
        tube, f"approximates as {tube}")


def _final_forcing(instr) -> bool:
    return is_final_forcing(instr.op, tuple(v.type.temporal for v in instr.operands))


def final_forcing(instr) -> bool:
    """Public: whether the instruction's tube is final-forcing (docs/semantics.md, "Type rules")."""
    return _final_forcing(instr)


__all__ = ["IDEAL", "Direction", "StaticOnly", "TypingContext", "Unsupported", "final_forcing",
           "infer"]
