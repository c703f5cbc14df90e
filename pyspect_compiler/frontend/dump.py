"""A deterministic, indented dump of an AST (no spans): one node per line.

    SpecFile logic=None horizon=40.0
      consts:
        ConstDecl name=a_max value=1.0
          expr: Num value=1.0

Scalar fields go on the node's line; child nodes and tuples of nodes go on
their own lines, labelled with the field name. Only fields that take part in
equality are shown, so two equal ASTs have the same dump; an optional field at its
default None (an operator's absent window) is left out.
"""

from __future__ import annotations

import dataclasses

SKIPPED = {"path"}  # depends on where the file was read from


def is_node(value: object) -> bool:
    return dataclasses.is_dataclass(value) and not isinstance(value, type)


def shown_fields(node: object) -> list[tuple[str, object]]:
    """Fields in equality, less an optional one left at its default None (a window)."""
    return [(f.name, getattr(node, f.name)) for f in dataclasses.fields(node)
            if f.compare and f.name not in SKIPPED
            and not (f.default is None and getattr(node, f.name) is None)]


def scalar(value: object) -> bool:
    if isinstance(value, tuple):
        return not any(is_node(v) for v in value)
    return not is_node(value)


def dump_lines(node: object, indent: int = 0, label: str = "") -> list[str]:
    pad = "  " * indent
    fields = shown_fields(node)
    attrs = " ".join(f"{k}={v!r}" for k, v in fields if scalar(v) and not is_empty_tuple(v))
    head = f"{pad}{label}{type(node).__name__}" + (f" {attrs}" if attrs else "")
    lines = [head]
    for key, value in fields:
        if is_node(value):
            lines += dump_lines(value, indent + 1, f"{key}: ")
        elif isinstance(value, tuple) and not scalar(value):
            lines.append(f"{pad}  {key}:")
            for item in value:
                lines += dump_lines(item, indent + 2)
        elif is_empty_tuple(value):
            lines.append(f"{pad}  {key}: ()")
    return lines


def is_empty_tuple(value: object) -> bool:
    return isinstance(value, tuple) and not value


def dump_ast(node: object) -> str:
    """The dump as text, ending with a newline."""
    return "\n".join(dump_lines(node)) + "\n"
