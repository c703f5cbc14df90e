"""Reading the textual IR (grammars/ir.lark) back into a `Program`.

print -> parse gives an equal program (a tested property). Names and types
are taken as written; `verifier.verify` checks that they are consistent.
Every malformed input is a CompileError at its line and column.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedInput

from ..diagnostics import CompileError, Span
from ..frontend.syntax import end_span
from ..utils import postorder
from .affine import Affine, Chain, Interval
from .approx import Approx
from .attrs import FORMS, KINDS
from .core import Instr, Program, SpecBlock, Value
from .level import read_predicate
from .ops import OPS
from .types import KINDS as SET_KINDS
from .types import SetType


@cache
def _lark() -> Lark:
    text = resources.files("pyspect_compiler.grammars").joinpath("ir.lark").read_text()
    return Lark(text, parser="lalr", propagate_positions=True, maybe_placeholders=False,
                start=["start", "predicate"])


def parse_program(text: str, file: str = "<ir>") -> Program:
    text = text.removeprefix("\ufeff")  # an editor's byte-order mark is no part of the IR
    try:
        tree = _lark().parse(text, start="start")
    except UnexpectedInput as err:
        raise _syntax_error(err, text, file) from None
    return _Reader(file, text).program(tree)


# the IR's named terminals in words (grammars/ir.lark); the others are their literal text
_WORDS = {"VALUE": "a value (%name)", "OPNAME": "an op name", "NAME": "a name",
          "NUMBER": "a number", "STRING": "a string", "FLAG": "true or false",
          "CMP": "a comparison", "$END": "the end of the IR"}


def _syntax_error(err: UnexpectedInput, text: str, file: str) -> CompileError:
    """What the parser found, where, and what it would have taken there."""
    if isinstance(err, UnexpectedCharacters):
        found = f"character {text[err.pos_in_stream]!r}"
        span = Span(file, err.line, err.column, err.line, err.column + 1, text)
        names = err.allowed or set()
    else:
        token = getattr(err, "token", None)
        at_end = token is None or token.type == "$END"
        found = "end of the IR" if at_end else repr(str(token))
        span = end_span(text, file) if at_end else Span(
            file, token.line, token.column, token.end_line, token.end_column, text)
        trial = getattr(err, "interactive_parser", None)
        names = trial.accepts() if trial is not None else getattr(err, "expected", set())
    wanted = sorted({_terminal_text(name) for name in names})
    expected = wanted[0] if len(wanted) == 1 else "one of " + ", ".join(wanted)
    return CompileError(f"malformed IR: unexpected {found}; expected {expected}", span,
                        hint="see pyspect_compiler/ir/printer.py for the textual form")


def _terminal_text(name: str) -> str:
    if name in _WORDS:
        return _WORDS[name]
    pattern = _lark().get_terminal(name).pattern
    return repr(pattern.value) if pattern.type == "str" else name.lower()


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
        """The attribute tuple in the op's schema order, from its pretty or generic form."""
        opdef = OPS[op]
        schema = dict(opdef.attrs)
        if nodes and nodes[0].data == "generic_attrs":
            values = self.generic(op, schema, nodes[0])
        elif not schema:
            if nodes:
                raise CompileError(f"{op} takes no attributes", self.span(nodes[0]))
            return ()
        elif opdef.syntax is None:
            raise CompileError(f"{op} has no pretty attribute form", self.span(nodes[0] if nodes
                                                                              else tree),
                               hint="write {" + ", ".join(f"{k} = ..." for k in schema) + "}")
        else:
            try:
                values = FORMS[opdef.syntax].read(nodes, self)
            except ValueError:
                where = nodes[0] if nodes else tree
                raise CompileError(f"bad attributes for {op}" if nodes else
                                   f"{op} needs its attributes ({', '.join(schema)})",
                                   self.span(where), hint=f"{op} takes {', '.join(schema)}"
                                   ) from None
        missing = [k for k in schema if k not in values]
        if missing:
            raise CompileError(f"{op} needs its attributes ({', '.join(missing)})",
                               self.span(tree), hint=f"{op} takes {', '.join(schema)}")
        return tuple((k, values[k]) for k in schema)

    def generic(self, op: str, schema: dict[str, str], node: Tree) -> dict:
        values: dict = {}
        for item in node.children:
            key, literal = item.children
            if str(key) not in schema:
                raise CompileError(f"{op} has no attribute `{key}`", self.span(key),
                                   hint=f"{op} takes " + (", ".join(schema) or "no attributes"))
            kind = KINDS[schema[str(key)]]
            try:
                values[str(key)] = kind.decode(self.literal(literal), self.predicate_text)
            except ValueError as err:
                raise CompileError(f"attribute `{key}` of {op} needs {err}", self.span(literal),
                                   hint=f"a {kind.name} value") from None
        return values

    def literal(self, node: Tree | Token) -> object:
        """An attribute literal; lists and maps nest as deep as the text does, so the
        walk keeps its own stack (utils.postorder), not Python's."""
        return postorder(node, _literal_parts, self._literal_node)

    def _literal_node(self, node: Tree | Token, parts: list[object]) -> object:
        if isinstance(node, Token):
            return node
        if node.data == "number":
            return self.number(node)
        if node.data == "flag":
            return node.children[0] == "true"
        if node.data == "string":
            return json.loads(node.children[0])
        if node.data == "list":
            return parts
        keys = [str(e.children[0]) for e in node.children if e is not None]
        return dict(zip(keys, parts, strict=True))

    def predicate_text(self, text: str) -> Interval | Chain:
        """An affine predicate in the IR's own grammar, else a nonlinear one (ir/level.py)."""
        try:
            return self.predicate(_lark().parse(text, start="predicate"))
        except UnexpectedInput:
            return read_predicate(text)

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
            elif key in SET_KINDS and kind is None:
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


def _literal_parts(node: Tree | Token) -> list[Tree | Token]:
    """The nested literals of a list or a map (none for a scalar)."""
    if isinstance(node, Token) or node.data not in ("list", "map"):
        return []
    if node.data == "list":
        return [c for c in node.children if c is not None]
    return [e.children[1] for e in node.children if e is not None]
