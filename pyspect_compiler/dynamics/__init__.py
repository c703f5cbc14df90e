"""From a resolved `System` to the numerical models the runtimes consume."""

from .hj import hj_system
from .jaxgen import to_jax
from .linear import linear_matrices, linear_system, zoh
from .model import HJSystem, LinearSystem
from .symbolic import affine_decompose, diff, free_vars, simplify
from .text import to_python, to_text

__all__ = [
    "HJSystem", "LinearSystem", "affine_decompose", "diff", "free_vars", "hj_system",
    "linear_matrices", "linear_system", "simplify", "to_jax", "to_python", "to_text", "zoh",
]
