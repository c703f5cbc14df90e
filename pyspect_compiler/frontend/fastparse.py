"""A hand-written parser of spec.lark that gives exactly what frontend/inline.py gives.

Lark's LALR parser spends most of a big spec's parse in reductions: every
operand climbs the twelve single-step links of the precedence ladder. This
recursive-descent / precedence-climbing parser reads the same language with
the same associativity, calls the same `AstBuilder` methods with the same
positions (a node runs from the first to the last token of its production,
a parenthesized operand's container includes its parentheses), and so
builds an equal AST with equal spans.

It accepts only what it is sure of. On anything else (a token out of place,
a keyword where a name is expected, a builder error such as a sort error,
a nesting too deep for Python's stack) it raises `Bail`, and the caller
parses with Lark: diagnostics, and their order, stay Lark's.
"""

from __future__ import annotations

from functools import cache

from .fastlex import Bail, Token, lexicon
from .inline import Located
from .transform import AstBuilder

__all__ = ["Bail", "fast_parse"]


class PosStr(str):
    """A named token's text with Lark's positions (what builders read from a Token)."""

    def __new__(cls, tok: Token) -> PosStr:
        self = super().__new__(cls, tok[1])
        self.line, self.column, self.end_line, self.end_column = tok[2], tok[3], tok[2], tok[4]
        return self


@cache
def _tables() -> tuple[dict, dict]:
    """kind -> (precedence, builder method, right-associative) for binary formula
    operators (lowest first: -> <->, |, &, U R W), and kind -> method for unary ones."""
    rules = lexicon().op_rules
    binary_levels = [(("implies", "iff"), True), (("or_",), False), (("and_",), False),
                     (("until", "release", "weak_until"), True)]
    binary = {}
    for prec, (methods, right) in enumerate(binary_levels, start=1):
        for method in methods:
            for spelling in rules[method.rstrip("_") + "_op"]:
                binary[spelling] = (prec, method, right)
    unary = {s: m for m in ("not_", "always", "eventually", "next")
             for s in rules[m.rstrip("_") + "_op"]}
    return binary, unary


def fast_parse(text: str, file: str, start: str) -> object:
    """What `parse_ast(text, file, start)` returns, or `Bail`."""
    if start not in ("start", "formula_text"):
        raise Bail
    parser = _Parser(lexicon().tokens(text), AstBuilder(file, text))
    try:
        if start == "start":
            return parser.file()
        body = parser.formula()
        parser.take("$END")
        return parser.b.formula_text(body, body.value)
    except Exception as err:  # a builder's CompileError, a RecursionError: Lark's to report
        raise Bail from err


def _span_of(first, last) -> Located:
    return Located(None, first.line, first.column, last.end_line, last.end_column)


def _tok(tok: Token) -> Located:
    return Located(None, tok[2], tok[3], tok[2], tok[4])


