"""The paraphrase corpus (corpus/paraphrases/): cases and their expected readings."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FOLDER = ROOT / "corpus" / "paraphrases"
GOLDEN = ROOT / "tests" / "golden" / "paraphrases"


def cases(path: Path) -> list[tuple[str, str]]:
    """(name, mission text) for every `=== name` section of a corpus file."""
    sections = re.split(r"^=== ", path.read_text(encoding="utf-8"), flags=re.M)[1:]
    return [(head.strip(), body) for head, _, body in (s.partition("\n") for s in sections)]


def golden_sections(path: Path) -> dict[str, str]:
    sections = re.split(r"^=== ", path.read_text(encoding="utf-8"), flags=re.M)[1:]
    return {head.strip(): body for head, _, body in (s.partition("\n") for s in sections)}
