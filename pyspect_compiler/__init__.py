"""pyspect-compiler: temporal-logic specifications compiled to reachability programs."""

from .diagnostics import CompileError, Span
from .frontend import parse, parse_formula

__all__ = ["CompileError", "Span", "parse", "parse_formula"]
