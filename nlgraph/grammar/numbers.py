"""Numbers as people write them in a mission: digits (`2.5`, `1,000`, `1/2`, `1 1/2`, `2½`) and words
(`thirty-five`, `one hundred and twenty`, `two point five`, `two and a half`)."""

from __future__ import annotations

import re

FRACTIONS = {"half": 0.5, "quarter": 0.25}  # of one: "half a second", "two and a half", "a quarter of a turn"
_UNITS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
          "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13,
          "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18,
          "nineteen": 19, **FRACTIONS}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fourty": 40, "fifty": 50, "sixty": 60,
         "seventy": 70, "eighty": 80, "ninety": 90}


# a fraction written as one character ("½ foot", "2½ feet")
VULGAR_FRACTIONS = {"½": 1 / 2, "⅓": 1 / 3, "⅔": 2 / 3, "¼": 1 / 4, "¾": 3 / 4, "⅕": 1 / 5, "⅖": 2 / 5, "⅗": 3 / 5,
                    "⅘": 4 / 5, "⅙": 1 / 6, "⅚": 5 / 6, "⅛": 1 / 8, "⅜": 3 / 8, "⅝": 5 / 8, "⅞": 7 / 8}
# words that may begin a number ("thirty-five" too: its first part is a tens word)
NUMBER_WORDS = frozenset(VULGAR_FRACTIONS) | frozenset(_UNITS) | frozenset(_TENS) | \
    frozenset(f"{t}-{u}" for t in _TENS for u in _UNITS)


# the words of one digit, for decimals in words ("ten point five", "two point oh five")
_DIGIT_WORDS = {name: str(value) for name, value in _UNITS.items() if value in range(10)} | {"oh": "0"}


def number_word(word: str) -> float | None:
    """The value of one number word (`seven`, `thirty`, `thirty-five`), else None."""
    parts = word.split("-")
    if len(parts) == 2 and parts[0] in _TENS and parts[1] in _UNITS:
        return _TENS[parts[0]] + _UNITS[parts[1]]
    if word in _UNITS:
        return _UNITS[word]
    if word in _TENS:
        return _TENS[word]
    return None


def read_number(words, i) -> tuple[float, int] | None:
    """A number written as digits or words ("thirty five", "one hundred and twenty") at words[i],
    or with a fraction written as one character ("2½", "½")."""
    word = words[i][0]
    if word in VULGAR_FRACTIONS:
        return VULGAR_FRACTIONS[word], i + 1
    if word[0].isdigit() or (word[0] in "-." and len(word) > 1):
        try:
            if "/" in word:
                top, bottom = word.split("/")
                value = float(top) / float(bottom) if float(bottom) else None
                if value is None:
                    return None
            else:
                value = float(word.replace(",", ""))
        except ValueError:  # a digit-like symbol such as "²"
            return None
        j = i + 1
        if "/" not in word and value.is_integer() and j < len(words) and re.fullmatch(r"\d+/[1-9]\d*", words[j][0]):
            top, bottom = words[j][0].split("/")  # "1 1/2 feet"
            value, j = value + int(top) / int(bottom), j + 1
        elif "/" not in word and value.is_integer() and j < len(words) and words[j][0] in VULGAR_FRACTIONS:
            value, j = value + VULGAR_FRACTIONS[words[j][0]], j + 1  # "2½ feet"
        return _and_a_half(words, value, j)
    if word == "a" and i + 1 < len(words) and words[i + 1][0] == "hundred":
        value, j = 1.0, i + 1  # "a hundred and eighty degrees"
    elif word not in _UNITS and word not in _TENS and "-" not in word:
        return None
    else:
        value = number_word(word)
        if value is None:
            return None
        j = i + 1
    if j < len(words) and words[j][0] == "hundred":
        value *= 100
        j += 1
        if j + 1 < len(words) and words[j][0] == "and" and number_word(words[j + 1][0]) is not None:
            j += 1
    if value >= 20 and value % 10 == 0 and j < len(words):
        unit = number_word(words[j][0])
        if unit is not None and 0 < unit < 10:
            value += unit
            j += 1
    if value >= 100 and j < len(words):
        rest = number_word(words[j][0])
        if rest is not None and rest < 100:
            value += rest
            j += 1
            if rest >= 20 and j < len(words):
                unit = number_word(words[j][0])
                if unit is not None and 0 < unit < 10:
                    value += unit
                    j += 1
    if j + 1 < len(words) and words[j][0] == "point" and re.fullmatch(r"\d+", words[j + 1][0]):
        value += float("0." + words[j + 1][0])
        j += 2
    elif j + 1 < len(words) and words[j][0] == "point" and _DIGIT_WORDS.get(words[j + 1][0]) is not None:
        digits = ""  # "ten point five", "two point two five"
        j += 1
        while j < len(words) and _DIGIT_WORDS.get(words[j][0]) is not None:
            digits += _DIGIT_WORDS[words[j][0]]
            j += 1
        value += float("0." + digits)
    return _and_a_half(words, float(value), j)


def _and_a_half(words, value: float, j: int) -> tuple[float, int]:
    """"two and a half", "1 and a quarter"."""
    if j + 2 < len(words) and words[j][0] == "and" and words[j + 1][0] in ("a", "one"):
        fraction = FRACTIONS.get(words[j + 2][0])
        if fraction is not None:
            return value + fraction, j + 3
    return value, j
