"""YAML loading that remembers the line of every mapping, so data-file errors can name it."""

from __future__ import annotations

import yaml

LINE = "__line__"
KEY_LINES = "__lines__"


class _LineLoader(yaml.SafeLoader):
    pass


def _construct_mapping(loader, node):
    mapping = loader.construct_mapping(node, deep=True)
    mapping[LINE] = node.start_mark.line + 1
    mapping[KEY_LINES] = {getattr(key, "value", None): key.start_mark.line + 1 for key, _ in node.value}
    return mapping


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def load_with_lines(text: str):
    """Parse YAML; every dict gets `__line__` (its first line) and `__lines__` (the line of each
    key). Raises yaml.YAMLError (with problem_mark)."""
    return yaml.load(text, Loader=_LineLoader)


def error_line(exc: yaml.YAMLError) -> int:
    mark = getattr(exc, "problem_mark", None)
    return mark.line + 1 if mark else 1
