"""Source spans and the one error type of the compiler.

Every user-facing failure (syntax, names, dimensions, logic fragment, types,
backend capabilities) is a `CompileError`. It renders as

    file:line:col: error: message
        <the source line>
        <caret under the offending text>
    hint: one line telling the user what to do

Lines and columns are 1-based and count characters, not bytes.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Span:
    """A range of source text: 1-based line/column of its start and end (end exclusive)."""

    file: str
    line: int
    col: int
    end_line: int
    end_col: int
    source: str = field(default="", repr=False, compare=False)

    def source_line(self) -> str:
        lines = self.source.splitlines()
        return lines[self.line - 1] if 0 < self.line <= len(lines) else ""

    def location(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


UNKNOWN_SPAN = Span("pyspect", 0, 0, 0, 0)  # no source position: "pyspect: error: ..."


class CompileError(Exception):
    """The only exception the compiler raises for bad input."""

    def __init__(self, message: str, span: Span | None = None, hint: str = "",
                 notes: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.message = message
        self.span = span or UNKNOWN_SPAN
        self.hint = hint
        self.notes = tuple(notes)

    def render(self, severity: str = "error") -> str:
        """The full diagnostic: location, message, source line with caret, notes, hint
        (`severity` "warning" for a diagnostic that does not stop the compiler)."""
        span = self.span
        out = [f"{span.location()}: {severity}: {self.message}" if span.line
               else f"{span.file}: {severity}: {self.message}"]
        text = span.source_line()
        if text:
            same_line = span.end_line == span.line
            width = (span.end_col - span.col) if same_line else len(text) - span.col + 1
            out.append(f"    {text}")
            out.append("    " + " " * (span.col - 1) + "^" + "~" * max(0, width - 1))
        out.extend(f"note: {n}" for n in self.notes)
        if self.hint:
            out.append(f"hint: {self.hint}")
        return "\n".join(out)

    def __str__(self) -> str:
        return self.render()
