"""Mission text → paragraphs → sentences, each with its character span (nltk Punkt, offline)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from nltk.tokenize.punkt import PunktSentenceTokenizer

from nlgraph.diagnostics import Diagnostic, Source, Span, fail, warn
from nlgraph.grammar.numbers import number_word


@dataclass(frozen=True, slots=True)
class Sentence:
    text: str
    span: Span
    paragraph: int
    indent: int = 0  # the indentation of the sentence's line (a tab counts 4)
    wrapped: tuple[int, ...] = ()  # where a line of it starts that went on from the line before as wrapped prose
    body_below: bool = False  # a condition's line ends with a comma and lines indented under it follow

    @property
    def opens_block(self) -> bool:
        """Ends with a colon (or a comma, `body_below`): the lines indented under it are its body."""
        return self.body_below or self.text.rstrip().endswith(":")


_LINE = re.compile(r"[^\n]*\n?")
# "> turn left": a line quoted as Markdown and mail quote one (not "> 30 inches", a comparison wrapped onto its line)
_QUOTED = re.compile(r"^([ \t]*)>(?=[ \t]+(?:[A-Za-z*_`]|\d{1,3}[.)][ \t])|[ \t]*$)", re.MULTILINE)
_COMMENT = re.compile(r"#[^\n]*")
# "set the speed to 25. move forward", "wait 2 s. Turn left" (Punkt takes a letter and a full stop for
# an initial, "J. Smith", and went on: "wait 2.5 s. If you see the ball, stop" was `if C, wait 2.5 s`)
_NUMBER_STOP = re.compile(r"(?<=\d)(?:\s?[A-Za-z]{1,3})?\.(?=\s+[A-Za-z])")
_GLUED_STOP = re.compile(r"(?<=[a-z])\.(?=[A-Z][a-z])")  # "move forward 2 feet.Turn left": the space left out
_INNER_STOP = re.compile(r"[.!?]")  # a full stop (or ! ?) before a chunk's last character
_UNIT_AFTER_A_NUMBER = re.compile(r"[a-z]\.\s")
_SENTENCE_END = re.compile(r"[!?]|\.(?!\d)")  # a full stop, not a decimal point ("wait 2.5 s" has none)
# "stop!!", "**Stop.**", "\"Stop.\"": Punkt cuts what follows the full stop off as a sentence of its own
_EMPHASIS = re.compile(r"[.!*_\"'”’)]+")
# "1. move forward", "2) turn left", "(3) stop", "Step 3: stop", "a. stop", "(b) stop", "- stop", "* stop",
# and in bold as a chat writes them ("**Step 3:** stop", "**2.** turn left"): a list marker is not part of the step
# also "Step one:", "Step 2 -", "1 - stop", "1: stop", "1.) stop", "ii. stop" (a dash or colon after a number
# at a line's start is a list's, as editors and chats write them)
_STEP = (r"(?:\*\*|__)?(?i:step)\s+(?:(\d{1,3})|((?i:one|two|three|four|five|six|seven|eight|nine|ten)))"
         r"\s*(?:[.):]|[-–—](?=\s))(?:\*\*|__)?")
_LIST_MARKER = re.compile(rf"(?:{_STEP}|(?:\*\*|__)?(\d{{1,3}})(?:\.\)|[.)]|\s?[-–—:](?=\s))(?:\*\*|__)?|\((\d{{1,3}})\)"
                          r"|\(?[A-Za-z][.)]|(?i:[ivx]{2,4})[.)]|[-*•])\s+")
_STEP_MARKER = re.compile(rf"{_STEP}\s+")  # also after a full stop on its line ("… forward. Step 2: turn right.")


# "---", "***", "* * *": a Markdown rule between sections; "```", "```text", "~~~": a code fence
# around a mission pasted from a chat. Neither is a sentence.
_RULE_OR_FENCE = re.compile(r"\s*(?:([-*_=])(?:\s*\1){2,}|(?:```|~~~)[\w+-]*)\s*")
# what starts a comment in other languages: nlgraph would read the comment as instructions
_FOREIGN_COMMENT = re.compile(r"//|/\*|<!--|(?:^|(?<=\s))--+(?=\s|$)")
_FOREIGN_LINE_COMMENT = re.compile(r"\s*([;%])")
_NUMBERED_COMMENT = re.compile(r"\s*(#(\d{1,3})[.):]?)\s+[A-Za-z]")


def _step_number(marker: re.Match) -> tuple[int, int, int] | None:
    """A numbered step marker's number and where it is written in the match's string (`Step 2`,
    `Step two`, `2.`, `(2)`); None for a bullet or a letter."""
    for group in range(1, (marker.lastindex or 0) + 1):
        said = marker.group(group)
        if said:
            number = int(said) if said.isdigit() else int(number_word(said.lower()) or 0)
            return number, marker.start(group), marker.end(group)
    return None


@lru_cache(maxsize=1)
def _punkt() -> PunktSentenceTokenizer:
    # Untrained Punkt needs no downloaded data; the thesis's missions have no abbreviations.
    return PunktSentenceTokenizer()


# The lines a mission's header may hold, by key (as spelt, with a case or a separator of its own:
# `# World: maze2`, `# turning radius: 10`), and the comments that look like one but would be
# skipped as comments: without the colon (`# world maze2`), or naming a setting that is the run's.
_DIRECTIVES = {"world": r"world", "turning-radius": r"turning[-_ ]?radius"}
_DIRECTIVE = re.compile(rf"\s*#\s*({'|'.join(_DIRECTIVES.values())})(?:\s*(:)|\s*=\s*(\S.*?)\s*$|\s+(\S+)\s*$)", re.I)
_RUN_SETTINGS = {"seed": "`nlgraph run mission.txt --seed {}`", "seeds": "`nlgraph run mission.txt --seeds {}`",
                 "max-time": "`nlgraph run mission.txt --max-time {}`", "speed": "a sentence: `set the speed to {}`",
                 "radius": "the line `# turning-radius: {}`",
                 "rover": "the line `# turning-radius: N` (turns as arcs of N in) or none (turns in place)"}
_SETTING = re.compile(r"\s*#\s*(seeds?|max[-_ ]?time|speed|radius|rover)\s*[:=]\s*(\S.*?)\s*$", re.I)


def _header_lines(text: str):
    """(where the line starts, the line) for a mission file's first lines: comments, blank lines,
    rules and fences, up to its first instruction."""
    for offset, line, _comment in _lines(text):
        stripped = line.strip()
        if stripped and not stripped.startswith("#") and not _RULE_OR_FENCE.fullmatch(line):
            return
        yield offset, line


def header_directive(text: str, key: str) -> tuple[str, int] | None:
    """The value of a `# KEY: VALUE` comment among a mission file's first comment lines, and where
    the value starts in the text; None when there is none."""
    for offset, line in _header_lines(text):
        match = re.match(rf"\s*#\s*{_DIRECTIVES[key]}\s*:[ \t]*(.*?)\s*$", line, re.I)
        if match:
            return match.group(1), offset + match.start(1)
    return None


def header_look_alikes(source: Source) -> list[Diagnostic]:
    """E005 for a comment that reads as a `# world:` or `# turning-radius:` line but would be skipped
    as a comment (without its colon, after the first instruction, or a second one), and W110 for a header comment
    that names a setting of the run (`# seed: 3`): the mission would run in another world, on
    another rover or seed, unsaid."""
    found = []
    header = {offset for offset, _ in _header_lines(source.text)}
    read: set[str] = set()  # the keys whose line header_directive reads
    for line_start, raw, comment in _lines(source.text):
        after_instruction = comment > 0 and bool(raw[:comment].strip())  # `turn left  # world: maze2`
        offset, line = (line_start + comment, raw[comment:]) if after_instruction else (line_start, raw)
        directive, setting = _DIRECTIVE.match(line), _SETTING.match(line)
        if directive:
            key = "world" if directive.group(1).lower() == "world" else "turning-radius"
            span = source.span(offset + directive.start(1), offset + len(line.rstrip()))
            value = line[directive.end():].strip() if directive.group(2) else directive.group(3) or directive.group(4)
            if after_instruction:
                found.append(fail("E005", f"`# {key}:` after an instruction on its line is only a comment, and the "
                                  "run would not use it", span,
                                  f"put `# {key}: {value}` on a line of its own at the top of the file"))
            elif directive.group(2) and offset in header and key not in read:
                read.add(key)
            elif directive.group(2) and key in read:
                found.append(fail("E005", f"a second `# {key}:` line: the first one is read, and this one would be "
                                  "skipped as a comment", span, "keep one of the two lines"))
            elif offset not in header:
                found.append(fail("E005", f"`# {key}:` is read only among the mission's first lines, before its first "
                                  "instruction; here it is only a comment, and the run would not use it", span,
                                  "move the line to the top of the file, or reword the comment"))
            else:
                found.append(fail("E005", f"`{raw.strip()}` reads as the mission's `# {key}:` line, but without its "
                                  "colon it is only a comment, and the run would not use it", span,
                                  f"write `# {key}: {value}`, or reword the comment"))
        elif setting and offset in header:
            key = re.sub(r"[-_ ]", "-", setting.group(1).lower())
            span = source.span(offset + setting.start(1), offset + len(line.rstrip()))
            found.append(warn("W110", f"`# {setting.group(1)}:` is no line a mission's header sets: it is only a "
                              "comment, and the run does not use it", span,
                              f"give it as {_RUN_SETTINGS[key].format(setting.group(2))}"))
    return found


def world_directive(text: str) -> str | None:
    """The `# world: NAME` comment of a mission file, if it has one."""
    found = header_directive(text, "world")
    return found[0].split()[0] if found and found[0] else None


def unmarked(text: str) -> str:
    """The text with the list marker that starts each of its lines ("- ", "2. ") taken out, as a
    sentence's own text leaves it out (how `explain` shows a block written as a list)."""
    return "\n".join(_LIST_MARKER.sub("", line.lstrip(), count=1) if _LIST_MARKER.match(line.lstrip()) else line
                     for line in text.split("\n"))


