"""THE op table: every op of the IR, once.

Each entry gives the op's name, family (logic | set), operand names (a
single "*" means n-ary, at least two), attribute schema, whether its result is
temporal, whether it reads its operands over time (a dynamic op), what one set
computed over a fresh horizon stands for (hz `tubes = false`), and its
transfer rule for the approximation type checker (DESIGN.md §5). The printer,
parser, verifier, checker and every backend capability table read this table.

A transfer rule returns the direction the op's *construction* gives, from
its operands' directions as it reads them; the checker then joins it with the
backend's inherent direction for the op.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

from .approx import Approx, flip, join

E, U, O, X = Approx.EXACT, Approx.UNDER, Approx.OVER, Approx.INVALID


class Operand(NamedTuple):
    """What a transfer rule knows about one operand."""

    name: str  # "%p", for reasons
    approx: Approx  # as this op reads it (the tube direction for a dynamic op)
    temporal: bool
    final_forcing: bool


@dataclass(frozen=True)
class RuleContext:
    disturbance: bool = False


Rule = Callable[[tuple[Operand, ...], dict, RuleContext], tuple[Approx, str]]


@dataclass(frozen=True)
class OpDef:
    name: str
    family: str  # "logic" | "set"
    operands: tuple[str, ...]  # ("*",) for n-ary
    attrs: tuple[tuple[str, str], ...]  # (key, kind); kinds: bounds coeffs float bool str pred
    temporal: bool
    dynamic: bool
    rule: Rule
    fresh_horizon: Callable[[dict], Approx] | None = None
    doc: str = ""

    @property
    def nary(self) -> bool:
        return self.operands == ("*",)

    def arity_ok(self, n: int) -> bool:
        return n >= 2 if self.nary else n == len(self.operands)


# ------------------------------------------------------------ transfer rules


def _leaf(ops, attrs, ctx):
    return E, "a predicate set is exact"


def _logic(ops, attrs, ctx):
    return join(*[o.approx for o in ops]), "logic level: the formula's own meaning"


def _logic_not(ops, attrs, ctx):
    return flip(ops[0].approx), "logic level: negation flips under/over"


def _complement(ops, attrs, ctx):
    (a,) = ops
    if a.temporal:
        return X, (f"complement of the temporal set {a.name} is not computable"
                   " (negation must be pushed to predicates: run nnf)")
    return flip(a.approx), "complement of a static set: exact, flips under/over"


def _intersect(ops, attrs, ctx):
    temporal = [o.name for o in ops if o.temporal]
    if len(temporal) >= 2:
        return join(*[o.approx for o in ops], O), (
            f"intersection of the temporal sets {', '.join(temporal)} is over"
            " (∃u(A∧B) ⊆ ∃uA ∩ ∃uB)")
    return join(*[o.approx for o in ops]), "intersection with at most one temporal input: join"


def _union(ops, attrs, ctx):
    temporal = [o.name for o in ops if o.temporal]
    if len(temporal) >= 2 and ctx.disturbance:
        return join(*[o.approx for o in ops], U), (
            f"union of the temporal sets {', '.join(temporal)} under a disturbance is under"
            " (a strategy may hedge between branches)")
    return join(*[o.approx for o in ops]), "union: join of inputs"


def _reach(ops, attrs, ctx):
    target, constraint = ops
    approx = join(target.approx, constraint.approx)
    reasons = []
    # both effects can hold at once (then over joined with under: invalid)
    if constraint.temporal:
        approx = join(approx, O)
        reasons.append(f"the constraint {constraint.name} is temporal: the trace may"
                       " leave its promise unkept, so the set is over")
    if target.temporal and ctx.disturbance:
        approx = join(approx, U)
        reasons.append(f"the target {target.name} is temporal under a disturbance:"
                       " the controller cannot hedge between its branches (under)")
    if not reasons:
        return approx, f"static constraint: join of target and constraint ({approx})"
    return approx, "; ".join(reasons)


def _invariant(ops, attrs, ctx):
    (c,) = ops
    if c.temporal and not c.final_forcing:
        return join(c.approx, O), (f"the constraint {c.name} is temporal and not final-forcing:"
                                   " the trace can keep postponing it, so the set is over")
    why = "final-forcing" if c.temporal else "static"
    return c.approx, f"the constraint {c.name} is {why}: the set has its direction ({c.approx})"


def _pre(ops, attrs, ctx):
    return ops[0].approx, f"predecessor: the target's direction ({ops[0].approx})"


def _fresh_pre(attrs: dict) -> Approx:
    # A strong next over a fresh horizon cannot be false at the tube's last step: over.
    return O if attrs.get("strong", True) else U


def _more_time(attrs: dict) -> Approx:
    return O  # a fresh horizon gives F and U more time than the tube leaves them


def _longer_g(attrs: dict) -> Approx:
    return U  # a fresh horizon makes G longer, hence stronger


# ------------------------------------------------------------------ the table


def _op(name, family, operands, rule, attrs=(), temporal=False, dynamic=False,
        fresh=None, doc=""):
    return OpDef(name, family, tuple(operands), tuple(attrs), temporal, dynamic, rule, fresh, doc)


NEXT_ATTRS = (("strong", "bool"),)

OPS: dict[str, OpDef] = {op.name: op for op in (
    # logic level: straight from the AST
    _op("prop", "logic", (), _leaf, (("pred", "pred"),), doc="an affine predicate"),
    _op("true", "logic", (), _leaf, doc="the state box"),
    _op("false", "logic", (), _leaf, doc="the empty set"),
    _op("tl.not", "logic", ("arg",), _logic_not),
    _op("tl.and", "logic", ("*",), _logic),
    _op("tl.or", "logic", ("*",), _logic),
    _op("tl.implies", "logic", ("left", "right"), _logic),
    _op("tl.iff", "logic", ("left", "right"), _logic),
    _op("tl.next", "logic", ("arg",), _logic, NEXT_ATTRS, temporal=True,
        doc="strong=true: X; strong=false: the weak next that NNF makes of ¬X"),
    _op("tl.until", "logic", ("left", "right"), _logic, temporal=True),
    _op("tl.release", "logic", ("left", "right"), _logic, temporal=True),
    _op("tl.weak_until", "logic", ("left", "right"), _logic, temporal=True),
    _op("tl.eventually", "logic", ("arg",), _logic, temporal=True),
    _op("tl.always", "logic", ("arg",), _logic, temporal=True),
    # set level: the TLT primitives
    _op("box", "set", (), _leaf, (("bounds", "bounds"),),
        doc="{state: (lo, hi)}; states not named span the state box"),
    _op("halfspace", "set", (), _leaf, (("coeffs", "coeffs"), ("bound", "float")),
        doc="sum(coeffs[v] * v) <= bound over states and t (closed)"),
    _op("universe", "set", (), _leaf, doc="the state box"),
    _op("empty", "set", (), _leaf),
    _op("complement", "set", ("arg",), _complement, doc="inside the state box"),
    _op("intersect", "set", ("*",), _intersect),
    _op("union", "set", ("*",), _union),
    _op("reach", "set", ("target", "constraint"), _reach, temporal=True, dynamic=True,
        fresh=_more_time, doc="continuous time: reach target while staying in constraint"),
    _op("rci", "set", ("constraint",), _invariant, temporal=True, dynamic=True,
        fresh=_longer_g, doc="continuous time: stay in constraint up to the horizon"),
    _op("pre", "set", ("target",), _pre, NEXT_ATTRS, temporal=True, dynamic=True,
        fresh=_fresh_pre, doc="discrete time: one-step predecessor (strong or weak)"),
    _op("until_d", "set", ("target", "constraint"), _reach, temporal=True, dynamic=True,
        fresh=_more_time, doc="discrete time: stepwise until over the horizon"),
    _op("always_d", "set", ("constraint",), _invariant, temporal=True, dynamic=True,
        fresh=_longer_g, doc="discrete time: stepwise always over the horizon"),
)}

REACH_LIKE = ("reach", "until_d")
INVARIANT_LIKE = ("rci", "always_d")


def op(name: str) -> OpDef:
    return OPS[name]


def is_final_forcing(op_name: str, operand_temporal: tuple[bool, ...]) -> bool:
    """A tube that forces its obligation by the horizon's end (DESIGN.md §5)."""
    if op_name in REACH_LIKE or op_name in INVARIANT_LIKE:
        return not any(operand_temporal)
    return False
