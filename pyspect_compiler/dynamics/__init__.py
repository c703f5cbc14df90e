"""From a resolved `System` to the numerical models the runtimes consume.

Names load on first use: the hz path and `pyspect check` must not import JAX
just because a generated module reads `dynamics.model`.
"""

from importlib import import_module

_WHERE = {
    "HJSystem": "model", "LinearSystem": "model", "affine_decompose": "symbolic",
    "diff": "symbolic", "free_vars": "symbolic", "simplify": "symbolic",
    "linear_matrices": "linear", "linear_system": "linear", "zoh": "linear",
    "to_python": "text", "to_text": "text",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_WHERE[name]}", __name__), name)
