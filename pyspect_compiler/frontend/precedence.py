"""The precedence ladder, read from the grammar (grammars/spec.lark): its one home.

spec.lark writes the ladder as a chain of rules, loosest first: each rule has
one pass-through alternative (the next, tighter rule) and its operator
alternatives. Their shape gives the associativity: `a OP rule` recurses on the
right (right-associative), `rule OP a` on the left (left-associative), `OP rule`
is a prefix operator. The printer (frontend/printer.py) and the expression
renderer (dynamics/text.py) put parentheses by these levels.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from .syntax import ast_parser

# the AST operator each operator alternative of the grammar builds (frontend/transform.py)
AST_OP = {"implies": "implies", "iff": "iff", "or_": "or", "and_": "and", "until": "U",
          "release": "R", "weak_until": "W", "not_": "not", "always": "G", "eventually": "F",
          "next": "X", "add": "+", "sub": "-", "mul": "*", "div": "/", "neg": "-", "pow": "^"}


@dataclass(frozen=True)
class Level:
    rule: str  # the grammar rule, e.g. "disjunction"
    rank: int  # 1 for the loosest
    ops: tuple[str, ...]  # AST operators at this level
    assoc: str  # "left", "right", "prefix" or "none"


@cache
def ladder() -> tuple[Level, ...]:
    """The levels from `formula` down to `atom`, loosest first."""
    rules: dict[str, list] = {}
    for rule in ast_parser()[0].rules:
        rules.setdefault(rule.origin.name, []).append(rule)
    levels, name = [], _pass_through(rules["formula"])
    while name is not None:
        ops, assoc = [], "none"
        for alt in rules[name]:
            shape = [s.name for s in alt.expansion]
            if alt.alias in AST_OP:
                ops.append(AST_OP[alt.alias])
                assoc = ("prefix" if len(shape) == 2 else "left" if shape[0] == name
                         else "right")
        levels.append(Level(name, len(levels) + 1, tuple(dict.fromkeys(ops)), assoc))
        name = _pass_through(rules[name])
    return tuple(levels)


def _pass_through(alternatives: list) -> str | None:
    """The rule an alternative `rule: next` passes through to (None at the atoms)."""
    for alt in alternatives:
        if alt.alias is None and len(alt.expansion) == 1 and not alt.expansion[0].is_term:
            return alt.expansion[0].name
    return None


def rank(rule: str) -> int:
    return next(level.rank for level in ladder() if level.rule == rule)
