"""The key-term lexicon (thesis Appendix A) loaded from data files, with user extensions."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from functools import lru_cache
from pathlib import Path

import yaml

from nlgraph.data import read_data
from nlgraph.diagnostics import CompileError, Span, fail
from nlgraph.grammar.words import words_of
from nlgraph.yamlfile import KEY_LINES, LINE, error_line, load_trusted, load_with_lines, read_data_file, unknown_key

Meaning = tuple[tuple[str, str], ...]  # ((token type, value), ...); () = a word to skip


@dataclass(frozen=True, slots=True, eq=False)
class Lexicon:
    """The key terms, frozen once loaded: a compile never changes it (phrases a mission defines
    make a new, extended lexicon). Caches that depend on it live in a CompileContext."""

    phrases: Mapping[tuple[str, ...], Meaning]
    max_words: int
    words: frozenset[str]  # every word of a phrase with a meaning (what a typo may have meant)
    token_types: frozenset[str]
    # phrases by their first word, longest first, so matching tries only what can match
    by_first_word: Mapping[str, tuple[tuple[int, tuple[str, ...]], ...]]

    @classmethod
    def of(cls, phrases: dict[tuple[str, ...], Meaning], token_types: frozenset[str]) -> Lexicon:
        by_first: dict[str, list[tuple[int, tuple[str, ...]]]] = {}
        for phrase in phrases:
            by_first.setdefault(phrase[0], []).append((len(phrase), phrase))
        return cls(MappingProxyType(dict(phrases)), max((len(p) for p in phrases), default=1),
                   frozenset(w for p, m in phrases.items() if m for w in p), token_types,
                   MappingProxyType({k: tuple(sorted(v, reverse=True)) for k, v in by_first.items()}))

    def extended(self, phrases: dict[tuple[str, ...], Meaning]) -> Lexicon:
        """This lexicon plus `phrases` (for one compile: the phrases a mission defines)."""
        return Lexicon.of({**self.phrases, **phrases}, self.token_types)


@lru_cache(maxsize=1)
def _common_words() -> frozenset[str]:
    lines = read_data("grammars", "common_words.txt").splitlines()
    return frozenset(w.strip().lower() for w in lines if w.strip() and not w.startswith("#"))


def is_common_word(word: str) -> bool:
    """Whether `word` is a common English word (grammars/common_words.txt, read on first need:
    most compiles never correct a word). Such a word is never read as a key term it is close to."""
    return word.lower() in _common_words()


def close_words(word: str, lexicon: Lexicon) -> tuple[tuple[int, str], ...]:
    """(edit distance, lexicon word) pairs a misspelt `word` may have meant, closest first."""
    return _close_words(word, lexicon.words)


def _edit_distance(a: str, b: str, limit: int) -> int:
    """Optimal-string-alignment distance (transpositions count once), cut off above `limit`."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cost = 0 if ca == cb else 1
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                cur[j] = min(cur[j], prev2[j - 2] + 1)
        if min(cur) > limit:
            return limit + 1
        prev2, prev = prev, cur
    return prev[-1]


def _close_words(word: str, vocabulary: frozenset[str]) -> tuple[tuple[int, str], ...]:
    if len(word) < 4 or not word.isalpha():
        return ()
    limit = 1 if len(word) < 7 else 2
    found = []
    for candidate in vocabulary:
        if len(candidate) < 3 or not candidate.isalpha():
            continue
        d = _edit_distance(word, candidate, limit)
        if d <= limit:
            found.append((d, candidate))
    return tuple(sorted(found))


def _verb_forms(word: str) -> set[str]:
    forms = {word}
    if word.endswith("e") and not word.endswith("ee"):
        forms |= {word + "s", word[:-1] + "ing", word + "d"}
    elif word.endswith(("s", "sh", "ch", "x", "o")):
        forms |= {word + "es", word + "ing", word + "ed"}
    elif word.endswith("y") and len(word) > 2 and word[-2] not in "aeiou":
        forms |= {word[:-1] + "ies", word + "ing", word[:-1] + "ied"}
    else:
        forms |= {word + "s", word + "ing", word + "ed"}
        if len(word) >= 3 and word[-1] in "bdgklmnprt" and word[-2] in "aeiou" and word[-3] not in "aeiou":
            forms |= {word + word[-1] + "ing", word + word[-1] + "ed"}
    irregular = {"go": {"goes", "went", "gone"}, "drive": {"drove", "driven"}, "get": {"got", "getting"},
                 "set": {"setting"}, "spin": {"spun", "spinning"}, "swing": {"swung"},
                 "see": {"saw", "seen"}, "hit": {"hitting"}, "read": set(), "take": {"took", "taken"},
                 "make": {"made"}, "find": {"found"}}
    forms |= irregular.get(word, set())
    return forms


