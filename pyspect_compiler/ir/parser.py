"""Reading the textual IR (grammars/ir.lark) back into a `Program`.

print -> parse gives an equal program (a tested property). Names and types
are taken as written; `verifier.verify` checks that they are consistent.
Every malformed input is a CompileError at its line and column.
"""

from __future__ import annotations

from functools import cache
from importlib import resources

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedInput

from ..diagnostics import CompileError, Span
from .affine import Affine, Chain, Interval
from .approx import Approx
from .core import Instr, Program, SpecBlock, Value
from .ops import OPS
from .types import KINDS, SetType


@cache
def _lark() -> Lark:
    text = resources.files("pyspect_compiler.grammars").joinpath("ir.lark").read_text()
    return Lark(text, parser="lalr", propagate_positions=True, maybe_placeholders=False)


def parse_program(text: str, file: str = "<ir>") -> Program:
    try:
        tree = _lark().parse(text)
    except UnexpectedInput as err:
        span = Span(file, err.line, err.column, err.line, err.column + 1, text)
        raise CompileError("malformed IR", span,
                           hint="see pyspect_compiler/ir/printer.py for the textual form") from None
    return _Reader(file, text).program(tree)


class _Reader:
    def __init__(self, file: str, text: str) -> None:
        self.file, self.text = file, text
        self.values: dict[str, Value] = {}

    def span(self, node: Tree | Token) -> Span:
        m = node if isinstance(node, Token) else node.meta
        return Span(self.file, m.line, m.column, m.end_line, m.end_column, self.text)

    def program(self, tree: Tree) -> Program:
        return Program(tuple(self.block(b) for b in tree.children))

    def block(self, tree: Tree) -> SpecBlock:
        name, logic, backend, *instrs, ret = tree.children
        body = tuple(self.instr(i) for i in instrs)
        return SpecBlock(str(name), str(logic), str(backend), body, self.use(ret))

    def use(self, token: Token) -> Value:
        value = self.values.get(token[1:])
        if value is None:
            raise CompileError(f"{token} is used before it is defined", self.span(token),
                               hint="define every value before its first use")
        return value

    def instr(self, tree: Tree) -> Instr:
        result, opname, *rest = tree.children
        if str(opname) not in OPS:
            raise CompileError(f"unknown op `{opname}`", self.span(opname),
                               hint="ops: " + ", ".join(OPS))
        operands: tuple[Value, ...] = ()
        if rest and isinstance(rest[0], Tree) and rest[0].data == "operands":
            operands = tuple(self.use(t) for t in rest.pop(0).children)
        *attr_nodes, type_node = rest
        attrs = self.attrs(str(opname), attr_nodes, tree)
        name = result[1:]
        if name in self.values:
            raise CompileError(f"{result} is bound twice", self.span(result),
                               hint="SSA: every value is bound once")
        value = Value(name, self.type(type_node))
        self.values[name] = value
        return Instr(value, str(opname), operands, attrs)

    # ------------------------------------------------------------ attrs

    def attrs(self, op: str, nodes: list[Tree], tree: Tree) -> tuple:
        kinds = dict(OPS[op].attrs)
        if op == "box":
            return (("bounds", tuple((str(n.children[0]), self.number(n.children[1]),
                                      self.number(n.children[2])) for n in nodes)),)
        if not kinds:
            if nodes:
                raise CompileError(f"{op} takes no attributes", self.span(nodes[0]))
            return ()
        if not nodes:
            raise CompileError(f"{op} needs its attributes ({', '.join(kinds)})", self.span(tree))
        (node,) = nodes
        if "strong" in kinds and node.data == "flag_attr" and node.children[0] == "strong":
            return (("strong", node.children[1] == "true"),)
        pred = self.predicate(node) if node.data in ("interval", "chain") else None
        if op == "prop" and pred is not None:
            return (("pred", pred),)
        if op == "halfspace" and isinstance(pred, Chain) and _is_halfspace(pred):
            return (("coeffs", pred.terms[0].coeffs), ("bound", pred.terms[1].const))
        raise CompileError(f"bad attributes for {op}", self.span(node),
                           hint=f"{op} takes {', '.join(kinds)}")

    def predicate(self, node: Tree) -> Interval | Chain:
        if node.data == "interval":
            expr, lo, hi = node.children
            return Interval(self.affine(expr), self.number(lo), self.number(hi))
        terms = tuple(self.affine(c) for c in node.children[::2])
        return Chain(terms, tuple(str(c) for c in node.children[1::2]))

    def affine(self, node: Tree) -> Affine:
        first, *rest = node.children
        sign = -1.0 if len(first.children) == 2 else 1.0
        coeffs: list[tuple[str, float]] = []
        const = 0.0
        signed = [(sign, first.children[-1])]
        signed += [(-1.0 if op.children[0] == "-" else 1.0, t) for op, t in zip(
            rest[::2], rest[1::2], strict=True)]
        for s, term in signed:
            if term.data == "constant":
                const += s * float(term.children[0])
            elif term.data == "unit":
                coeffs.append((str(term.children[0]), s))
            else:
                coeffs.append((str(term.children[1]), s * float(term.children[0])))
        return Affine(tuple(coeffs), const)

    def number(self, node: Tree) -> float:
        return -float(node.children[-1]) if len(node.children) == 2 else float(node.children[0])

    # ------------------------------------------------------------- type

    def type(self, node: Tree) -> SetType:
        approx, *fields = node.children
        kind, varying, tube = None, False, None
        for f in fields:
            key = str(f.children[0])
            if len(f.children) == 2 and key == "tube":
                tube = self.approx(f.children[1])
            elif key in KINDS and kind is None:
                kind = key
            elif key == "varying":
                varying = True
            else:
                raise CompileError(f"unknown type field `{key}`", self.span(f),
                                   hint="set<APPROX, static|temporal[, varying][, tube=APPROX]>")
        if kind is None:
            raise CompileError("a set type needs its kind", self.span(node),
                               hint="set<APPROX, static|temporal>")
        return SetType(self.approx(approx), kind, varying, tube)

    def approx(self, token: Token) -> Approx:
        try:
            return Approx(str(token))
        except ValueError:
            raise CompileError(f"unknown approximation `{token}`", self.span(token),
                               hint="exact, under, over or invalid") from None


def _is_halfspace(pred: Chain) -> bool:
    lhs, rhs = pred.terms
    return pred.ops == ("<=",) and lhs.const == 0 and not rhs.coeffs
