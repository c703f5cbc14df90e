"""pyspect-compiler: temporal-logic specifications compiled to reachability programs."""

from .diagnostics import CompileError, Span

__all__ = ["CompileError", "Span"]
