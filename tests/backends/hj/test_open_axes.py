"""Open axes (`state x in [a, b] open;`): the interval is a window of an unbounded axis.

Trajectories may leave it and the values beyond it are extrapolated away from zero, as
hj_reachability's default boundary does; without `open` the box stays the universe.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyspect_compiler import compile_spec
from pyspect_compiler.backends.hj.runtime.grid import Grid
from pyspect_compiler.cli import main

SPEC = """system di {{
  state x in [-6, 6]{axis};
  state v in [-3, 3];
  input u in [-1, 1];
  x' = v;
  v' = u;
}}
prop p = v in [-2, 2];
spec safe = G p;
horizon 1;
backend hj {{ grid = [41, 41]; accuracy = first; }}
"""


def safe(axis: str):
    return compile_spec(SPEC.format(axis=axis), "hj").run()["safe"]


def test_an_open_axis_lets_trajectories_leave_the_window():
    """G v in [-2, 2]: u = 0 keeps v, so with x open every |v| <= 2 is safe; with the box
    as the universe, a state near x = 6 moving right leaves it and is not."""
    opened, walled = safe(" open"), safe("")
    assert opened.contains({"x": 5.7, "v": 1.5}) and opened.contains({"x": -5.7, "v": -1.5})
    assert not walled.contains({"x": 5.7, "v": 1.5})
    assert walled.contains({"x": 0.0, "v": 1.5})
    x, v = np.meshgrid(*(np.asarray(a) for a in opened.grid.axes), indexing="ij")
    clear = np.abs(np.abs(v) - 2.0) > 0.1
    np.testing.assert_array_equal((opened.values <= 0)[clear], (np.abs(v) <= 2.0)[clear])


def test_run_warns_where_the_result_reaches_an_open_edge():
    report = safe(" open").report()
    assert report.fields["open_edges"] == ["x"]
    assert any("open window of x" in w for w in report.warnings)
    assert "open_edges" not in safe("").report().fields


def test_open_ghost_cells_extrapolate_away_from_zero():
    hj = pytest.importorskip("hj_reachability")
    grid = Grid.over_box(("x",), (0.0,), (1.0,), (6,), (False,), "float32", (True,))
    for line in ([3.0, 1.0, -1.0, -2.0, 0.5, 2.0], [-1.0, -3.0, 2.0, 4.0, -1.0, -0.5]):
        values = np.asarray(line, dtype=np.float32)
        expected = hj.boundary_conditions.extrapolate_away_from_zero(values, 3)
        np.testing.assert_allclose(np.asarray(grid.pad(values, 0, 3)), expected)
        for offset in (-3, -1, 1, 3):
            shifted = np.asarray(grid.shifted(values, 0, offset))
            np.testing.assert_allclose(shifted, np.asarray(expected)[3 + offset:9 + offset])


def test_open_prints_and_parses_back_and_is_reserved(capsys):
    from pyspect_compiler import parse
    from pyspect_compiler.diagnostics import CompileError
    from pyspect_compiler.frontend.printer import format_spec_file

    f = parse(SPEC.format(axis=" open"))
    assert f.system.states[0].open and not f.system.states[1].open
    assert "state x in [-6, 6] open;" in format_spec_file(f)
    assert parse(format_spec_file(f)) == f
    with pytest.raises(CompileError, match="'open' is a reserved word"):
        parse("const open = 1;")


def test_hz_rejects_an_open_axis_at_its_declaration(capsys, tmp_path):
    path = tmp_path / "o.spec"
    path.write_text(SPEC.format(axis=" open"))
    code = main(["check", str(path), "--backend", "hz"])
    out = capsys.readouterr().out
    assert code == 2
    assert f"{path}:2:3: error: the hz backend needs a bounded state box: state `x` is open" in out
