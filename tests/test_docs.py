"""The docs cannot promise what the compiler does not do: every ```mission block in
docs/language.md compiles and verifies; every ```rejected block fails with the code on its first line."""

import re

import pytest

from nlgraph.compiler import compile_mission
from nlgraph.verify import verify_instructions

from conftest import ROOT

BLOCKS = re.findall(r"```(mission|rejected)\n(.*?)```", (ROOT / "docs" / "language.md").read_text(encoding="utf-8"),
                    flags=re.S)


def _errors(text):
    compiled = compile_mission(text, "docs.txt")
    found = list(compiled.diagnostics)
    if compiled.ok:
        found += verify_instructions(compiled.instructions, compiled.source)
    return [d for d in found if d.severity == "error"]


def test_the_page_has_examples():
    assert sum(kind == "mission" for kind, _ in BLOCKS) >= 10 and sum(kind == "rejected" for kind, _ in BLOCKS) >= 5


@pytest.mark.parametrize("kind,text", BLOCKS, ids=[t.strip().splitlines()[-1][:40] for _, t in BLOCKS])
def test_language_page_example(kind, text):
    if kind == "mission":
        assert _errors(text) == []
    else:
        code, _, mission = text.partition("\n")
        errors = _errors(mission)
        assert errors and errors[0].code == code.strip(), [e.code for e in errors]
