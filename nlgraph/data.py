"""The project's data files (grammars/, corpus/), found whether nlgraph is installed (package
data `nlgraph.grammars`, `nlgraph.corpus`) or run straight from a source checkout."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent


def data_path(folder: str, name: str):
    """A Traversable for grammars/NAME or corpus/NAME."""
    try:
        return resources.files(f"nlgraph.{folder}").joinpath(name)
    except ModuleNotFoundError:
        return _CHECKOUT / folder / name


def read_data(folder: str, name: str) -> str:
    return data_path(folder, name).read_text(encoding="utf-8")
