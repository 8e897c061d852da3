"""The one word splitter shared by the lexicon and the key-term matcher."""

from __future__ import annotations

import re

# a number with thousands separators or a fraction, a plain number, a word (with an apostrophe
# or hyphens inside), or any other single character but Markdown's emphasis marks (`**stop**`,
# `the _left_ distance`), which are no words: a phrase reads through them
_WORD = re.compile(r"\d{1,3}(?:,\d{3})+(?:\.\d+)?(?![\d,])|\d+/\d+|-?\d+(?:\.\d+)?|\.\d+"
                   r"|[A-Za-z]+(?:['’][A-Za-z]+)?(?:-[A-Za-z]+)*|[^\sA-Za-z\d*_]")


def words_of(text: str) -> list[tuple[str, int, int]]:
    """Lower-cased words, numbers and punctuation of `text`, with offsets."""
    return [(m.group().lower().replace("’", "'"), m.start(), m.end()) for m in _WORD.finditer(text)]