def _inflect(phrase: str, kind: str | None) -> set[str]:
    if not kind:
        return {phrase}
    words = phrase.split()
    if kind == "verb":
        return {" ".join([form] + words[1:]) for form in _verb_forms(words[0])}
    last = words[-1]
    plural = last + ("es" if last.endswith(("s", "x", "ch", "sh")) else "s")
    return {phrase, " ".join(words[:-1] + [plural])}


_ENTRY_KEYS = ("token", "tokens", "value", "values", "inflect", "scale", "category", "name")
# the tokens whose value the compiler reads as a number, and an entry that gives one
_NUMERIC_TOKENS = {"NUMBER": "write e.g. `- {token: NUMBER, value: 12, values: [dozen]}`",
                   "COUNT": "write e.g. `- {token: COUNT, value: 4, values: [four times over]}`",
                   "PACE": "write the percent of top speed, e.g. `- {token: PACE, value: 40, values: [briskly]}`"}


def _is_number(value) -> bool:
    """A value a NUMBER term can carry: the compiler reads it with float()."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        return False
    try:
        return math.isfinite(float(value))
    except ValueError:
        return False


def _split_phrase(phrase: str) -> tuple[str, ...]:
    return tuple(w for w, _, _ in words_of(phrase.lower()))


REFUSED_HELP = "a lexicon refuses this word: say it another way (docs/lexicon.md)"  # a REFUSED entry with no value


def _entry_error(path: str, line: int, message: str, help: str) -> CompileError:
    return CompileError([fail("E001", message, Span(0, 0, line, 1, line, 1), help, file=path)])


def _add_file(phrases: dict, text: str, path: str, token_types: frozenset[str] | None) -> None:
    try:
        data = load_with_lines(text)
    except yaml.YAMLError as exc:
        raise _entry_error(path, error_line(exc), f"not valid YAML ({exc.__class__.__name__})",
                           "check the indentation and quoting of this line") from None
    _add_data(phrases, data, path, token_types)


def _add_data(phrases: dict, data, path: str, token_types: frozenset[str] | None) -> None:
    """The phrases of one lexicon file's data, added to `phrases` (later files override)."""
    if not isinstance(data, dict):
        raise _entry_error(path, 1, "a lexicon file must be a mapping with `terms:` and/or `filler:`",
                           "start the file with `terms:` followed by a list of entries")
    unknown = unknown_key(data, ("terms", "filler", "ignore"))
    if unknown:
        key, hint = unknown
        raise _entry_error(path, data.get(KEY_LINES, {}).get(key, 1), f"a lexicon file has only `terms:` and "
                           f"`filler:` at its top level, not {key!r}{hint}",
                           "remove the other keys, or check that this is a lexicon file")
    for key in ("terms", "filler", "ignore"):
        if not isinstance(data.get(key) or [], list):
            raise _entry_error(path, data.get(KEY_LINES, {}).get(key, 1), f"`{key}` must be a list",
                               f"write `{key}:` followed by `- …` lines")
    for entry in data.get("terms") or []:
        line = entry.get(LINE, 1) if isinstance(entry, dict) else 1
        if not isinstance(entry, dict) or not isinstance(entry.get("values"), list):
            raise _entry_error(path, line, "each term needs `values: [phrase, ...]`",
                               "write e.g. `- {token: MOVE, values: [scoot]}`")
        stray = unknown_key(entry, _ENTRY_KEYS)
        if stray:  # never dropped: `inflcet: verb` would leave out `scooting`, with no word of why
            stray_key, hint = stray
            raise _entry_error(path, entry.get(KEY_LINES, {}).get(stray_key, line), f"a term has no key {stray_key!r}{hint}",
                               "its keys are " + ", ".join(f"`{k}`" for k in _ENTRY_KEYS))
        if entry.get("inflect") not in (None, "verb", "noun"):
            raise _entry_error(path, line, f"`inflect` is `verb` or `noun`, not {entry['inflect']!r}",
                               "write `inflect: verb` (moves, moving, moved) or `inflect: noun` (plurals)")
        tokens = entry.get("tokens") or ([entry["token"]] if "token" in entry else None)
        if isinstance(tokens, str) or not all(isinstance(t, str) for t in tokens or []):
            raise _entry_error(path, line, "`tokens` must be a list of token names",
                               "write e.g. `tokens: [CAN, NOT]`")
        if not tokens:
            raise _entry_error(path, line, "term has no `token:`", "name the grammar terminal, e.g. `token: MOVE`")
        known = token_types if token_types is not None else None
        for token in tokens:
            if known is not None and token not in known:
                raise _entry_error(path, line, f"unknown token `{token}`",
                                   "use one of: " + ", ".join(sorted(known)))
        numeric = next((t for t in tokens if t in _NUMERIC_TOKENS), None)
        if numeric is not None and not _is_number(entry.get("value")):
            raise _entry_error(path, line, f"a `{numeric}` term needs a number as its `value`, not "
                               f"{entry.get('value')!r}", _NUMERIC_TOKENS[numeric])
        scale = entry.get("scale", 1)
        if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not 0 < scale < 1e6:
            raise _entry_error(path, line, f"`scale` must be a positive number, not {scale!r}",
                               "write e.g. `scale: 12` for feet (12 inches each)")
        for phrase in entry["values"]:
            if not isinstance(phrase, str):
                raise _entry_error(path, line, f"a value was read as {phrase!r}, not as text (YAML reads bare "
                                   "yes/no/on/off as true/false and bare digits as numbers)",
                                   'quote such words: write "no" rather than no')
            for form in _inflect(phrase, entry.get("inflect")):
                words = _split_phrase(form)
                if not words:
                    continue
                value = str(entry.get("value", REFUSED_HELP if "REFUSED" in tokens else phrase))
                if scale != 1:
                    value = f"{value}*{scale!r}"
                phrases[words] = tuple((t, value) for t in tokens)
    # `ignore:` is the old name of `filler:`
    for phrase in (data.get("filler") or []) + (data.get("ignore") or []):
        if not isinstance(phrase, str):
            raise _entry_error(path, 1, f"the filler word {phrase!r} is not text", "quote it in the `filler:` list")
        words = _split_phrase(phrase)
        if words and words not in phrases:
            phrases[words] = ()