class _Parser:
    def __init__(self, toks: list[Token], builder: AstBuilder) -> None:
        self.toks, self.i, self.b = toks, 0, builder
        self.binary, self.unary_ops = _tables()
        self.cmp = lexicon().cmp

    def kind(self) -> str:
        return self.toks[self.i][0]

    def take(self, kind: str) -> Token:
        tok = self.toks[self.i]
        if tok[0] != kind:
            raise Bail
        self.i += 1
        return tok

    # --------------------------------------------------------------- formulas
    def formula(self, min_prec: int = 1) -> Located:
        left = self.unary()
        toks, binary = self.toks, self.binary
        while True:
            tok = toks[self.i]
            entry = binary.get(tok[0])
            if entry is None or entry[0] < min_prec:
                return left
            prec, method, right_assoc = entry
            self.i += 1
            op_span = self.b._op_span(_tok(tok))
            right = self.formula(prec if right_assoc else prec + 1)
            here = _span_of(left, right)
            here.value = getattr(self.b, method)(here, left.value, op_span, right.value)
            left = here

    def unary(self) -> Located:
        tok = self.toks[self.i]
        method = self.unary_ops.get(tok[0])
        if method is None:
            return self.comparison()
        self.i += 1
        op_span = self.b._op_span(_tok(tok))
        arg = self.unary()
        here = Located(None, tok[2], tok[3], arg.end_line, arg.end_column)
        here.value = getattr(self.b, method)(here, op_span, arg.value)
        return here

    def comparison(self) -> Located:
        left = self.sum()
        kind = self.kind()
        if kind == "in":
            self.i += 1
            interval = self.interval()
            here = _span_of(left, interval)
            here.value = self.b.in_interval(here, left.value, interval.value)
            return here
        if kind not in self.cmp:
            return left
        items, last = [left.value], left
        while self.kind() in self.cmp:
            items.append(self.toks[self.i][1])
            self.i += 1
            last = self.sum()
            items.append(last.value)
        here = _span_of(left, last)
        here.value = self.b.compare(here, *items)
        return here

    # ------------------------------------------------------------- arithmetic
    def _left_assoc(self, operand, methods: dict[str, str]) -> Located:
        left = operand()
        while (method := methods.get(self.kind())) is not None:
            self.i += 1
            right = operand()
            here = _span_of(left, right)
            here.value = getattr(self.b, method)(here, left.value, right.value)
            left = here
        return left

    def sum(self) -> Located:
        return self._left_assoc(self.product, {"+": "add", "-": "sub"})

    def product(self) -> Located:
        return self._left_assoc(self.neg, {"*": "mul", "/": "div"})

    def neg(self) -> Located:
        tok = self.toks[self.i]
        if tok[0] != "-":
            return self.power()
        self.i += 1
        operand = self.neg()
        here = Located(None, tok[2], tok[3], operand.end_line, operand.end_column)
        here.value = self.b.neg(here, operand.value)
        return here

    def power(self) -> Located:
        base = self.atom()
        if self.kind() != "^":
            return base
        self.i += 1
        exponent = self.neg()
        here = _span_of(base, exponent)
        here.value = self.b.pow(here, base.value, exponent.value)
        return here

    def atom(self) -> Located:
        tok = self.toks[self.i]
        kind = tok[0]
        self.i += 1
        here = _tok(tok)
        if kind == "NAME":
            if self.kind() == "(":
                return self.call(tok)
            here.value = self.b.name(here, tok[1])
        elif kind == "NUMBER":
            here.value = self.b.number(here, PosStr(tok))
        elif kind in ("(", "{"):
            inner = self.formula()
            close = self.take(")" if kind == "(" else "}")
            here = Located(inner.value, tok[2], tok[3], close[2], close[4])
            if kind == "{":
                here.value = self.b.set_literal(here, inner.value)
        elif kind == "true":
            here.value = self.b.true(here)
        elif kind == "false":
            here.value = self.b.false(here)
        else:
            raise Bail
        return here

    def call(self, name: Token) -> Located:
        self.take("(")
        args = []
        if self.kind() != ")":
            args.append(self.formula().value)
            while self.kind() == ",":
                self.i += 1
                args.append(self.formula().value)
        close = self.take(")")
        here = Located(None, name[2], name[3], close[2], close[4])
        here.value = self.b.call(here, PosStr(name), *args)
        return here

    def interval(self) -> Located:
        opening = self.take("[")
        lo = self.sum()
        self.take(",")
        hi = self.sum()
        close = self.take("]")
        here = Located(None, opening[2], opening[3], close[2], close[4])
        here.value = self.b.interval(here, lo.value, hi.value)
        return here

    # ----------------------------------------------------------- declarations
    def file(self) -> tuple:
        items = []
        while self.kind() != "$END":
            items.append(self.declaration())
        return tuple(items)  # AstBuilder.start

    def declaration(self) -> object:
        first = self.take(self.kind())
        kind, b = first[0], self.b
        if kind == "system":
            name = PosStr(self.take("NAME"))
            self.take("{")
            items = []
            while self.kind() != "}":
                items.append(self.system_item())
            return b.system_decl(_span_of(_tok(first), _tok(self.take("}"))), name, *items)
        if kind == "backend":
            name = PosStr(self.take("NAME"))
            self.take("{")
            options = []
            while self.kind() != "}":
                options.append(self.option())
            return b.backend_decl(_span_of(_tok(first), _tok(self.take("}"))), name, *options)
        name = None if kind == "horizon" else PosStr(self.take("NAME"))
        if kind in ("prop", "spec", "const"):
            self.take("=")
            body = (self.sum() if kind == "const" else self.formula()).value
        elif kind != "logic" and kind != "horizon":
            raise Bail
        if kind == "horizon":
            body = self.sum().value
        here = _span_of(_tok(first), _tok(self.take(";")))
        if kind == "logic":
            return b.logic_decl(here, name)
        if kind == "horizon":
            return b.horizon_decl(here, body)
        return getattr(b, f"{kind}_decl")(here, name, body)

    def system_item(self) -> object:
        first = self.take(self.kind())
        kind, b = first[0], self.b
        if kind == "NAME":  # an equation: x' = rhs; or x+ = rhs;
            how = self.take(self.kind())[0]
            if how not in ("'", "+"):
                raise Bail
            self.take("=")
            rhs = self.sum().value
            here = _span_of(_tok(first), _tok(self.take(";")))
            method = b.ode if how == "'" else b.difference
            return method(here, PosStr(first), rhs)
        if kind not in ("state", "input", "disturbance"):
            raise Bail
        name = PosStr(self.take("NAME"))
        self.take("in")
        interval = self.interval().value
        periodic = [PosStr(self.take("periodic"))] if kind == "state" and \
            self.kind() == "periodic" else []
        here = _span_of(_tok(first), _tok(self.take(";")))
        return getattr(b, f"{kind}_decl")(here, name, interval, *periodic)

    def option(self) -> object:
        key = self.take("NAME")
        self.take("=")
        value = self.value()
        here = _span_of(_tok(key), _tok(self.take(";")))
        return self.b.option(here, PosStr(key), value)

    def value(self) -> object:
        tok = self.take(self.kind())
        kind, b, here = tok[0], self.b, _tok(tok)
        if kind == "NUMBER":
            return b.number_value(here, PosStr(tok))
        if kind == "-":
            number = self.take("NUMBER")
            return b.negative_number_value(_span_of(here, _tok(number)), PosStr(number))
        if kind == "NAME":
            return b.ident_value(here, PosStr(tok))
        if kind == "STRING":
            return b.string_value(here, PosStr(tok))
        if kind in ("true", "false"):
            return b.true_value(here) if kind == "true" else b.false_value(here)
        if kind != "[":
            raise Bail
        items = []
        if self.kind() != "]":
            items.append(self.value())
            while self.kind() == ",":
                self.i += 1
                items.append(self.value())
        return b.list_value(_span_of(here, _tok(self.take("]"))), *items)