def _lines(text: str):
    """(where the line starts, the line without its newline, where its `#` is or -1), line by line."""
    for match in _LINE.finditer(text):
        if match.start() == match.end():
            break
        raw = match.group().rstrip("\n")
        yield match.start(), raw, raw.find("#")


def trailing_comments(source: Source) -> list[Sentence]:
    """The comments that follow an instruction on its line (`move forward # then turn left`), as
    sentences of their own: the compiler warns when one reads as an instruction."""
    found = []
    for line_start, raw, comment in _lines(source.text):
        if comment <= 0 or not raw[:comment].strip():
            continue
        text = raw[comment + 1:]
        start = line_start + comment + 1 + (len(text) - len(text.lstrip()))
        end = line_start + len(raw.rstrip())
        if end > start:
            found.append(Sentence(source.text[start:end], source.span(start, end), 0, 0))
    return found


def foreign_comments(source: Source) -> list[Diagnostic]:
    """E227 for a comment written as another language writes one (`// turn left`, `-- turn left`,
    `/* … */`, `<!-- … -->`, a line starting with `;` or `%`): nlgraph would run what it says, or stop
    at a mark that is no word. A dash between words is written `—` or with a comma; a rule
    (`---`) is fine."""
    found = []
    for line_start, raw, comment in _lines(source.text):
        line = raw[:comment] if comment >= 0 else raw
        numbered = _NUMBERED_COMMENT.match(raw) if comment >= 0 and not line.strip() else None
        if numbered:  # "#1 move forward": a step numbered as a chat numbers it, which `#` makes a comment
            at = line_start + numbered.start(1)
            found.append(fail("E227", f"`{numbered.group(1)}` numbers a step, but `#` starts a comment: nlgraph "
                              "would skip the whole line", source.span(at, at + len(numbered.group(1))),
                              f"number the step as `{numbered.group(2)}.`; to keep the line a comment, put a space "
                              f"after `#` (`# {numbered.group(2)} …`)"))
            continue
        if _RULE_OR_FENCE.fullmatch(line):
            continue
        match = _FOREIGN_COMMENT.search(line) or _FOREIGN_LINE_COMMENT.match(line)
        if match is None:
            continue
        mark = match.group(1) if match.lastindex else match.group()
        at = line_start + (match.start(1) if match.lastindex else match.start())
        found.append(fail("E227", f"`{mark}` starts a comment in other languages, and nlgraph does not skip it: "
                          "what follows would be read as instructions", source.span(at, at + len(mark)),
                          "write a comment after `#` (`# then turn left`); to run the words, take out "
                          f"`{mark}`{' (a dash between words is `—` or a comma)' if mark.startswith('--') else ''}"))
    return found


