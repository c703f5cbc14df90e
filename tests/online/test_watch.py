"""`pyspect watch`: re-runs on every save, says what it recomputed, survives errors."""

from __future__ import annotations

import os

from pyspect_compiler.commands.watch import watch


def test_watch_reruns_on_each_save_and_reports_errors(tmp_path, capsys, text):
    spec = tmp_path / "di.spec"
    spec.write_text(text)
    edits = iter([
        text.replace("spec reach = p U q;", "spec reach = p U (q & x in [-2, 2]);"),
        text.replace("spec reach = p U q;", "spec reach = p U nope;"),  # an error
        text,  # fixed again: back to values realized before
    ])

    def save_next(_seconds: float) -> None:
        new = next(edits, None)
        if new is not None:
            stamp = os.stat(spec).st_mtime_ns
            spec.write_text(new)
            os.utime(spec, ns=(stamp + 10**9, stamp + 10**9))  # a distinct mtime

    watch(str(spec), "hz", runs=4, sleep=save_next)
    captured = capsys.readouterr()
    runs = captured.out.split("update: ")[1:]
    assert len(runs) == 3  # the run with the error printed no update
    assert "  safe: recomputed %p, %0;" in runs[0]
    assert "  safe: recomputed nothing;" in runs[1] and "reach: recomputed %1" in runs[1]
    assert "values recomputed" in runs[2] and "  reach: recomputed nothing;" in runs[2]
    assert "di.spec:12:18: error: undefined proposition 'nope'" in captured.err
