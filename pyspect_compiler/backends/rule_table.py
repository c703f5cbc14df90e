"""The type-rule table of docs/semantics.md, generated from the op table and the backends'
registrations (one home: the table in the docs is this function's output, and
tests/docs/test_type_rules.py fails when they drift; `--regen-golden` rewrites it)."""

from __future__ import annotations

from pathlib import Path

from ..ir.approx import Approx
from ..ir.attrs import KINDS
from ..ir.ops import OPS, OpDef
from .base import BACKEND_NAMES, Registry, StaticOnly, get_backend

BEGIN, END = "<!-- type-rules:begin -->", "<!-- type-rules:end -->"


def _summary(fn: object) -> str:
    return " ".join((fn.__doc__ or "").split())


def _operands(opdef: OpDef) -> str:
    return "two or more" if opdef.nary else ", ".join(opdef.operands) or "none"


def _attrs(opdef: OpDef) -> str:
    return ", ".join(key if key == kind else f"{key} ({KINDS[kind].name})"
                     for key, kind in opdef.attrs)


def _backend_cell(registry: Registry, op: str) -> str:
    rule = registry.rules.get(op)
    if rule is None:
        if OPS[op].domain not in ("both", registry.domain):
            return f"no ({OPS[op].domain}-time op)"
        return f"no: {registry.reason_shown(op)}"
    d = rule.direction
    if isinstance(d, StaticOnly):
        which = "operands" if d.operands is None else ", ".join(
            OPS[op].operands[k] for k in d.operands)
        return f"{d.direction} when its {which} are static and time-invariant; else no: {d.reason}"
    return str(d) if isinstance(d, Approx) else _summary(d)


def type_rule_table() -> str:
    """The markdown table: per set-level op, its rule, what a fresh-horizon set stands for
    and each backend's inherent direction (joined with the rule's by the checker)."""
    registries = [get_backend(name).registry for name in BACKEND_NAMES]
    head = ["op", "operands", "attributes", "transfer rule (joined with the backend's direction)",
            "one set over a fresh horizon (`tubes = false`)", *BACKEND_NAMES]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, opdef in OPS.items():
        if opdef.family != "set":
            continue
        fresh = _summary(opdef.fresh_horizon) if opdef.fresh_horizon else ""
        cells = [f"`{name}`", _operands(opdef), _attrs(opdef), _summary(opdef.rule), fresh,
                 *(_backend_cell(r, name) for r in registries)]
        lines.append("| " + " | ".join(cells) + " |")
    logic = ", ".join(f"`{n}`" for n, o in OPS.items() if o.family == "logic")
    lines += ["", f"Logic-level ops ({logic}) never reach a backend: the passes lower them"
                  " (a backend declares each unsupported, with that reason)."]
    return "\n".join(lines) + "\n"


def with_table(text: str) -> str:
    """`text` (docs/semantics.md) with the generated table between the markers."""
    start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
    return text[:start] + "\n" + type_rule_table() + text[end:]


def sync(path: Path, write: bool = False) -> bool:
    """Whether the doc at `path` holds the current table; `write` rewrites it first."""
    text = path.read_text(encoding="utf-8")
    if write:
        path.write_text(with_table(text), encoding="utf-8")
        return True
    return with_table(text) == text