def list_numbering(source: Source) -> list[Diagnostic]:
    """E218 where a numbered step comes after a step with a higher number (`2. turn left` then
    `1. move forward`): the steps run in the order written, which is not the order the numbers give.
    The same number again (Markdown's `1.` `1.` `1.`) or a number skipped keeps the written order."""
    found = []
    previous: tuple[int, str] | None = None  # the last step's number and its text
    for line_start, raw, comment in _lines(source.text):
        content = raw[:comment] if comment >= 0 else raw
        stripped = content.strip()
        if not stripped:
            continue  # a blank or comment line does not end a list
        first = len(raw) - len(raw.lstrip())
        marker = _LIST_MARKER.match(raw, first)
        numbered = _step_number(marker) if marker else None
        steps = []  # (its number, where it is written, where its marker starts, where its text starts)
        if marker is None or numbered is None:
            previous = None
        else:
            steps.append((numbered[0], numbered[1:], first, marker.end()))
        for inner in _STEP_MARKER.finditer(content):
            inner_number = _step_number(inner)
            if inner_number and content[:inner.start()].rstrip().endswith((".", "!", "?")):  # "… forward. Step 2: turn right."
                steps.append((inner_number[0], inner_number[1:], inner.start(), inner.end()))
        for k, (number, (at, end), _, text_start) in enumerate(steps):
            text = content[text_start:steps[k + 1][2] if k + 1 < len(steps) else len(content)].strip()
            if previous is not None and number < previous[0]:
                found.append(fail("E218", f"step {number} comes after step {previous[0]}: nlgraph runs the steps in "
                                          "the order they are written, not in the order of their numbers",
                                  source.span(line_start + at, line_start + end),
                                  f"renumber the steps, or move this one before step {previous[0]} (`{previous[1]}`)"))
            previous = (number, text)
    return found


