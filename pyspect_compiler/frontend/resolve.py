"""Resolution: the parsed declarations -> a checked, resolved SpecFile.

Names are checked in source order (a duplicate is reported at its second
occurrence), constants are folded in order, the system's equations are
checked and put in state order, props and specs are resolved (formulas.py)
and backend blocks are validated against options.py (the schema).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from .. import options as backend_schema
from ..diagnostics import CompileError, Span
from . import ast as A
from .fold import ROLE_WORDS, Scope, fold, numbers_only
from .formulas import FormulaRules, check_prop_cycles, resolve_formula
from .params import ParamValue, check_overrides, param
from .syntax import keywords
from .system import resolve_system
from .transform import BackendItem, Declared, HorizonItem, LogicItem, SystemItem

LOGICS = A.LOGICS


def reserved_words() -> frozenset[str]:
    """What no declaration may be named: the grammar's keywords, time `t`, `pi` and the
    functions."""
    return keywords() | {"t", "pi", *A.FUNCTIONS}


def declared_kind(node: object) -> str:
    if isinstance(node, A.VarDecl):
        return node.role
    return {A.ConstDecl: "const", A.PropDecl: "prop", A.SpecDecl: "spec"}[type(node)]


def declared_names(items: tuple) -> list[tuple[str, str, Span]]:
    """(name, kind, span of the name) of every named declaration, in source order."""
    out = []
    for item in items:
        inner = item.items if isinstance(item, SystemItem) else (item,)
        out += [(d.node.name, declared_kind(d.node), d.name_span)
                for d in inner if isinstance(d, Declared)]
    return out


def unwrap(items: tuple) -> tuple:
    """The items with every Declared replaced by its node (name spans are no longer needed)."""
    def plain(item: object) -> object:
        return item.node if isinstance(item, Declared) else item

    return tuple(item._replace(items=tuple(plain(i) for i in item.items))
                 if isinstance(item, SystemItem) else plain(item) for item in items)


def check_names(items: tuple) -> dict[str, str]:
    """name -> kind; CompileError for a reserved word or at a duplicate's second occurrence."""
    kinds: dict[str, str] = {}
    first: dict[str, Span] = {}
    for name, kind, span in declared_names(items):
        if name in reserved_words():
            raise CompileError(f"'{name}' is a reserved word and cannot be declared", span,
                               hint="choose another name")
        if name in kinds:
            raise CompileError(f"duplicate name '{name}'", span,
                               hint=f"already declared as {ROLE_WORDS[kinds[name]]} at "
                                    f"{first[name].location()}")
        kinds[name] = kind
        first[name] = span
    return kinds


def single(items: tuple, cls: type, what: str) -> object | None:
    """The one item of type `cls`, or None; a second one is an error at its position."""
    found = [i for i in items if isinstance(i, cls)]
    if len(found) > 1:
        raise CompileError(f"duplicate {what} declaration", found[1].span,
                           hint=f"a spec file has at most one {what} declaration")
    return found[0] if found else None


def resolve_consts(items: tuple, kinds: dict[str, str],
                   params: Mapping[str, float] | None = None) -> tuple[A.ConstDecl, ...]:
    """Fold constants in order; a param's value is a ParamValue (frontend/params.py), its
    declared value unless `params` gives another."""
    consts: dict[str, float] = {}
    out = []
    decls = [i for i in items if isinstance(i, A.ConstDecl)]
    if params:
        check_overrides({d.name for d in decls if d.param}, params,
                        next((d.span for d in decls), A.UNKNOWN_SPAN))
    for decl in decls:
        scope = Scope(kinds, dict(consts), frozenset(), numbers_only("a constant"))
        value = fold(decl.expr, scope)
        number = value.value
        if decl.param:
            if isinstance(number, ParamValue):
                raise CompileError(f"param '{decl.name}' is defined by another param",
                                   decl.expr.span,
                                   hint="give a param a number; derive the rest in the text")
            number = param(decl.name, (params or {}).get(decl.name, number))
            value = A.Num(number, value.span)
        consts[decl.name] = number
        out.append(A.ConstDecl(decl.name, value, number, decl.span, param=decl.param))
    return tuple(out)


def resolve_logic(item: LogicItem | None, system: A.System | None) -> str | None:
    if item is None:
        return None
    if item.name not in LOGICS:
        raise CompileError(f"unknown logic '{item.name}'", item.name_span,
                           hint="valid logics: ltl (discrete time), ltl_ct (continuous time)")
    if item.name == "ltl_ct" and system is not None and system.time == "discrete":
        raise CompileError("logic ltl_ct is continuous time but the system is discrete (x+ = ...)",
                           item.name_span, hint="use `logic ltl;` or write x' = ... equations")
    return item.name


