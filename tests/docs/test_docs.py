"""The user documentation says what the code does: the README's listings are the real
files and outputs, and docs/language.md's tables are the grammar's and the option
schema's (so a change to either that the docs do not follow fails here)."""

from __future__ import annotations

import re
from pathlib import Path

from pyspect_compiler.cli import main
from pyspect_compiler.options import SCHEMA

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text(encoding="utf-8")
LANGUAGE = (REPO / "docs" / "language.md").read_text(encoding="utf-8")
SEMANTICS = (REPO / "docs" / "semantics.md").read_text(encoding="utf-8")
GRAMMAR = (REPO / "pyspect_compiler" / "grammars" / "spec.lark").read_text(encoding="utf-8")


def code_blocks_after(text: str, marker: str, count: int) -> list[str]:
    """The first `count` fenced blocks after `marker`."""
    rest = text[text.index(marker):]
    return re.findall(r"```\w*\n(.*?)```", rest, re.DOTALL)[:count]


def test_readme_shows_the_double_integrator_spec_whole():
    (listing,) = code_blocks_after(README, "`specs/double_integrator.spec`, whole:", 1)
    assert listing == (REPO / "specs" / "double_integrator.spec").read_text(encoding="utf-8")


def test_readme_shows_the_bad_spec_and_its_real_error(tmp_path, capsys, monkeypatch):
    source, shown = code_blocks_after(README, "For this `bad.spec`", 2)
    (tmp_path / "bad.spec").write_text(source, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert main(["check", "bad.spec"]) == 2
    command, *output = shown.rstrip("\n").split("\n")
    assert command == "$ pyspect check bad.spec"
    assert capsys.readouterr().err.rstrip("\n").split("\n") == output


def test_readme_links_the_references():
    assert "(docs/language.md)" in README and "(docs/semantics.md)" in README


def table_rows(text: str, heading: str) -> dict[str, list[str]]:
    """The first markdown table after `heading`: first cell -> cells (`\\|` kept as `|`)."""
    rest = text[text.index(heading) + len(heading):]
    rows = {}
    for line in rest.split("\n"):
        if not line.startswith("|"):
            if rows:
                break
            continue
        cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        if not set(cells[0]) <= set("-"):
            rows[cells[0]] = cells
    return rows


def ticked(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def test_every_backend_option_is_documented_with_its_default_and_choices():
    for backend, schema in SCHEMA.items():
        rows = table_rows(LANGUAGE, f"### {backend} ")
        assert set(rows) - {"key"} == {f"`{key}`" for key in schema}, backend
        for key, spec in schema.items():
            _, kind, default, choices, _ = rows[f"`{key}`"]
            if spec.kind == "choice":
                assert ticked(choices) == list(spec.choices), key
                assert ticked(default) == [spec.default], key
            elif spec.kind == "bool":
                assert ticked(default) == [str(spec.default).lower()], key
            elif spec.default is not None:
                assert default == f"{spec.default:g}", key


GRAMMAR_OPS = {"not": "negation", "always": "always", "eventually": "eventually",
               "next": "next", "until": "until", "release": "release",
               "weak_until": "weak until", "and": "and", "or": "or", "implies": "implies",
               "iff": "iff"}


def grammar_spellings() -> dict[str, set[str]]:
    """`and_op: "&" | "&&" | ...` -> {"and": {"&", "&&", ...}}."""
    return {name: set(re.findall(r'"([^"]+)"', body))
            for name, body in re.findall(r"^(\w+)_op: (.*)$", GRAMMAR, re.MULTILINE)}


def test_every_operator_spelling_of_the_grammar_is_documented():
    rows = table_rows(LANGUAGE, "Formulas combine props,")
    spellings = grammar_spellings()
    assert set(spellings) == set(GRAMMAR_OPS)
    for op, row_name in GRAMMAR_OPS.items():
        assert set(ticked(rows[row_name][1])) == spellings[op], op


def test_the_precedence_table_is_the_grammars_ladder():
    """Each level of the formula ladder in spec.lark (`?implication: ... implies_op ...`,
    loosest first) holds the operators that the doc's level of the same rank lists."""
    spellings = grammar_spellings()
    ladder = []
    for rule in re.findall(r"^\?(\w+):((?:.|\n)*?)(?=^\S)", GRAMMAR, re.MULTILINE):
        ops = set(re.findall(r"(\w+)_op", rule[1])) & set(spellings)
        if ops:
            ladder.append(ops)
    rows = table_rows(LANGUAGE, "Precedence, from the loosest")
    documented = []
    for cells in list(rows.values())[1:len(ladder) + 1]:
        symbols = ticked(cells[1])
        documented.append({op for op, spelled in spellings.items() if set(symbols) & spelled})
    assert len(ladder) == 5 and documented == ladder


def test_semantics_has_the_headings_and_the_type_rule_markers():
    lines = SEMANTICS.split("\n")
    semantics, rules = lines.index("## Semantics"), lines.index("## Type rules")
    begin = lines.index("<!-- type-rules:begin -->")
    assert semantics < rules < begin < lines.index("<!-- type-rules:end -->")


def test_readme_shows_the_deadline_spec_whole():
    (listing,) = code_blocks_after(README, "`specs/deadline.spec`, whole:", 1)
    assert listing == (REPO / "specs" / "deadline.spec").read_text(encoding="utf-8")


def test_readme_shows_air3d_whole_and_its_real_hz_rejection(capsys, monkeypatch):
    listing, _run, _bench, shown = code_blocks_after(README, "`specs/air3d.spec`, whole:", 4)
    assert listing == (REPO / "specs" / "air3d.spec").read_text(encoding="utf-8")
    monkeypatch.chdir(REPO)
    command, *output = shown.rstrip("\n").split("\n")
    assert command == "$ pyspect check specs/air3d.spec --backend hz"
    assert main(command.split()[2:]) == 2
    assert capsys.readouterr().out.rstrip("\n").split("\n") == output
