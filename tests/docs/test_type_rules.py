"""docs/semantics.md's type-rule table is generated from the op table and the backends'
registrations (pyspect_compiler/backends/rule_table.py): it fails when they drift.
Rewrite it deliberately with `pytest --regen-golden tests/docs/test_type_rules.py`."""

from pathlib import Path

import pytest

from pyspect_compiler.backends import rule_table
from pyspect_compiler.ir import rules
from pyspect_compiler.ir.ops import OpDef, register_op, unregister_op

DOC = Path(__file__).resolve().parents[2] / "docs" / "semantics.md"


def test_the_type_rule_table_in_the_docs_is_generated(regen_golden):
    in_sync = rule_table.sync(DOC, write=regen_golden)
    assert in_sync, "docs/semantics.md's type-rule table drifted; rerun with --regen-golden"


def test_the_table_says_what_the_checker_reads():
    table = rule_table.type_rule_table()
    row = next(line for line in table.splitlines() if line.startswith("| `always_until_d` |"))
    assert row.endswith("| no (discrete-time op) | exact; under with `reduction = under` |")
    reach = next(line for line in table.splitlines() if line.startswith("| `reach` |"))
    assert "| under | no (continuous-time op) |" in reach


def test_a_new_op_shows_up_in_the_table():
    register_op(OpDef("shrink", "set", ("arg",), (("margin", "float"),), temporal=False,
                      dynamic=False, rule=rules.leaf))
    try:
        table = rule_table.type_rule_table()
        drifted = rule_table.with_table(DOC.read_text()) != DOC.read_text()
    finally:
        unregister_op("shrink")
    assert "| `shrink` | arg | margin (float) | exact |  | no: the hj backend has no rule" in table
    assert drifted  # the doc test above would now fail


@pytest.mark.parametrize("marker", [rule_table.BEGIN, rule_table.END])
def test_the_markers_are_in_the_doc(marker):
    assert DOC.read_text().count(marker) == 1