def predicate_scope(kinds: dict[str, str], consts: dict[str, float],
                    system: A.System | None) -> Scope:
    """Predicates use states and, in continuous time, t."""
    discrete = system is not None and system.time == "discrete"
    role_msg = "a proposition cannot use {role} '{{name}}'"
    role_hint = ("propositions are sets of states; inputs and disturbances are quantified "
                 "by the solver")
    why_not = {r: (role_msg.format(role=r), role_hint) for r in ("input", "disturbance")}
    why_not["time"] = ("time 't' in a discrete-time system",
                       "t is continuous time; a discrete system (x+ = ...) has steps, not time")
    allowed = {"state"} | (set() if discrete else {"time"})
    return Scope(kinds, consts, frozenset(allowed), why_not)


def resolve_horizon(item: HorizonItem | None, scope: Scope,
                    system: A.System | None) -> float | None:
    if item is None:
        return None
    value = fold(item.expr, scope)
    if not isinstance(value, A.Num) or value.value <= 0:
        raise CompileError("the horizon must be a positive number", item.expr.span,
                           hint="write e.g. `horizon 40;` (seconds)")
    if system is not None and system.time == "discrete" and not float(value.value).is_integer():
        raise CompileError("a discrete-time horizon counts steps and must be an integer",
                           item.expr.span, hint=f"write `horizon {math.ceil(value.value)};`")
    return value.value


def resolve_backends(items: tuple, system: A.System | None) -> tuple[A.BackendBlock, ...]:
    n_states = len(system.states) if system else None
    states = tuple(s.name for s in system.states) if system else None
    seen: set[str] = set()
    out = []
    for item in (i for i in items if isinstance(i, BackendItem)):
        backend_schema.check_backend_name(item.name, item.name_span)
        if item.name in seen:
            raise CompileError(f"duplicate backend block '{item.name}'", item.name_span,
                               hint="merge the options into one block")
        seen.add(item.name)
        keys: set[str] = set()
        for option, key_span in item.options:
            if option.key in keys:
                raise CompileError(f"duplicate option '{option.key}'", key_span,
                                   hint="give each option once")
            keys.add(option.key)
            backend_schema.check_option(item.name, option, key_span, n_states, states)
        out.append(A.BackendBlock(item.name, tuple(o for o, _ in item.options), item.span))
    return tuple(out)


def resolve_file(declared: tuple, path: str, source: str,
                 params: Mapping[str, float] | None = None) -> A.SpecFile:
    kinds = check_names(declared)
    items = unwrap(declared)
    consts = resolve_consts(items, kinds, params)
    const_values = {c.name: c.value for c in consts}
    system_item = single(items, SystemItem, "system")
    system = resolve_system(system_item, kinds, const_values) if system_item else None
    logic_item = single(items, LogicItem, "logic")
    logic = resolve_logic(logic_item, system)
    horizon_item = single(items, HorizonItem, "horizon")
    horizon = resolve_horizon(horizon_item, Scope(kinds, const_values, frozenset(),
                                                     numbers_only("the horizon")), system)
    scope = predicate_scope(kinds, const_values, system)
    props = tuple(A.PropDecl(p.name, resolve_formula(p.body, scope, FormulaRules(False)), p.span)
                  for p in items if isinstance(p, A.PropDecl))
    check_prop_cycles({p.name: p.body for p in props})
    rules = spec_rules(logic)
    specs = tuple(A.SpecDecl(s.name, resolve_formula(s.body, scope, rules), s.span)
                  for s in items if isinstance(s, A.SpecDecl))
    return A.SpecFile(path, logic, consts, system, props, specs, horizon,
                      resolve_backends(items, system), span=whole_span(path, source),
                      source=source,
                      logic_span=logic_item.span if logic_item else A.UNKNOWN_SPAN,
                      horizon_span=horizon_item.span if horizon_item else A.UNKNOWN_SPAN)


def spec_rules(logic: str | None) -> FormulaRules:
    return FormulaRules(True, next_allowed=logic != "ltl_ct",
                        next_error=A.next_not_in_ltl_ct())


def whole_span(path: str, source: str) -> Span:
    lines = source.split("\n")
    return Span(path, 1, 1, len(lines), len(lines[-1]) + 1, source)
