"""Every backend has a rule or a declared "unsupported" for every op of the table."""

import pytest

from pyspect_compiler.backends.base import BACKEND_NAMES, get_backend
from pyspect_compiler.diagnostics import CompileError
from pyspect_compiler.ir.approx import Approx
from pyspect_compiler.ir.ops import OPS
from pyspect_compiler.ir.typing import StaticOnly, Unsupported

OPTIONS = [{}, {"reduction": "under"}, {"tubes": False}]


@pytest.mark.parametrize("options", OPTIONS)
@pytest.mark.parametrize("name", BACKEND_NAMES)
def test_every_op_is_covered(name, options):
    table = get_backend(name).capabilities(options)
    assert set(table) == set(OPS)
    for op, direction in table.items():
        assert isinstance(direction, Approx | Unsupported | StaticOnly), op
        if isinstance(direction, Unsupported | StaticOnly):
            assert direction.reason


def test_hj_directions():
    table = get_backend("hj").capabilities({})
    assert table["reach"] is Approx.UNDER and table["rci"] is Approx.UNDER
    assert all(isinstance(table[op], Unsupported) for op in ("pre", "until_d", "always_d"))
    assert table["intersect"] is Approx.EXACT
    assert all(isinstance(table[op], Unsupported)
               for op, d in OPS.items() if d.family == "logic")


@pytest.mark.parametrize(("reduction", "direction"),
                         [("exact", Approx.EXACT), ("none", Approx.EXACT),
                          ("under", Approx.UNDER)])
def test_hz_reduction_sets_the_direction(reduction, direction):
    table = get_backend("hz").capabilities({"reduction": reduction})
    assert [table[op] for op in ("pre", "until_d", "always_d")] == [direction] * 3
    assert isinstance(table["reach"], Unsupported) and isinstance(table["rci"], Unsupported)


def test_hz_tubes_option():
    hz = get_backend("hz")
    assert hz.tubes({}) is True and hz.tubes({"tubes": False}) is False
    assert get_backend("hj").tubes({}) is True


def test_unknown_backend():
    with pytest.raises(CompileError) as info:
        get_backend("gpu")
    assert info.value.message == "unknown backend 'gpu'"
