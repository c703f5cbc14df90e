"""Golden IR text for every spec in specs/ x backend x stage (tests/golden/ir/).

Each golden file is also parsed back (print -> parse gives the same program)
and verified. Regenerate deliberately with `--regen-golden`, then review.
"""

from pathlib import Path

import pytest

from pyspect_compiler.compiler import STAGES, compile_spec

from .spec_helpers import assert_round_trip

REPO = Path(__file__).resolve().parents[2]
SPECS = sorted((REPO / "specs").glob("*.spec"))
GOLDEN = REPO / "tests" / "golden" / "ir"


@pytest.mark.parametrize("backend", ["hj", "hz"])
@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_golden_ir(spec, backend, regen_golden):
    compiled = compile_spec(str(spec), backend,
                            verify_each=True)
    for stage in STAGES:
        assert_round_trip(compiled.stages[stage])
        path = GOLDEN / f"{spec.stem}.{backend}.{stage}.ir"
        text = compiled.text(stage)
        if regen_golden:
            path.write_text(text)
        assert text == path.read_text(), f"{path.name} differs; rerun with --regen-golden"


def test_every_spec_has_golden_files():
    names = {p.name for p in GOLDEN.glob("*.ir")}
    for spec in SPECS:
        for backend in ("hj", "hz"):
            for stage in STAGES:
                assert f"{spec.stem}.{backend}.{stage}.ir" in names
