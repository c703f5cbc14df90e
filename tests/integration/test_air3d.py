"""specs/air3d.spec against hj_reachability's quickstart (the same game, grid and horizon).

On a reduced grid (the full 51 x 40 x 50 is bench/air3d.py): the safe set at t = 0 is the
complement of hj_reachability's backward reachable tube of the capture disk at >= 99.5 % of
the grid points. x and y are `open`, as the quickstart's grid: with walls instead, states
pushed out of the window within 2.8 s would count as unsafe, and the agreement drops.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pyspect_compiler import compile_spec

oracle = pytest.importorskip("tests.backends.hj.oracle")

SPEC = Path(__file__).resolve().parents[2] / "specs" / "air3d.spec"
SHAPE = (26, 20, 25)
LO, HI = (-6.0, -10.0, 0.0), (20.0, 10.0, 2 * np.pi)


def safe_values(text: str) -> np.ndarray:
    compiled = compile_spec(text, "hj", options={"grid": SHAPE})
    return np.asarray(compiled.run()["safe"].values)


@pytest.fixture(scope="module")
def brt():
    return oracle.air3d_brt(LO, HI, SHAPE, horizon=2.8)


def test_air3d_agrees_with_hj_reachability(brt):
    agreement = oracle.sign_agreement(safe_values(SPEC.read_text()), brt)
    assert agreement >= 0.995, agreement


def test_walls_instead_of_open_axes_change_the_answer(brt):
    walled = SPEC.read_text().replace(" open;", ";")
    assert oracle.sign_agreement(safe_values(walled), brt) < 0.99
