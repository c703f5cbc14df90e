"""The console script `pyspect`: one subcommand per module in `commands/`.

Each command module defines `register(subparsers)`, which adds its parser and
sets `func(args) -> int`. A `CompileError` anywhere becomes its rendered
diagnostic on stderr and exit status 2; nothing else escapes as a traceback
for bad input.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .diagnostics import CompileError

# Order is the order of `pyspect --help`.
COMMANDS = ("check", "ast", "ir", "emit", "run", "compare", "simulate", "controls", "watch")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pyspect",
        description="Compile temporal-logic specifications to reachability programs.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f".commands.{name}", __package__).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CompileError as err:
        print(err.render(), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
