"""A fused pair of passes gives exactly what running the two passes in turn gives."""

from pathlib import Path

import pytest

from pyspect_compiler.frontend import parse
from pyspect_compiler.ir.build import build_program
from pyspect_compiler.ir.printer import format_program
from pyspect_compiler.passes import FUSED, REGISTRY

SPECS = sorted((Path(__file__).resolve().parents[2] / "specs").glob("*.spec"))
FORMULAS = ["G (p U q)", "!X p | F (p -> q)", "(p R !q) & (p W q) & (p <-> !q)", "F p | F p"]


def _programs():
    for path in SPECS:
        yield path.stem, parse(path.read_text())
    for k, formula in enumerate(FORMULAS):
        text = ("system s { state x in [-5, 5]; input u in [-1, 1]; x' = u; }\n"
                "prop p = x in [0, 1];\nprop q = x - t <= 2 & x >= -1;\n"
                f"spec s = {formula};\nhorizon 3;\n")
        yield f"formula{k}", parse(text)


@pytest.mark.parametrize(("first", "second"), sorted(FUSED))
@pytest.mark.parametrize("logic", ["ltl", "ltl_ct"])
def test_fused_equals_sequential(first, second, logic):
    for label, spec_file in _programs():
        start = REGISTRY["simplify"](REGISTRY["desugar"](REGISTRY["nnf"](
            build_program(spec_file, "hz", logic))))
        sequential = REGISTRY[second](REGISTRY[first](start))
        assert format_program(FUSED[first, second](start)) == format_program(sequential), label
