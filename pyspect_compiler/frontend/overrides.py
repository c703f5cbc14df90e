"""Backend options of a resolved spec file: the schema's defaults under the file's
values, and the CLI's `--set BACKEND.KEY=VALUE` overrides (options.py holds the
schema)."""

from __future__ import annotations

from dataclasses import replace

from ..diagnostics import CompileError
from ..options import (
    BACKENDS,
    DEFAULT_GRID_POINTS,
    SCHEMA,
    check_backend_name,
    check_option,
    example,
    normalize,
    split_override,
)
from .ast import BackendBlock, Option, OptionValue, SpecFile


def backend_options(spec_file: SpecFile, backend: str) -> dict[str, OptionValue]:
    """Every option of `backend`: the spec's values over the defaults, normalized."""
    schema = SCHEMA[backend]
    n_states, states = state_counts(spec_file)
    block = spec_file.backend(backend)
    given = {o.key: o for o in block.options} if block else {}
    out: dict[str, OptionValue] = {}
    for key, spec in schema.items():
        if key in given:
            out[key] = normalize(spec, given[key], n_states, states)
        elif spec.kind == "int_list":
            out[key] = (DEFAULT_GRID_POINTS,) * (n_states or 0)
        else:
            out[key] = spec.default
    return out


def state_counts(spec_file: SpecFile) -> tuple[int | None, tuple[str, ...] | None]:
    """(number of states, their names), both None without a system."""
    if spec_file.system is None:
        return None, None
    return len(spec_file.system.states), tuple(s.name for s in spec_file.system.states)


def apply_overrides(spec_file: SpecFile, overrides: list[str]) -> SpecFile:
    """The spec with each `backend.key=value` (the CLI's --set) replacing or adding an option."""
    n_states, states = state_counts(spec_file)
    blocks = {b.name: b for b in spec_file.backends}
    for text in overrides:
        backend, key, value_text, key_span, value_span = split_override(text)
        check_backend_name(backend, key_span)
        if not value_text.strip():
            raise CompileError(f"--set {backend}.{key} has no value", value_span,
                               hint=f"write e.g. --set {backend}.{key}={example(key)}")
        value = parse_override_value(text, len(text) - len(value_text))
        option = Option(key, value, value_span)
        check_option(backend, option, key_span, n_states, states)
        block = blocks.get(backend, BackendBlock(backend, (), key_span))
        kept = tuple(o for o in block.options if o.key != key)
        blocks[backend] = replace(block, options=kept + (option,))
    ordered = tuple(blocks[name] for name in BACKENDS if name in blocks)
    return replace(spec_file, backends=ordered)


def parse_override_value(text: str, start: int) -> OptionValue:
    """Parse text[start:] as an option value, with error columns counted in the whole `text`."""
    from .syntax import parse_tree
    from .transform import to_ast

    padded = " " * start + text[start:]  # keeps columns aligned with the command line
    try:
        return to_ast(parse_tree(padded, "<--set>", start="override_value"), "<--set>", text)
    except CompileError as err:
        raise CompileError(err.message, replace(err.span, source=text), err.hint) from None
