"""Flags every compiling command shares: the file, `--set` overrides, `--allow-over`."""

from __future__ import annotations

import argparse


def add_spec_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="the .spec file")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="K=V",
                        help="override a backend option or a param, e.g. --set hj.grid=181,181, "
                             "--set param.a_max=0.8")
    parser.add_argument("--allow-over", action="store_true",
                        help="accept specs whose result is only an over-approximation")