# A line ending so goes on in the next: a comma (thesis table 6.4), or a word that leaves its clause
# unfinished ("…, get the left distance and\nmove the car forward": as two sentences the loop's
# body would end before the move)
_GOES_ON = re.compile(r"(?:and|or)\b(?!['’])", re.IGNORECASE)  # a line that starts so goes on with the one before
_CONTINUES = re.compile(r"(?:,|\b(?:and|or|but|then|if|unless|while|until|when|the|a|an|than|for|at|by|from|"
                        r"with))$", re.IGNORECASE)


def _heads_an_indented_body(group: str, lines, contents: list[str], k: int) -> bool:
    """A condition, `otherwise` or `repeat` alone on its line, ending with a comma, `then` or no
    mark, with lines indented under it: a block, as with a colon. "Until you see the ball,\n
    move forward 1 foot\n    turn right 5 degrees": read on from the comma, only the first line
    would be the loop's. After a comma it takes two lines or more, each a sentence of its own (one
    line under the comma is the sentence going on, as table 6.4 writes it). A `when` waits and
    opens no block."""
    head = _THEN_AT_THE_END.sub("", group.lstrip("-*> "))
    comma = head.endswith(",")
    if not _HEADS.match(head) or "," in head[:-1] or ":" in head or _SENTENCE_END.search(head):
        return False
    below = [j for j in range(k + 1, min(k + 3, len(lines))) if contents[j]][:2 if comma else 1]
    indented = [j for j in below if _indentation(lines[j][1]) > _indentation(lines[k][1])]
    if comma:
        return len(indented) == 2 and not _continued(contents[below[0]], contents[below[1]])
    return len(indented) == 1


def _indentation(raw: str) -> int:
    """The columns a line is indented by (a tab counts 4)."""
    return len(raw[:len(raw) - len(raw.lstrip())].expandtabs(4))


def _content(raw: str) -> str:
    return "" if _RULE_OR_FENCE.fullmatch(raw) else raw.strip()


