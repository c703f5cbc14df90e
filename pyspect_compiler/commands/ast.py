"""`pyspect ast FILE`: the resolved AST as a deterministic indented dump."""

from __future__ import annotations

import argparse

from ..frontend import parse_file
from ..frontend.dump import dump_ast


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "ast", help="print the resolved AST of a spec file",
        description="Parse and resolve FILE and print its AST, one node per line (no spans).")
    parser.add_argument("file", metavar="FILE", help="the .spec file")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    print(dump_ast(parse_file(args.file)), end="")
    return 0
