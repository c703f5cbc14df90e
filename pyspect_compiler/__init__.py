"""pyspect-compiler: temporal-logic specifications compiled to reachability programs."""

from .diagnostics import CompileError, Span
from .frontend import parse, parse_formula


def __getattr__(name: str):
    # compile_spec pulls in the whole pipeline: import it on first use only
    if name in ("compile_spec", "Compiled"):
        from . import compiler
        return getattr(compiler, name)
    if name == "Workspace":
        from .workspace import Workspace
        return Workspace
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["CompileError", "Compiled", "Span", "Workspace", "compile_spec", "parse",
           "parse_formula"]