def _continued(line: str, following: str, out_of_its_block: bool = False) -> bool:
    """Whether the sentence on this line says that it goes on in the next line (`following`, ""
    when that is blank, a comment or the end): after a comma or a word that leaves it unfinished,
    or before a line that starts with a comma, `and` or `or` ("…, get the left distance\nand move the
    car forward": as two sentences the move would come after the loop), unless that line is indented
    less (`out_of_its_block`: after a block's body, `and …` may as well come after the block). Prose
    wrapped at its width goes on too (`_wrapped`)."""
    return bool(_CONTINUES.search(line)) or following.startswith((",", ";")) \
        or not out_of_its_block and bool(_GOES_ON.match(following))


WRAPPED_LINES = 4  # lines after a wrap within which a wrapped sentence must reach its full stop


def _sentence_cased(group: str) -> bool:
    """Whether a sentence of the text starts with a capital: prose, where the thesis's lines have none."""
    starts = [0, *(m.end() for m in _SENTENCE_END.finditer(group))]
    return any(next((c for c in group[start:] if c.isalpha()), "").isupper() for start in starts)


def _wrapped(group: str, line: str, ahead: list[str], prose: bool = False, dedented: int | None = None) -> bool:
    """Prose wrapped at its width: a sentence of the line group, or of the paragraph before it
    (`prose`), starts with a capital,
    no mark at the line's end, and the next line in lower case or a number (no list item), that
    line or one of the few going on so after it with a full stop: "Move forward\nfor 2 seconds,
    then turn left." is one sentence (and "Now follow the maze\nwith the measurement value until
    you see the\norange ball."), where the thesis's way, a line each in lower case and no full
    stops, "for 2 seconds, turn left" is one of its own. A line indented less than this one
    (`ahead[dedented]`) ends the search: it is out of this line's block, so the lines of a body in
    the thesis's way under `Repeat 4 times:` stay their own before a `Stop.` after the block."""
    following = ahead[0]
    ends = [m.end() for m in _SENTENCE_END.finditer(group)]
    current = group[ends[-1]:] if ends else group
    capital = prose or _sentence_cased(group)
    shouted = _in_capitals(current)  # in capitals a capital starts no sentence: "MOVE FORWARD\nFOR 2 SECONDS, …"
    # after a number, "s. If …" is its unit, not a list item lettered s
    listed = _LIST_MARKER.match(following) and not (line[-1:].isdigit() and _UNIT_AFTER_A_NUMBER.match(following))
    if not (capital and not line.endswith((".", "!", "?", ":", ";")) and _runs_on(following, shouted) and not listed):
        return False
    for later in ahead[:WRAPPED_LINES if dedented is None else dedented]:
        if _SENTENCE_END.search(later) or later.endswith(";"):  # (a line's last `;` ends its sentence too)
            return True
        if not _runs_on(later, shouted) or _LIST_MARKER.match(later) or later.endswith(":"):
            return False
    return False


def _runs_on(line: str, shouted: bool) -> bool:
    """A line that can go on with a sentence wrapped before it: a number ("… while the forward
    distance is over\n18 inches, move forward."), or in lower case, or after a sentence in capitals
    in capitals (a line in lower case after one is another hand's, as a capital is in prose)."""
    if line[:1].isdigit():
        return True
    end = _SENTENCE_END.search(line)
    return _in_capitals(line[:end.start() if end else len(line)]) if shouted else line[:1].islower()


def _in_capitals(text: str) -> bool:
    """Written in capitals: two letters at least, so `I` or `A` alone on its line is a word, not shouting."""
    return sum(c.isalpha() for c in text) >= 2 and not any(c.islower() for c in text)


_JOINS_BACK = frozenset({"and", "then", "or", "but", "after", "next"})
_CONDITIONS = r"if|unless|while|until|when|whenever|once|as long as|as soon as"
_CONDITION_FIRST = re.compile(rf"(?:{_CONDITIONS})\b", re.I)
# what opens a block ("Twice,", "3 times" with no mark: a count said first)
_HEADS = re.compile(r"(?:if|unless|while|until|as long as|otherwise|else|repeat|twice|thrice|[\w-]+ times)\b", re.I)
_THEN_AT_THE_END = re.compile(r",?\s*\bthen$", re.I)  # "If there is a wall ahead then", "…, then"


