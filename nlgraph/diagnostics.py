"""The one diagnostics type every stage shares, and the one place it is rendered."""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field

from nlgraph.kinds import Severity

ERROR = Severity.ERROR
WARNING = Severity.WARNING


@dataclass(frozen=True, slots=True)
class Span:
    """Character offsets [start, end) into a source text, with 1-based line/column of both ends."""

    start: int
    end: int
    line: int = 1
    column: int = 1
    end_line: int = 1
    end_column: int = 1

    def to(self, other: Span) -> Span:
        """The span from this one's start to `other`'s end."""
        return Span(self.start, other.end, self.line, self.column, other.end_line, other.end_column)

    def to_json(self, text: str | None = None) -> dict:
        data: dict[str, int | str] = {
            "line": self.line,
            "column": self.column,
            "end_line": self.end_line,
            "end_column": self.end_column,
        }
        if text is not None:
            data["text"] = text[self.start : self.end]
        return data


NO_SPAN = Span(0, 0)


class Source:
    """A named text with a line index, so any stage can turn offsets into spans."""

    __slots__ = ("name", "text", "_line_starts")

    def __init__(self, name: str, text: str):
        self.name = name
        self.text = text
        self._line_starts = [0]
        for i, ch in enumerate(text):
            if ch == "\n":
                self._line_starts.append(i + 1)

    def position(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self._line_starts, offset) - 1
        return line + 1, offset - self._line_starts[line] + 1

    def span(self, start: int, end: int) -> Span:
        line, column = self.position(start)
        end_line, end_column = self.position(max(start, end))
        return Span(start, end, line, column, end_line, end_column)

    def line_text(self, line: int) -> str:
        start = self._line_starts[line - 1]
        end = self.text.find("\n", start)
        return self.text[start : end if end >= 0 else len(self.text)]


@dataclass(frozen=True, slots=True)
class Diagnostic:
    code: str
    severity: str
    message: str
    span: Span = NO_SPAN
    help: str | None = None
    notes: tuple[str, ...] = field(default=())
    file: str | None = None  # set when the problem is in another file (a lexicon, a world)

    def to_json(self) -> dict:
        data = {
            "code": self.code,
            "severity": self.severity,
            "message": self.message,
            **self.span.to_json(),
            "help": self.help,
        }
        if self.file is not None:
            data["file"] = self.file
        return data


class CompileError(Exception):
    """Raised by library calls; carries every diagnostic that made compiling impossible."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = diagnostics
        super().__init__("; ".join(d.message for d in diagnostics))


def fail(code: str, message: str, span: Span = NO_SPAN, help: str | None = None, file: str | None = None) -> Diagnostic:
    """An error diagnostic; `help` should say how to fix it."""
    return Diagnostic(code, ERROR, message, span, help, file=file)


def warn(code: str, message: str, span: Span = NO_SPAN, help: str | None = None) -> Diagnostic:
    return Diagnostic(code, WARNING, message, span, help)


def has_errors(diagnostics) -> bool:
    return any(d.severity == ERROR for d in diagnostics)


WINDOW = 120  # characters of a long line shown around the span
_CONTROL = {c: f"\\x{c:02x}" for c in list(range(0x20)) + [0x7f] if c not in (0x09, 0x0a)}
_CONTROL.update({c: f"\\u{c:04x}" for c in range(0x80, 0xa0)})
_HAS_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def printable(text: str) -> str:
    """Text safe for a terminal: control characters (escape sequences) written as escapes; tabs
    and line breaks kept."""
    return text.translate(_CONTROL) if _HAS_CONTROL.search(text) else text


_TAB = "    "


def _excerpt(line: str, column: int, width: int) -> tuple[str, int, int]:
    """(shown text, caret column, caret width): the line, or a window of it around the span."""
    if len(line) <= WINDOW:
        return line, column, width
    start = max(0, min(column - 1 - WINDOW // 3, len(line) - WINDOW))
    shown = line[start:start + WINDOW]
    prefix = "…" if start > 0 else ""
    suffix = "…" if start + WINDOW < len(line) else ""
    caret = column - start + len(prefix)
    return prefix + shown + suffix, caret, max(1, min(width, WINDOW - (column - 1 - start)))


def render(diagnostic: Diagnostic, source: Source | None) -> str:
    """rustc/ruff-style text: `path:line:col: severity[code]: message`, the line, a caret, help.
    Long lines are shown as a window around the span; control characters are escaped."""
    span = diagnostic.span
    if diagnostic.file is not None and (source is None or source.name != diagnostic.file):
        # a problem in another file (a lexicon, a world): named and located, but its lines are not
        # quoted, since that file may be anything a path was given for
        source = Source(diagnostic.file, "")
    name = source.name if source else "<input>"
    out = [f"{name}:{span.line}:{span.column}: {diagnostic.severity}[{diagnostic.code}]: {diagnostic.message}"]
    lines = len(source._line_starts) if source is not None else 0
    if source is not None and (source.text or diagnostic.file is None) and span is not NO_SPAN \
            and 1 <= span.line <= lines and span.column >= 1:
        text = source.line_text(span.line)
        if span.column <= len(text) + 1:
            width = (span.end_column - span.column) if span.end_line == span.line else len(text) - span.column + 1
            # a tab shows as four spaces, as rustc shows it: a terminal's own tab width would put the caret elsewhere
            before, inside = text[:span.column - 1], text[span.column - 1:span.column - 1 + width]
            column, width = len(before.replace("\t", _TAB)) + 1, len(inside.replace("\t", _TAB))
            shown, column, width = _excerpt(text.replace("\t", _TAB), column, max(1, width))
            gutter = str(span.line)
            pad = " " * len(gutter)
            out.append(f"{pad} |")
            out.append(f"{gutter} | {shown}")
            out.append(f"{pad} | {' ' * (column - 1)}{'^' * max(1, width)}")
    for note in diagnostic.notes:
        out.append(f"  = note: {note}")
    if diagnostic.help:
        out.append(f"  = help: {diagnostic.help}")
    return printable("\n".join(out))
