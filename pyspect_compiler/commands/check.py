"""`pyspect check FILE`: the front end's verdict and a summary of the spec.

Without --backend it parses and resolves the file and prints what it found;
with --backend it hands the resolved file to the compiler pipeline, up to the
approximation type check.
"""

from __future__ import annotations

import argparse
import json

from ..backends.options import BACKENDS, apply_overrides, backend_options
from ..diagnostics import CompileError
from ..frontend import parse_file
from ..frontend.ast import SpecFile, VarDecl
from ..frontend.printer import format_formula, format_value
from .common import add_spec_args

DEFAULT_LOGIC = "backend default (hj: ltl_ct, hz: ltl)"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "check", help="check a spec file and summarize it",
        description="Parse and resolve FILE, print a summary and 'ok'. With --backend, also "
                    "lower it and type-check it against that backend.")
    add_spec_args(parser)
    parser.add_argument("--backend", choices=BACKENDS, help="also check against this backend")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    spec_file = apply_overrides(parse_file(args.file), args.overrides)
    if args.backend:
        return backend_check(spec_file, args)
    summary = summarize(spec_file)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(render(summary))
        print("ok")
    return 0


def backend_check(spec_file: SpecFile, args: argparse.Namespace) -> int:
    try:
        from ..compiler import check_with_backend
    except ImportError as err:
        if getattr(err, "name", None) not in (None, "pyspect_compiler.compiler"):
            raise
        raise CompileError("the backend check is unavailable in this build "
                           "(pyspect_compiler.compiler is missing)", spec_file.span,
                           hint="run `pyspect check FILE` without --backend") from None
    return check_with_backend(spec_file, args)


def var_names(decls: tuple[VarDecl, ...]) -> list[str]:
    return [d.name + (" (periodic)" if d.periodic else "") for d in decls]


def summarize(spec_file: SpecFile) -> dict:
    system = spec_file.system
    return {
        "file": spec_file.path,
        "logic": spec_file.logic,
        "system": None if system is None else {
            "name": system.name, "time": system.time,
            "states": var_names(system.states), "inputs": var_names(system.inputs),
            "disturbances": var_names(system.disturbances)},
        "consts": {c.name: c.value for c in spec_file.consts},
        "props": {p.name: format_formula(p.body) for p in spec_file.props},
        "specs": {s.name: format_formula(s.body) for s in spec_file.specs},
        "horizon": spec_file.horizon,
        "backends": {name: {k: json_value(v) for k, v in backend_options(spec_file, name).items()}
                     for name in BACKENDS},
        "ok": True,
    }


def json_value(value: object) -> object:
    return list(value) if isinstance(value, tuple) else value


def plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def render(summary: dict) -> str:
    lines = [summary["file"], f"  logic:    {summary['logic'] or DEFAULT_LOGIC}"]
    system = summary["system"]
    if system is None:
        lines.append("  system:   none")
    else:
        lines.append(f"  system:   {system['name']}, {system['time']} time")
        for role in ("states", "inputs", "disturbances"):
            names = system[role]
            listing = f" ({', '.join(names)})" if names else ""
            lines.append(f"            {plural(len(names), role[:-1])}{listing}")
    lines += listing_lines("consts", {k: repr(v) for k, v in summary["consts"].items()})
    lines += listing_lines("props", summary["props"])
    lines += listing_lines("specs", summary["specs"])
    horizon = summary["horizon"]
    unit = "steps" if system and system["time"] == "discrete" else "s"
    lines.append(f"  horizon:  {'none' if horizon is None else f'{horizon:g} {unit}'}")
    for name, options in summary["backends"].items():
        shown = " ".join(f"{k}={format_value(tuple(v) if isinstance(v, list) else v)}"
                         for k, v in options.items())
        lines.append(f"  backend {name}: {shown}")
    return "\n".join(lines)


def listing_lines(title: str, items: dict[str, str]) -> list[str]:
    if not items:
        return [f"  {title + ':':9} none"]
    return [f"  {(title + ':') if i == 0 else '':9} {k} = {v}"
            for i, (k, v) in enumerate(items.items())]
