from ..execute import run_compiled

__all__ = ["run_compiled"]
