"""Run many `pyspect` command lines in one subprocess (a process start is the slow part):
each argv's exit status and stderr, or the traceback of anything that escaped, as JSON."""

from __future__ import annotations

import contextlib
import io
import json
import sys
import traceback


def one(argv: list[str]) -> dict:
    from pyspect_compiler.cli import main

    err, out = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            rc = main(argv)
    except SystemExit as stop:
        rc = stop.code if isinstance(stop.code, int) else 2
    except BaseException:  # noqa: BLE001 - the point is to report it
        rc, err = "traceback", io.StringIO(err.getvalue() + traceback.format_exc())
    return {"argv": argv, "rc": rc, "stderr": err.getvalue(), "stdout": out.getvalue()}


if __name__ == "__main__":
    print(json.dumps([one(argv) for argv in json.loads(sys.stdin.read())]))
