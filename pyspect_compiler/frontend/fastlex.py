"""The tokens of spec.lark for the hand-written fast parser (frontend/fastparse.py).

Everything here is read from the grammar text: the terminal regexes, the
keywords (quoted words), the punctuation (quoted non-words, longest first,
as Lark's lexer orders them) and the operator spellings (`*_op` rules).

A token is `(kind, text, line, column, end_column)` with Lark's 1-based
positions (tokens never span lines). `kind` is the text itself for a keyword
or punctuation, else "NAME", "NUMBER" or "STRING"; the last token is "$END".
Anything this lexer is unsure of (a character it cannot match, an
unterminated comment) raises `Bail`: the caller then runs Lark, whose
diagnostics are the reference.
"""

from __future__ import annotations

import re
from functools import cache


class Bail(Exception):  # noqa: N818 (not an error: "let Lark decide")
    """The fast path declines this input; Lark parses it (and reports any error)."""


Token = tuple[str, str, int, int, int]

_REGEX_TERMINALS = ("WS", "COMMENT", "BLOCK_COMMENT", "NUMBER", "NAME", "STRING")
_KIND_OF_GROUP = {"WS": None, "COMMENT": None, "BLOCK_COMMENT": None}


class Lexicon:
    """What the grammar says about tokens."""

    def __init__(self, grammar: str) -> None:
        terminals = dict(re.findall(r"^([A-Z_]+): /(.*)/$", grammar, re.MULTILINE))
        literals = set(re.findall(r'"([^"\\]+)"', _strip_regexes(grammar)))
        word = re.compile(terminals["NAME"])
        self.keywords = frozenset(s for s in literals if word.fullmatch(s))
        punct = sorted(literals - self.keywords, key=lambda s: (-len(s), s))
        self.op_rules = {name: tuple(re.findall(r'"([^"]+)"', body)) for name, body in
                         re.findall(r"^(\w+_op): (.*)$", grammar, re.MULTILINE)}
        self.cmp = frozenset(re.findall(r'"([^"]+)"',
                                        re.search(r"^CMP: (.*)$", grammar, re.MULTILINE)[1]))
        groups = [f"(?P<{t}>{_noncapturing(terminals[t])})" for t in _REGEX_TERMINALS]
        groups.append("(?P<PUNCT>" + "|".join(re.escape(p) for p in punct) + ")")
        self.pattern = re.compile("|".join(groups))

    def tokens(self, text: str) -> list[Token]:
        out: list[Token] = []
        append, keywords = out.append, self.keywords
        line, line_start, pos = 1, 0, 0
        for m in self.pattern.finditer(text):
            start, value, group = m.start(), m.group(), m.lastgroup
            if start != pos:
                raise Bail  # a character no terminal matches
            pos = m.end()
            if group in _KIND_OF_GROUP:
                breaks = value.count("\n")
                if breaks:
                    line += breaks
                    line_start = start + value.rindex("\n") + 1
                continue
            if group == "PUNCT":
                if value == "/" and text.startswith("/*", start):
                    raise Bail  # an unterminated comment
                kind = value
            elif group == "NAME":
                kind = value if value in keywords else "NAME"
            else:
                kind = group
            col = start - line_start + 1
            append((kind, value, line, col, col + len(value)))
        if pos != len(text):
            raise Bail
        col = pos - line_start + 1
        append(("$END", "", line, col, col))
        return out


def _strip_regexes(grammar: str) -> str:
    """The grammar without its /regex/ terminals and comments (their quotes are not literals)."""
    no_regex = re.sub(r"^([A-Z_]+): /.*/$", "", grammar, flags=re.MULTILINE)
    return re.sub(r"^\s*//.*$", "", no_regex, flags=re.MULTILINE)


def _noncapturing(pattern: str) -> str:
    return re.sub(r"(?<!\\)\((?!\?)", "(?:", pattern)


@cache
def lexicon() -> Lexicon:
    from .syntax import grammar_text

    return Lexicon(grammar_text())