def wrapped_conditions(found: list[Sentence], source: Source) -> list[Diagnostic]:
    """E219 for wrapped prose whose next line starts with a condition and goes on to its actions
    after a comma (`"Turn left…" then stop` / `until the ball appears, turn right 5 degrees.`): as
    one sentence the condition belongs to the line before (`stop until …`), as two it heads the
    actions after it, and both read. (`Move forward\nuntil the wall is 10 inches away.` has one
    reading: the second line alone would be no sentence; so has `…, and then stop.` after the
    condition, which joins the stop to it.)"""
    errors = []
    for sentence in found:
        end = sentence.span.end
        for at in sentence.wrapped:
            condition = _CONDITION_FIRST.match(source.text, at)
            line_end = source.text.find("\n", at)
            rest = source.text[at:end if line_end < 0 else min(end, line_end)]
            after_comma = rest.partition(",")[2].split()[:1]
            if condition is None or not after_comma or after_comma[0].lower() in _JOINS_BACK:
                continue  # "…, and then stop": the comma joins a clause to the condition's sentence
            before = source.text[sentence.span.start:at].rstrip()
            errors.append(fail("E219", f"`{condition.group()}` starts a line after `{before.splitlines()[-1].strip()}`, "
                               "which has no full stop: does the line go on from it, or start a sentence of its own?",
                               source.span(at, condition.end()), "end the line before with a full stop for a sentence "
                               "of its own, or put the two lines on one to go on"))
    return errors


# the tab widths editors show: where two lines' order of indentation differs between them, what is
# nested in what depends on the reader's editor (Python refuses the same, TabError)
_TAB_WIDTHS = (1, 2, 4, 8)


def mixed_indentation(found: list[Sentence], source: Source) -> list[Diagnostic]:
    """E228 for a line whose indentation, against an indented line above it in the same block,
    mixes tabs and spaces so that which is deeper (or whether they are level) depends on the tab
    width: `\tif D:` over `        turn left` is the `if`'s body at a tab of 8 and after it at 4."""
    errors: list[Diagnostic] = []
    if "\t" not in source.text:
        return errors  # spaces alone nest one way in every editor
    block: dict[str, int] = {}  # each indentation since the last unindented line: the first line with it
    last_line = 0
    for sentence in found:
        number = sentence.span.line
        line_start = sentence.span.start - (sentence.span.column - 1)
        line = source.text[line_start:sentence.span.start]
        leading = line[: len(line) - len(line.lstrip(" \t"))]
        if number == last_line:
            continue  # a second sentence on the line
        last_line = number
        if not leading:
            block = {}
            continue
        for other, above in block.items():
            depths = [(len(leading.expandtabs(width)), len(other.expandtabs(width))) for width in _TAB_WIDTHS]
            if len({(mine > theirs) - (mine < theirs) for mine, theirs in depths}) > 1:
                errors.append(fail("E228", f"this line's indentation mixes tabs and spaces against line {above}'s: "
                                   "whether it is nested under it, level with it or out of it depends on how wide "
                                   "the editor shows a tab", source.span(line_start, line_start + len(leading)),
                                   "indent every line of the block with spaces only, or with tabs only"))
                break
        block.setdefault(leading, number)
    return errors


