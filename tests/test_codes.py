"""Every diagnostic code the package can emit is explained in the docs, and every code in the
verifier's table is one the verifier emits: the docs and the code cannot drift apart."""

import re

from conftest import ROOT


def _codes_in_code() -> set[str]:
    found = set()
    for path in (ROOT / "nlgraph").rglob("*.py"):
        found |= set(re.findall(r'"([EVWP]\d{3})"', path.read_text(encoding="utf-8")))
    return found


def test_every_code_is_documented():
    docs = " ".join(p.read_text(encoding="utf-8") for p in (ROOT / "docs").glob("*.md"))
    missing = sorted(c for c in _codes_in_code() if c not in docs)
    assert missing == []


def test_the_verifier_table_lists_only_codes_that_exist():
    table = set(re.findall(r"^\| (V\d{3}) \|", (ROOT / "docs" / "verify.md").read_text(encoding="utf-8"), re.M))
    verifier = {c for c in _codes_in_code() if c.startswith("V")}
    assert table == verifier
