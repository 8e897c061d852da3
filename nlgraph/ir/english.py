"""IR → English: the inverse of the front end, used to explain programs and to test the compiler
by round trips (generate IR, write it as English with random synonyms, compile, compare).

`choose(options)` picks one phrasing; the default takes the first (the plainest)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from nlgraph.grammar.lexicon import Lexicon
from nlgraph.grammar.terms import ACTION_STARTS, REFUSED, in_ing
from nlgraph.ir import nodes as ir

Choose = Callable[[Sequence[str]], str]

OPS = {"less": ["less than"], "greater": ["greater than"], "equal": ["equal to"],
       "less_equal": ["at most"], "greater_equal": ["at least"]}
UNITS = {"in": "INCHES", "s": "SECONDS", "deg": "DEGREES", "percent": "PERCENT"}


def writable(c: ir.Condition) -> bool:
    """English without brackets cannot put an `or` inside an `and`."""
    if isinstance(c, ir.AllOf):
        return not any(isinstance(t, ir.AnyOf) for t in c.terms) and all(writable(t) for t in c.terms)
    if isinstance(c, ir.AnyOf):
        return all(writable(t) for t in c.terms)
    return True


def _first(options: Sequence[str]) -> str:
    return options[0]


class Writer:
    def __init__(self, lexicon: Lexicon, choose: Choose = _first):
        self.choose = choose
        self.words: dict[tuple[str, str | None], list[str]] = {}
        self.refused = {phrase for phrase, meaning in lexicon.phrases.items() if meaning and meaning[0][0] == REFUSED}
        for phrase, meaning in sorted(lexicon.phrases.items()):
            if meaning[:1] and meaning[0][0] in ACTION_STARTS and in_ing(phrase[0]):
                continue  # ("move forward, turning left" is refused: it may say how the rover moves forward)
            if len(meaning) == 1:
                token, value = meaning[0]
                self.words.setdefault((token, None), []).append(" ".join(phrase))
                self.words.setdefault((token, value), []).append(" ".join(phrase))

    def word(self, token: str, value: str | None = None, plain: str | None = None, context_free: bool = False,
             following: str = "") -> str:
        options = self.words.get((token, value)) or self.words[(token, None)]
        if following:  # "spin" is a turn, but "spin around" is refused (half a turn or a whole one?)
            options = [o for o in options if not self._refused_with(o, following)] or options
        if context_free:  # "get the distance to the wall" is the side a pan just faced, in a sentence with one
            options = [o for o in options if not o.startswith(("distance to ", "distance from "))] or options
        if plain is not None:
            options = [plain] + [o for o in options if o != plain]
        return self.choose(options)

    def _refused_with(self, option: str, following: str) -> bool:
        words = tuple(f"{option} {following}".split())
        return any(words[:n] in self.refused for n in range(len(option.split()) + 1, len(words) + 1))

    def unit(self, unit: str) -> str:
        """A word for an internal unit itself (never one that scales it, such as `feet`)."""
        return self.word(UNITS[unit], unit)

    # ---- values
    def number(self, value: float) -> str:
        return f"{value:g}"

    def value(self, value: ir.Value) -> str:
        if isinstance(value, ir.Var):
            return "the " + self.word("VAR", value.name, value.name.replace("_", " "))
        unit = f" {self.unit(value.unit)}" if value.unit else ""
        return self.number(value.value) + unit

    # ---- conditions
    def condition(self, c: ir.Condition) -> str:
        if isinstance(c, ir.AnyOf):  # `and` binds tighter, so an AllOf inside needs no brackets
            return " or ".join(self.condition(t) for t in c.terms)
        if isinstance(c, ir.AllOf):
            if any(isinstance(t, ir.AnyOf) for t in c.terms):
                raise ValueError("English has no brackets: an `or` inside an `and` cannot be written")
            return " and ".join(self.condition(t) for t in c.terms)
        if isinstance(c, ir.Compare):
            if c.op == "not_equal":
                return f"the {self.word('VAR', c.left.name, c.left.name.replace('_', ' '))} is not equal to {self.value(c.right)}"
            op = self.choose(OPS[c.op])
            return f"the {self.word('VAR', c.left.name, c.left.name.replace('_', ' '))} is {op} {self.value(c.right)}"
        if isinstance(c, ir.BallSeen):
            subject = self.choose(["the camera", "the car"])
            verb = self.choose(["can see", "sees", "detects"]) if c.seen else self.choose(["can not see", "cannot see", "does not see"])
            return f"{subject} {verb} the {self.word('BALL', None, 'orange ball')}"
        args = dict(c.args)
        if c.name == "can_turn":
            can = "can not" if c.negated else "can"
            return f"the {self.word('CAR', None, 'car')} {can} turn {args['direction']}"
        if c.name == "hit":
            where = "behind" if args.get("direction") == "backward" else "ahead"  # said: a backward drive changes none
            return f"the car {'does not hit' if c.negated else 'hits'} the wall {where}"
        if c.name == "exists":
            no = "no " if c.negated else ""
            return f"there is {no}wall {args['direction']}"
        raise ValueError(c.name)

    def speed(self, a) -> str:
        speed = getattr(a, "speed", None)
        if speed is None:
            return ""
        words = {25.0: ["slowly", "at low speed"], 50.0: ["at half speed"], 100.0: ["quickly", "at full speed"]}
        return " " + self.choose(words.get(speed, []) + [f"at {self.number(speed)} percent"])

    def distance(self, inches: float) -> str:
        if inches % 12 == 0:
            feet = inches / 12
            return self.choose([f"{self.number(inches)} {self.unit('in')}",
                                f"{self.number(feet)} {'foot' if feet == 1 else 'feet'}"])
        return f"{self.number(inches)} {self.unit('in')}"

    # ---- actions
    def action(self, a: ir.Action) -> str:
        return self._action(a) + self.speed(a)

    def _action(self, a: ir.Action) -> str:
        if isinstance(a, ir.UsePhrase):
            return a.name
        if isinstance(a, ir.Move):
            # `behind` is a place after a motion; `back` after a turn around is E208 (reverse, or the way it came?)
            way = [w for w in self.words[(a.direction.upper(), None)] if not w.startswith("behind") and w != "back"]
            text = f"{self.word('MOVE', None, 'move')} {self.choose(way)}"
            if a.seconds is not None:
                text += f" for {self.number(a.seconds)} {self.unit('s')}"
            if a.inches is not None:
                text += f" {self.distance(a.inches)}"
            return text
        if isinstance(a, ir.Turn):
            subject = self.choose(["", "the car "])
            direction = f"{subject}{self.word(a.direction.upper())}"
            text = f"{self.word('TURN', None, 'turn', following=direction)} {direction}"
            if a.degrees is not None and not (a.direction == "around" and a.degrees == 180):
                text += f" {self.number(a.degrees)} {self.unit('deg')}"
            if a.seconds is not None:
                text += f" for {self.number(a.seconds)} {self.unit('s')}"
            return text
        if isinstance(a, ir.Veer):
            text = f"{self.word('VEER', None, 'veer')} {a.direction}"
            return text + (f" for {self.number(a.seconds)} {self.unit('s')}" if a.seconds is not None else "")
        if isinstance(a, ir.Pan):
            to = self.choose(["", "to the "])
            return f"{self.word('PAN', None, 'pan')} the camera {to}{a.direction}"
        if isinstance(a, ir.Stop):
            text = self.word("STOP", None, "stop")
            return text + (f" for {self.number(a.seconds)} {self.unit('s')}" if a.seconds is not None else "")
        if isinstance(a, ir.Wait):
            return f"{self.word('WAIT', None, 'wait')} for {self.number(a.seconds)} {self.unit('s')}"
        if isinstance(a, ir.Get):
            name = self.word('VAR', a.var.name, a.var.name.replace('_', ' '), context_free=True)
            return f"{self.word('GET', None, 'get')} the {name}"
        if isinstance(a, ir.SetVar):
            return f"{self.word('SET', None, 'set')} the {self.word('VAR', a.var.name, a.var.name.replace('_', ' '))} to {self.value(a.value)}"
        if isinstance(a, ir.MacroAction):
            using = f" using {self.value(a.setpoint)}" if a.setpoint is not None else ""
            if a.name == "avoid":
                return "avoid the wall"
            if a.name == "follow_wall":
                return f"{self.word('FOLLOW', None, 'follow')} the {dict(a.args)['side']} wall{using}"
            if dict(a.args).get("side") == "right":
                return f"{self.word('FOLLOW', None, 'follow')} the right-hand rule{using}"
            return f"{self.word('FOLLOW', None, 'follow')} the maze{using}"
        raise TypeError(type(a).__name__)

    def wait_while(self, s: ir.WaitWhile) -> str:
        until = self.condition(ir.negate(s.condition))
        if s.within is None:
            return f"{self.word('WAIT', None, 'wait')} until {until}"  # (`when C` after a bare turn turns until C)
        return f"{self.word('WAIT', None, 'wait')} {self.number(s.within)} {self.unit('s')} or until {until}"

    def timed_follow(self, s: ir.Loop) -> str:
        """A loop `within` a time: English has it only as `follow … for N seconds or until C`, which
        reads back as the loop and a stop after it."""
        if s.within is None or len(s.body) != 1 or not isinstance(s.body[0], ir.MacroAction) or s.prelude:
            raise ValueError("a loop bounded by a time is written only as a follow's `for N seconds or until C`")
        return (f"{self.action(s.body[0])} for {self.number(s.within)} {self.unit('s')} or until "
                f"{self.condition(ir.negate(s.condition))}")

    # ---- statements
    def inline(self, statements) -> str:
        """Statements as one comma-separated list (a conditional may only come last)."""
        parts = []
        for s in statements:
            if isinstance(s, ir.If):
                parts.append(", ".join(self.branch(b, k) for k, b in enumerate(s.branches)))
            elif isinstance(s, ir.Loop) and s.within is not None:
                parts.append(self.timed_follow(s))
            elif isinstance(s, ir.Loop):
                parts.append(f"while {self.condition(s.condition)}, {self.inline(s.body)}")
            elif isinstance(s, ir.Repeat):
                parts.append(self.repeat(s))
            elif isinstance(s, ir.Timed):
                parts.append(f"for {self.number(s.seconds)} {self.unit('s')}, {self.inline(s.body)}")
            elif isinstance(s, ir.WaitWhile):
                parts.append(self.wait_while(s))
            else:
                parts.append(self.action(s))
        return ", ".join(parts)

    def repeat(self, s: ir.Repeat) -> str:
        times = {2: ["twice", "2 times", "two times"], 3: ["3 times", "three times", "thrice"]}.get(
            s.count, [f"{s.count} times"])
        count = self.choose(times)
        if len(s.body) == 1 and ir.is_action(s.body[0]):
            return self.choose([f"{self.action(s.body[0])} {count}", f"repeat {count}, {self.inline(s.body)}"])
        return f"repeat {self.choose(times[1:] or times)}, {self.inline(s.body)}"

    def block_head(self, s) -> str:
        """The line that opens a loop, repetition, timed loop or phrase definition."""
        if isinstance(s, ir.Loop):
            return f"while {self.condition(s.condition)}"
        if isinstance(s, ir.Repeat):
            return f"repeat {s.count} times"
        if isinstance(s, ir.Timed):
            return f"for {self.number(s.seconds)} {self.unit('s')}"
        return f"to {s.name}"

    def block(self, statements, depth: int = 0) -> list[str]:
        """Statements as lines, a body indented under each line that ends with a colon (any
        nesting, not only the tail of a sentence)."""
        pad = "    " * depth
        lines = []
        for s in statements:
            if isinstance(s, ir.If):
                for k, b in enumerate(s.branches):
                    head = "otherwise" if b.condition is None else \
                        f"{'if' if k == 0 else 'otherwise if'} {self.condition(b.condition)}"
                    lines.append(f"{pad}{head}:")
                    lines.extend(self.block(b.body, depth + 1))
            elif isinstance(s, ir.Loop) and s.within is not None:
                lines.append(pad + self.timed_follow(s))
            elif isinstance(s, (ir.Loop, ir.Repeat, ir.Timed, ir.Define)):
                lines.append(f"{pad}{self.block_head(s)}:")
                lines.extend(self.block(s.body, depth + 1))
            elif isinstance(s, ir.WaitWhile):
                lines.append(pad + self.wait_while(s))
            else:
                lines.append(pad + self.action(s))
        return lines

    def branch(self, branch: ir.Branch, k: int) -> str:
        if branch.condition is None:
            return f"otherwise, {self.inline(branch.body)}"
        head = "if" if k == 0 else "otherwise if"
        first = branch.body[0]
        if k == 0 and len(branch.body) == 1 and ir.is_action(first):
            action = self.action(first)
            forms = [f"if {self.condition(branch.condition)}, {action}", f"{action} if {self.condition(branch.condition)}"]
            opposite = ir.negate(branch.condition)
            if writable(opposite):
                forms += [f"{action} unless {self.condition(opposite)}", f"unless {self.condition(opposite)}, {action}"]
            return self.choose(forms)
        return f"{head} {self.condition(branch.condition)}, {self.inline(branch.body)}"

    def sentences(self, statements) -> list[str]:
        out: list[str] = []
        for s in statements:
            if isinstance(s, ir.If):
                out.extend(self.branch(b, k) for k, b in enumerate(s.branches))
            elif isinstance(s, ir.Loop) and s.within is not None:
                out.append(self.timed_follow(s))
            elif isinstance(s, ir.Loop):
                out.append(f"while {self.condition(s.condition)}, {self.inline(s.body)}")
            elif isinstance(s, (ir.Repeat, ir.Timed)):
                out.append(self.inline([s]))
            elif isinstance(s, ir.Define):
                out.append(f"to {s.name}: {self.inline(s.body)}.")
            elif isinstance(s, ir.WaitWhile):
                out.append(self.wait_while(s))
            else:
                out.append(self.action(s))
        return out


def to_english(statements, lexicon: Lexicon, choose: Choose = _first, blocks: bool = False) -> str:
    """One sentence per line, in the forms the grammar reads; with `blocks`, bodies as indented
    lines under a line ending with a colon."""
    writer = Writer(lexicon, choose)
    return "\n".join(writer.block(statements) if blocks else writer.sentences(statements)) + "\n"
