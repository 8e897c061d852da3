"""YAML loading that remembers the line of every mapping, so data-file errors can name it, and
that refuses what a data file never needs but an attacker can use: aliases (the "billion laughs"
bomb expands a few lines into gigabytes), nesting deeper than MAX_DEPTH (PyYAML recurses), and
values its constructors cannot build (`!!float abc`)."""

from __future__ import annotations

import difflib
import re

import yaml
from yaml.composer import ComposerError

LINE = "__line__"
KEY_LINES = "__lines__"
MAX_DEPTH = 40


class LinedList(list):
    """A YAML sequence that knows the line of each of its items (`lines[k]`)."""

    lines: list[int]


def item_line(items, k: int, default: int) -> int:
    """The line of the k-th item of a loaded sequence, or `default` when it is not known."""
    lines = getattr(items, "lines", None)
    return lines[k] if lines is not None and k < len(lines) else default


def unknown_key(item: dict, known: tuple[str, ...]) -> tuple[object, str] | None:
    """The first key of a loaded mapping that is not one of `known` (the loader's line records
    aside), and the words an error adds for it: the known key it may be a misspelling of.
    Data files refuse such a key rather than drop it: a misspelt key would change what the file says."""
    for key in item:
        if key not in known and key not in (LINE, KEY_LINES):
            close = difflib.get_close_matches(str(key), known, n=1)
            return key, f": did you mean `{close[0]}`?" if close else ""
    return None


class YAMLFileError(yaml.YAMLError):
    """A data file YAML cannot or must not load; `problem_mark` locates it when known."""

    def __init__(self, message: str, mark=None):
        super().__init__(message)
        self.problem_mark = mark


class _LineLoader(yaml.SafeLoader):
    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise ComposerError(None, None, "aliases (*name) are not allowed in nlgraph data files", event.start_mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise ComposerError(None, None, f"nested more than {MAX_DEPTH} levels deep", self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _construct_mapping(loader, node):
    mapping = loader.construct_mapping(node, deep=True)
    mapping[LINE] = node.start_mark.line + 1
    mapping[KEY_LINES] = {getattr(key, "value", None): key.start_mark.line + 1 for key, _ in node.value}
    return mapping


def _construct_sequence(loader, node):
    items = LinedList(loader.construct_sequence(node, deep=True))
    items.lines = [item.start_mark.line + 1 for item in node.value]
    return items


# `1e3` is a number to a user (and to YAML 1.2); PyYAML's YAML 1.1 reads it as text unless written `1.0e+3`
_LineLoader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"),
                                  list("-+0123456789."))
_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


MAX_FILE_BYTES = 8 * 1024 * 1024  # a world or lexicon file (docs/limits.md)


def read_data_file(path) -> str:
    """A world or lexicon file's text, read with a cap (never a whole device such as /dev/zero).
    Raises OSError, UnicodeDecodeError, or YAMLFileError when it is too large."""
    with open(path, "rb") as handle:
        data = handle.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise YAMLFileError(f"the file is larger than {MAX_FILE_BYTES} bytes")
    return data.decode("utf-8")


def load_with_lines(text: str):
    """Parse YAML; every dict gets `__line__` (its first line) and `__lines__` (the line of each
    key). Raises yaml.YAMLError (with problem_mark) for anything it cannot load."""
    try:
        return yaml.load(text, Loader=_LineLoader)
    except yaml.YAMLError:
        raise
    except (ValueError, TypeError, AttributeError, OverflowError, RecursionError) as exc:
        # a constructor refused a value (`!!float abc`, `!!timestamp abc`, a 400-digit float)
        raise YAMLFileError(f"a value cannot be read ({exc.__class__.__name__})") from None


def load_trusted(text: str):
    """The project's own data files (the built-in lexicon, the macros): LibYAML's C loader where
    PyYAML has it (several times faster at every start), no line numbers needed."""
    return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def error_line(exc: yaml.YAMLError) -> int:
    mark = getattr(exc, "problem_mark", None)
    return mark.line + 1 if mark else 1