def load_lexicon(extra_paths: tuple[str, ...] = ()) -> Lexicon:
    """The built-in lexicon plus user files (later files override earlier phrases). Kept while
    the files are unchanged: an edited lexicon file is read again."""
    stamps: list[tuple[str, int | None, int | None]] = []
    for path in extra_paths:
        try:
            info = Path(path).stat()
            stamps.append((path, info.st_mtime_ns, info.st_size))
        except OSError:
            stamps.append((path, None, None))  # reported by the load itself
    return _load_lexicon(tuple(stamps))


@lru_cache(maxsize=8)
def _load_lexicon(stamped_paths: tuple[tuple[str, int | None, int | None], ...]) -> Lexicon:
    extra_paths = [path for path, _, _ in stamped_paths]
    phrases: dict[tuple[str, ...], Meaning] = {}
    base = read_data("grammars", "lexicon.yaml")
    _add_data(phrases, load_trusted(base), "lexicon.yaml", None)
    builtin_types = frozenset(t for meaning in phrases.values() for t, _ in meaning)
    for path in extra_paths:
        try:
            text = read_data_file(path)
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            raise _entry_error(path, 1, f"cannot read lexicon file ({exc.__class__.__name__})",
                               "check the path given to --lexicon or NLGRAPH_LEXICON") from None
        _add_file(phrases, text, path, builtin_types | {"NUMBER"})
    return Lexicon.of(phrases, builtin_types)