def sentences(source: Source) -> list[Sentence]:
    """Split a mission into sentences.

    A line break ends a sentence unless the line ends with a comma (the thesis's tables write one
    instruction per line without full stops, and table 6.4 continues a sentence after a comma), or
    ends with a word no sentence ends with (`and`, `then`, `if`, `the`, …), or prose wrapped at its
    width goes on in the next line (`_continued`, `_wrapped`).
    Blank lines end paragraphs; a line ending in a colon opens a block of the lines indented under
    it (each sentence knows its line's indentation; a list item counts as indented one column, so
    items right under such a line are its block too); `#` starts a comment that runs to the end of its line, so a
    `#` line is skipped whole. A list marker at the start of a line ("1.", "2)", "-", "*") is not
    part of the step. Within a line group, Punkt finds the full stops that end sentences, so
    "2.5 seconds" stays whole.
    """
    # a comment blanked out where it stands, so one on a line the sentence goes on from is no part of it
    text = _COMMENT.sub(lambda comment: " " * len(comment.group()), source.text)
    if ">" in text:  # and a quoted line's `>`, so its indentation and its words are the line's own
        text = _QUOTED.sub(lambda quoted: quoted.group(1) + " ", text)
    # (start, end, paragraph, indent, wrapped, whether it heads a body indented under it)
    groups: list[tuple[int, int, int, int, tuple[int, ...], bool]] = []
    wraps: list[int] = []
    prose = False  # a sentence of the paragraph so far started with a capital
    paragraph = 0
    group_start: int | None = None
    group_end = 0
    group_indent = 0
    lines = [(start, raw[:comment] if comment >= 0 else raw, comment) for start, raw, comment in _lines(text)]
    contents = [_content(raw) for _, raw, _ in lines]
    for k, (line_start, raw, comment) in enumerate(lines):
        stripped = contents[k]
        if not stripped:
            if group_start is not None:
                groups.append((group_start, group_end, paragraph, group_indent, tuple(wraps), False))
                prose = prose or _sentence_cased(text[group_start:group_end])
                group_start, wraps = None, []
            if comment < 0:  # a blank line or a rule, not a comment line
                paragraph += 1
                prose = False
            continue
        content_start = line_start + (len(raw) - len(raw.lstrip()))
        marker = _LIST_MARKER.match(stripped)
        if marker and marker.end() < len(stripped):
            content_start += marker.end()
        content_end = line_start + len(raw.rstrip())
        if group_start is None:
            group_start = content_start
            # a list item ("- turn right", "2. turn right") sits one column in from its line: items
            # right under a line that ends with a colon are its block, as indented lines are
            group_indent = _indentation(raw) + (marker is not None)
        group_end = content_end
        ahead = contents[k + 1:k + 1 + WRAPPED_LINES] or [""]
        marked = stripped.endswith(",") or bool(_THEN_AT_THE_END.search(stripped))  # ("while C," / "if C then")
        if marked and _heads_an_indented_body(text[group_start:group_end], lines, contents, k):
            groups.append((group_start, group_end, paragraph, group_indent, tuple(wraps), True))
            group_start, wraps = None, []
            continue
        dedented = next((j for j, (_, later, _) in enumerate(lines[k + 1:k + 1 + WRAPPED_LINES])
                         if contents[k + 1 + j] and _indentation(later) < _indentation(raw)), None)
        if _continued(stripped, ahead[0], dedented == 0):
            continue
        if _wrapped(text[group_start:group_end], stripped, ahead, prose, dedented):
            next_start, next_raw, _ = lines[k + 1]
            wraps.append(next_start + len(next_raw) - len(next_raw.lstrip()))
            continue
        heads = _heads_an_indented_body(text[group_start:group_end], lines, contents, k)  # "while C" with no mark
        groups.append((group_start, group_end, paragraph, group_indent, tuple(wraps), heads))
        prose = prose or _sentence_cased(text[group_start:group_end])  # (sentence case so far in the paragraph)
        group_start, wraps = None, []
    if group_start is not None:
        groups.append((group_start, group_end, paragraph, group_indent, tuple(wraps), False))

    result = []
    tokenizer = _punkt()
    for start, end, par, indent, wrapped, heads in groups:
        chunk = text[start:end]
        if heads or not _INNER_STOP.search(chunk, 0, max(0, len(chunk) - 1)):  # one sentence: Punkt would agree
            result.append(Sentence(chunk, source.span(start, end), par, indent, wrapped, heads))
            continue
        for a, b in tokenizer.span_tokenize(chunk):
            # Punkt keeps "25. move" together (a number, then a lower-case word, looks like an
            # ordinal to it), "2 s. Turn" (an initial) and "feet.Turn"; in a mission that full stop ends the sentence
            cuts = sorted({a, b, *(a + m.end() for pattern in (_NUMBER_STOP, _GLUED_STOP)
                                   for m in pattern.finditer(chunk[a:b]))})
            for x, y in zip(cuts, cuts[1:], strict=False):
                piece = chunk[x:y].rstrip()
                lead = len(piece) - len(piece.lstrip())
                step = _STEP_MARKER.match(piece, lead) if x > 0 else None  # "… forward. Step 2: turn right."
                if step and step.end() < len(piece):
                    lead = step.end()
                if piece.strip() and not (result and _EMPHASIS.fullmatch(piece.strip())):
                    begin, finish = start + x + lead, start + x + len(piece)
                    result.append(Sentence(piece[lead:], source.span(begin, finish), par, indent,
                                           tuple(w for w in wrapped if begin < w < finish)))
    return result
