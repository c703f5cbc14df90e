"""A tiny expression reader for the dynamics tests (the real parser lives in frontend/).

It builds resolved AST nodes with 1-based single-line spans, so tests can write
`expr("v*tan(delta)/L", ...)` and check error positions against column numbers.
"""

from __future__ import annotations

import re

from pyspect_compiler.diagnostics import Span
from pyspect_compiler.frontend.ast import (
    BinOp,
    Call,
    Equation,
    Expr,
    Neg,
    Num,
    System,
    Var,
    VarDecl,
)

TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:e-?\d+)?)|([A-Za-z_]\w*)|(.))")
FILE = "test.spec"


class _Reader:
    def __init__(self, text: str, roles: dict[str, str], consts: dict[str, float]) -> None:
        self.tokens = [(m.group(1) or m.group(2) or m.group(3), m.start(m.lastindex), m.end())
                       for m in TOKEN.finditer(text) if m.lastindex]
        self.i, self.roles, self.consts = 0, roles, consts

    def peek(self) -> str | None:
        return self.tokens[self.i][0] if self.i < len(self.tokens) else None

    def take(self) -> tuple[str, int, int]:
        self.i += 1
        return self.tokens[self.i - 1]

    def span(self, start: int, end: int) -> Span:
        return Span(FILE, 1, start + 1, 1, end + 1)

    def binary(self, ops: str, operand) -> tuple[Expr, int, int]:
        left, start, end = operand()
        while self.peek() is not None and self.peek() in ops:
            op = self.take()[0]
            right, _, end = operand()
            left = BinOp(op, left, right, self.span(start, end))
        return left, start, end

    def expr(self):
        return self.binary("+-", self.term)

    def term(self):
        return self.binary("*/", self.unary)

    def unary(self):
        if self.peek() == "-":
            _, start, _ = self.take()
            inner, _, end = self.unary()
            return Neg(inner, self.span(start, end)), start, end
        base, start, end = self.atom()
        if self.peek() == "^":
            self.take()
            exponent, _, end = self.unary()
            return BinOp("^", base, exponent, self.span(start, end)), start, end
        return base, start, end

    def atom(self):
        text, start, end = self.take()
        if text == "(":
            inner, _, _ = self.expr()
            end = self.take()[2]
            return inner, start, end
        if text[0].isdigit():
            return Num(float(text), self.span(start, end)), start, end
        if self.peek() == "(":
            self.take()
            args = [self.expr()[0]]
            while self.peek() == ",":
                self.take()
                args.append(self.expr()[0])
            end = self.take()[2]
            return Call(text, tuple(args), self.span(start, end)), start, end
        if text in self.consts:
            return Num(self.consts[text], self.span(start, end)), start, end
        return Var(text, self.roles[text], self.span(start, end)), start, end


def expr(text: str, roles: dict[str, str] | None = None,
         consts: dict[str, float] | None = None) -> Expr:
    """Read `text`; every name not in consts needs a role (default: state)."""
    roles = dict(roles or {})
    for name in re.findall(r"[A-Za-z_]\w*", text):
        roles.setdefault(name, "state")
    reader = _Reader(text, roles, consts or {})
    out = reader.expr()[0]
    assert reader.peek() is None, f"trailing input in {text!r}"
    return out


def col(text: str, fragment: str) -> Span:
    """The span of the first occurrence of fragment in text."""
    start = text.index(fragment)
    return Span(FILE, 1, start + 1, 1, start + 1 + len(fragment))


def equation_span(k: int) -> Span:
    """The span `system` gives its k-th equation (0-based)."""
    return Span(FILE, 20 + k, 1, 20 + k, 30)


def system(states: dict, equations: dict[str, str], inputs: dict | None = None,
           dists: dict | None = None, consts: dict | None = None, kind: str = "'",
           periodic: tuple[str, ...] = ()) -> System:
    """A resolved System from {name: (lo, hi)} boxes and {state: rhs text} equations."""
    inputs, dists = inputs or {}, dists or {}
    roles = {**{s: "state" for s in states}, **{u: "input" for u in inputs},
             **{d: "disturbance" for d in dists}, "t": "time"}

    def decls(boxes: dict, role: str) -> tuple[VarDecl, ...]:
        return tuple(VarDecl(n, role, float(lo), float(hi), n in periodic,
                             Span(FILE, 2 + k, 1, 2 + k, 10))
                     for k, (n, (lo, hi)) in enumerate(boxes.items()))

    eqs = tuple(Equation(s, kind, expr(rhs, roles, consts), Span(FILE, 20 + k, 1, 20 + k, 30))
                for k, (s, rhs) in enumerate(equations.items()))
    return System("sys", decls(states, "state"), decls(inputs, "input"),
                  decls(dists, "disturbance"), eqs)
