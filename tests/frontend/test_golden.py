"""Every example spec parses, resolves and dumps to its golden AST."""

from __future__ import annotations

from pathlib import Path

import pytest

from pyspect_compiler import parse
from pyspect_compiler.frontend.dump import dump_ast

REPO = Path(__file__).resolve().parents[2]
SPECS = sorted((REPO / "specs").glob("*.spec"))
GOLDEN = REPO / "tests" / "golden" / "ast"


def test_the_required_examples_exist():
    names = {p.stem for p in SPECS}
    assert {"double_integrator", "overtaking", "dubins_reach_avoid", "discrete_next",
            "disturbed"} <= names


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_golden_ast(spec: Path, regen_golden: bool):
    dump = dump_ast(parse(spec))
    golden = GOLDEN / f"{spec.stem}.txt"
    if regen_golden:
        golden.write_text(dump, encoding="utf-8")
    assert golden.exists(), f"no golden dump for {spec.name}; run pytest --regen-golden"
    assert dump == golden.read_text(encoding="utf-8")


def test_dump_ignores_spans_and_path():
    text = (REPO / "specs" / "double_integrator.spec").read_text()
    moved = "\n\n// shifted\n" + text.replace("G p;", "G   p;")
    assert dump_ast(parse(text, "a.spec")) == dump_ast(parse(moved, "b.spec"))
