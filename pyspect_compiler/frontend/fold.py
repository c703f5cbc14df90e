"""Expression resolution: names -> Num (constants, pi) or Var, constant subtrees folded.

A `Scope` says which names exist and which roles an expression may use here
(a constant uses only constants; dynamics use states, inputs and
disturbances; a predicate uses states and, in continuous time, `t`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..diagnostics import CompileError, Span
from . import ast as A

ROLE_WORDS = {"state": "state", "input": "input", "disturbance": "disturbance",
              "const": "constant", "prop": "proposition", "spec": "spec", "system": "system",
              "time": "time"}


@dataclass
class Scope:
    """kinds: every declared name -> "const", "state", "input", "disturbance", "prop", "spec".

    consts holds the constants visible here (for a const: only the earlier ones).
    allowed: the variable roles this expression may use; why_not: role -> (message, hint).
    """

    kinds: dict[str, str]
    consts: dict[str, float]
    allowed: frozenset[str]
    why_not: dict[str, tuple[str, str]] = field(default_factory=dict)


def numbers_only(what: str) -> dict[str, tuple[str, str]]:
    """Scope.why_not for a value that must be a number (a constant, a bound, the horizon)."""
    hint = "use numbers, constants, pi and functions of them"
    return {role: (f"{what} cannot depend on {ROLE_WORDS[role]} '{{name}}'", hint)
            for role in ("state", "input", "disturbance", "time")}


def text_of(span: Span) -> str:
    """The source text a single-line span covers (for messages)."""
    line = span.source_line()
    end = span.end_col - 1 if span.end_line == span.line else len(line)
    return line[span.col - 1:end]


def fold(expr: A.Expr, scope: Scope) -> A.Expr:
    """The resolved expression: every Name replaced, every constant subtree a Num."""
    if isinstance(expr, A.Num | A.Var):
        return expr
    if isinstance(expr, A.Name):
        return resolve_name(expr, scope)
    if isinstance(expr, A.Neg):
        inner = fold(expr.operand, scope)
        if isinstance(inner, A.Num):
            return A.Num(-inner.value, expr.span)
        return A.Neg(inner, expr.span)
    if isinstance(expr, A.BinOp):
        left, right = fold(expr.left, scope), fold(expr.right, scope)
        if isinstance(left, A.Num) and isinstance(right, A.Num):
            return A.Num(arithmetic(expr.op, left.value, right.value, expr.span), expr.span)
        return A.BinOp(expr.op, left, right, expr.span)
    return fold_call(expr, scope)


def resolve_name(name: A.Name, scope: Scope) -> A.Expr:
    ident = name.id
    if ident in scope.consts:
        return A.Num(scope.consts[ident], name.span)
    if ident == "pi":
        return A.Num(math.pi, name.span)
    role = "time" if ident == "t" else scope.kinds.get(ident)
    if role in scope.allowed:
        return A.Var(ident, role, name.span)
    if role in scope.why_not:
        message, hint = scope.why_not[role]
        raise CompileError(message.format(name=ident), name.span, hint=hint)
    if role == "const":
        raise CompileError(f"constant '{ident}' is used before its declaration", name.span,
                           hint=f"move `const {ident} = ...;` above this line")
    if role is None:
        raise CompileError(f"undefined name '{ident}'", name.span,
                           hint=known_names_hint(scope))
    raise CompileError(f"{ROLE_WORDS[role]} '{ident}' cannot be used in an arithmetic expression",
                       name.span, hint=known_names_hint(scope))


def known_names_hint(scope: Scope) -> str:
    usable = sorted(n for n, k in scope.kinds.items() if k in scope.allowed)
    usable += sorted(scope.consts)
    if "time" in scope.allowed:
        usable.append("t")
    if not usable:
        return "only numbers, constants and pi can be used here"
    return "names usable here: " + ", ".join(usable)


def fold_call(call: A.Call, scope: Scope) -> A.Expr:
    arity = A.FUNCTIONS.get(call.func)
    if arity is None:
        raise CompileError(f"unknown function '{call.func}'", call.span,
                           hint="functions: " + ", ".join(A.FUNCTIONS))
    if len(call.args) != arity:
        raise CompileError(f"{call.func} takes {arity} argument{'s' * (arity > 1)}, "
                           f"got {len(call.args)}", call.span,
                           hint=f"write {call.func}({', '.join('xy'[:arity])})")
    args = tuple(fold(a, scope) for a in call.args)
    if all(isinstance(a, A.Num) for a in args):
        return A.Num(evaluate_function(call.func, [a.value for a in args], call.span), call.span)
    return A.Call(call.func, args, call.span)


FUNCTION_IMPLS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "sqrt": math.sqrt,
                  "exp": math.exp, "abs": abs, "min": min, "max": max}


def evaluate_function(func: str, args: list[float], span: Span) -> float:
    try:
        return finite(float(FUNCTION_IMPLS[func](*args)), span)
    except (ValueError, OverflowError):
        raise CompileError(f"{func} is undefined at {', '.join(f'{a:g}' for a in args)}", span,
                           hint="check the constant arguments") from None


def arithmetic(op: str, a: float, b: float, span: Span) -> float:
    try:
        if op == "+":
            return finite(a + b, span)
        if op == "-":
            return finite(a - b, span)
        if op == "*":
            return finite(a * b, span)
        if op == "/":
            return finite(a / b, span)
        value = math.pow(a, b)
        return finite(value, span)
    except ZeroDivisionError:
        raise CompileError("division by zero", span, hint="check the divisor") from None
    except (ValueError, OverflowError):
        raise CompileError(f"{a:g} ^ {b:g} is not a real number", span,
                           hint="a negative base needs an integer exponent") from None


def finite(value: float, span: Span) -> float:
    if not math.isfinite(value):
        raise CompileError("constant expression overflows", span, hint="use smaller numbers")
    return value
