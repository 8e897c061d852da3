from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CORPUS = sorted((ROOT / "corpus").glob("*.txt"))


@pytest.fixture
def corpus_dir() -> Path:
    return ROOT / "corpus"
