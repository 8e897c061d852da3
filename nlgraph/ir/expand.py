"""Macro expansion (thesis §4.2.2): macro actions and conditions → basic statements; and the
measurements a test of a stored sensor reading needs (`remeasured`), where the text has none.

Macros are English templates in grammars/macros.yaml, compiled by the same front end (and
compiled once per lexicon: the templates are cached in the CompileContext). What one use of a
macro or a mission's phrase expands to is wrapped in a MacroUse, whose span (the sentence that
used it) and name the lowering gives to every instruction made from it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache, cache
from collections.abc import Callable

from nlgraph.data import read_data
from nlgraph.diagnostics import CompileError, Span, fail
from nlgraph.yamlfile import load_trusted, unknown_key
from nlgraph.ir import nodes as ir
from nlgraph.vocabulary import VARIABLES

Frontend = Callable[[str], list[ir.Statement]]
OTHER_SIDE = {"left": "right", "right": "left"}
MAX_DEPTH = 32


@dataclass(frozen=True, slots=True)
class Macro:
    name: str
    body: str | None = None
    navigate: str | None = None  # the step repeated until the camera sees the ball (it finds its own way)
    prelude: str | None = None
    condition: str | None = None
    standalone: str | None = None
    defaults: tuple[tuple[str, str], ...] = ()
    argument: str | None = None
    cases: tuple[tuple[str, Macro], ...] = ()
    description: str = ""
    measured_setpoint: str = ""  # filled in as {unheld} when the setpoint is a quantity, not a number


def _macro(name: str, data: dict) -> Macro:
    keys = (*(k for k in Macro.__dataclass_fields__ if k != "name"), "thesis")  # (the thesis's words, for readers)
    unknown = unknown_key(data, keys)
    if unknown:  # a misspelt key would drop that part of the macro in silence
        key, hint = unknown
        raise CompileError([fail("E223", f"the macro `{name}` in grammars/macros.yaml has no key `{key}`{hint}",
                                 help="its keys are " + ", ".join(f"`{k}`" for k in keys))])
    cases = tuple((str(k), _macro(name, v)) for k, v in (data.get("cases") or {}).items())
    return Macro(name, data.get("body"), data.get("navigate"), data.get("prelude"), data.get("condition"),
                 data.get("standalone"),
                 tuple((str(k), str(v)) for k, v in (data.get("defaults") or {}).items()),
                 data.get("argument"), cases, str(data.get("description", "")).strip(),
                 str(data.get("measured_setpoint", "")))


@lru_cache(maxsize=1)
def load_macros() -> dict[str, Macro]:
    text = read_data("grammars", "macros.yaml")
    return {name: _macro(name, data) for name, data in load_trusted(text)["macros"].items()}


def english(value: ir.Value) -> str:
    """A value written back as words the lexicon reads."""
    if isinstance(value, ir.Var):
        return "the " + value.name.replace("_", " ")
    unit = {"in": " inches", "s": " seconds", "deg": " degrees", "percent": " percent", None: " inches"}[value.unit]
    return f"{value.value:g}{unit}"


@cache
def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls))


def _respan(node, span: Span, macro: str):
    """The node with every span set to `span` and every `macro` field set (recursively): for the
    conditions a macro condition stands for, which live in the user's own check or loop."""
    if isinstance(node, tuple):
        return tuple([_respan(n, span, macro) for n in node])
    kind: type = type(node)
    if not hasattr(kind, "__dataclass_fields__"):
        return node
    values = []
    for name in _field_names(kind):
        value = getattr(node, name)
        if name == "span":
            value = span
        elif name == "macro":
            value = value or macro
        elif isinstance(value, tuple) or hasattr(type(value), "__dataclass_fields__"):
            value = _respan(value, span, macro)
        values.append(value)
    return kind(*values)


def navigates(condition: ir.Condition, body: tuple[ir.Statement, ...], macros: dict[str, Macro] | None = None
              ) -> bool:
    """Whether a loop repeats one macro step that must find its own way: the macro's `navigate`
    step. Repeated until the camera sees the ball, the step follows the wall round corners and
    into openings (and stops when it sees the ball, as the loop then ends); in a loop that tests a
    distance (the thesis's tables) the user's test decides where the following ends, so it is the
    plain step, and so it is for a time (`for 10 seconds, …`)."""
    until_seen = all(isinstance(leaf, ir.BallSeen) for leaf in ir.leaves(condition))
    return until_seen and len(body) == 1 and isinstance(body[0], ir.MacroAction) \
        and bool((macros or load_macros()).get(body[0].name, Macro("")).navigate)


def remeasured(condition: ir.Condition) -> tuple[str, ...]:
    """The stored sensor readings `condition` tests (the left and right distance): a GET must
    bring them up to date, or the test reads an old value or one never read. A wait on one alone
    would never end: "move forward until the right distance is greater than 50 inches" measures
    as it goes."""
    names = [operand.name for leaf in ir.leaves(condition) if isinstance(leaf, ir.Compare)
             for operand in (leaf.left, leaf.right) if isinstance(operand, ir.Var)]
    return tuple(sorted({n for n in names if n in VARIABLES and VARIABLES[n].measurable and not VARIABLES[n].live}))


def measures(statements, name: str) -> bool:
    """Whether any of the (expanded) statements, at any depth, measures the stored value `name`."""
    for s in statements:
        if isinstance(s, ir.Get) and s.var.name == name:
            return True
        if any(measures(part, name) for part in ir.bodies(s)):
            return True
    return False


def _args(macro: Macro, node_args, setpoint: ir.Value | None) -> dict[str, str]:
    args = dict(macro.defaults)
    args.update(dict(node_args))
    if "side" in args:
        args["other_side"] = OTHER_SIDE[args["side"]]
    if setpoint is not None:
        args["setpoint"] = english(setpoint)
    measured = setpoint is None or isinstance(setpoint, ir.Var)  # the default setpoint is the measurement value
    args["unheld"] = macro.measured_setpoint.format(**args) if measured and "setpoint" in args else ""
    return args


def standalone(node: ir.MacroAction, macros: dict[str, Macro] | None = None) -> str | None:
    """The sentence a macro action stands for when it is in no loop ("follow the maze" alone
    repeats until the camera sees the ball), or None when it runs once."""
    macro = (macros or load_macros()).get(node.name)
    if macro is not None and macro.cases:
        chosen = dict(macro.cases).get(dict(node.args).get(macro.argument or "", ""))
        macro = chosen and dataclasses.replace(chosen, defaults=macro.defaults)
    if macro is None or not macro.standalone:
        return None
    return macro.standalone.format(**_args(macro, node.args, node.setpoint))


class _Expander:
    def __init__(self, frontend: Frontend, macros: dict[str, Macro], phrases: dict[str, ir.Define]):
        self.frontend = frontend
        self.macros = macros
        self.phrases = phrases
        self.using: list[str] = []  # the user phrases being expanded, outermost first

    def phrase(self, node: ir.UsePhrase, depth: int, in_loop: bool) -> tuple[ir.Statement, ...]:
        definition = self.phrases[node.name]
        if node.span.start < definition.span.start and not self.using:
            raise CompileError([fail("E232", f"`{node.name}` is used before it is defined (line "
                                     f"{definition.span.line})", node.span,
                                     f"move the definition `To {node.name}: …` above its first use")])
        if node.name in self.using:
            chain = " → ".join(self.using + [node.name])
            raise CompileError([fail("E231", f"the phrase `{node.name}` uses itself ({chain}), so it would never end",
                                     definition.span, "a phrase may use other phrases, but not itself")])
        self.using.append(node.name)
        try:
            body = tuple(self.statements(definition.body, depth + 1, in_loop))
            return (ir.MacroUse(body, node.span, node.macro or node.name),)
        finally:
            self.using.pop()

    def _definition(self, name: str, args: dict[str, str], span: Span) -> Macro:
        macro = self.macros.get(name)
        if macro is None:
            raise CompileError([fail("E220", f"unknown macro `{name}`", span, "define it in grammars/macros.yaml")])
        if macro.cases:
            key = args.get(macro.argument or "", "")
            chosen = dict(macro.cases).get(key)
            if chosen is None:
                known = ", ".join(k for k, _ in macro.cases)
                raise CompileError([fail("E206", f"the `{name}` macro has no case for `{key}`", span,
                                         f"use one of: {known}")])
            return dataclasses.replace(chosen, defaults=macro.defaults)
        return macro

    def _fill(self, template: str, args: dict[str, str]) -> str:
        try:
            return template.format(**args)
        except (KeyError, IndexError) as exc:
            raise CompileError([fail("E221", f"macro template needs argument {exc}", Span(0, 0),
                                     "check the `{…}` names in grammars/macros.yaml")]) from None

    def _compile(self, text: str, span: Span, name: str, depth: int, in_loop: bool) -> tuple[ir.Statement, ...]:
        body = tuple(self.statements(tuple(self.frontend(text)), depth + 1, in_loop))
        return (ir.MacroUse(body, span, name),)

    def action(self, node: ir.MacroAction, depth: int, in_loop: bool, navigating: bool = False
               ) -> tuple[ir.Statement, ...]:
        macro = self._definition(node.name, dict(node.args), node.span)
        args = _args(macro, node.args, node.setpoint)
        name = node.macro or node.name  # a macro inside a macro belongs to the outer one
        if not in_loop and macro.standalone:
            return self._compile(self._fill(macro.standalone, args), node.span, name, depth, in_loop)
        step = macro.navigate if navigating and macro.navigate else macro.body
        return self._compile(self._fill(step or "", args), node.span, name, depth, True)

    def condition(self, condition: ir.Condition, depth: int) -> tuple[tuple[ir.Statement, ...], ir.Condition]:
        if isinstance(condition, (ir.AllOf, ir.AnyOf)):
            prelude: tuple[ir.Statement, ...] = ()
            terms = []
            for term in condition.terms:
                more, expanded = self.condition(term, depth)
                prelude += more
                terms.append(expanded)
            return prelude, dataclasses.replace(condition, terms=tuple(terms))
        if not isinstance(condition, ir.MacroCondition):
            return (), condition
        macro = self._definition(condition.name, dict(condition.args), condition.span)
        args = _args(macro, condition.args, None)
        prelude = ()
        if macro.prelude:
            prelude = self._compile(self._fill(macro.prelude, args), condition.span, condition.name, depth, False)
        wrapped = self.frontend(f"if {self._fill(macro.condition or '', args)}, stop")[0]
        assert isinstance(wrapped, ir.If), "an `if …, stop` sentence is one choice"
        inner = _respan(wrapped.branches[0].condition, condition.span, condition.name)
        prelude_more, inner = self.condition(inner, depth + 1)
        inner = ir.negate(inner) if condition.negated else inner
        return prelude + prelude_more, inner

    def statements(self, statements, depth: int, in_loop: bool) -> list[ir.Statement]:
        if depth > MAX_DEPTH:
            raise CompileError([fail("E222", "macros expand into each other too deeply", Span(0, 0),
                                     "a macro in grammars/macros.yaml uses itself")])
        out: list[ir.Statement] = []
        for node in statements:
            if isinstance(node, ir.Define):
                continue  # runs only where it is used
            if isinstance(node, ir.UsePhrase):
                out.extend(self.phrase(node, depth, in_loop))
            elif isinstance(node, ir.MacroAction):
                out.extend(self.action(node, depth, in_loop))
            elif isinstance(node, ir.If):
                prelude: list[ir.Statement] = list(node.prelude)
                branches = []
                for branch in node.branches:
                    condition = branch.condition
                    if condition is not None:
                        more, condition = self.condition(condition, depth)
                        prelude.extend(more)
                    body = tuple(self.statements(branch.body, depth, in_loop))
                    branches.append(dataclasses.replace(branch, condition=condition, body=body))
                out.append(dataclasses.replace(node, branches=tuple(branches), prelude=tuple(prelude)))
            elif isinstance(node, ir.Loop):
                more, condition = self.condition(node.condition, depth)
                step = node.body[0] if node.body else None
                if isinstance(step, ir.MacroAction) and navigates(node.condition, node.body, self.macros):
                    body = self.action(step, depth, True, navigating=True)
                else:
                    body = tuple(self.statements(node.body, depth, True))
                more += tuple(ir.Get(ir.Var(name, node.span), span=node.span) for name in remeasured(condition)
                              if not measures(body + node.prelude + more, name))
                out.append(dataclasses.replace(node, condition=condition, body=body, prelude=node.prelude + more))
            elif isinstance(node, ir.Timed):
                out.append(dataclasses.replace(node, body=tuple(self.statements(node.body, depth, True))))
            elif isinstance(node, ir.Repeat):
                out.append(dataclasses.replace(node, body=tuple(self.statements(node.body, depth, in_loop))))
            elif isinstance(node, ir.WaitWhile):
                more, condition = self.condition(node.condition, depth)
                more += tuple(ir.Get(ir.Var(name, node.span), span=node.span) for name in remeasured(condition)
                              if not measures(more, name))  # a macro's condition measures its own
                if more:  # a condition that must be re-measured cannot wait on itself: loop instead
                    out.append(ir.Loop(condition, (), more, node.span, node.macro, within=node.within))  # body: the prelude
                else:
                    out.append(dataclasses.replace(node, condition=condition))
            else:
                out.append(node)
        return out


def expand(statements: list[ir.Statement], frontend: Frontend, macros: dict[str, Macro] | None = None) -> list[ir.Statement]:
    """Replace every macro action and condition, and every use of a phrase the mission defines,
    by the statements it stands for."""
    phrases = {s.name: s for s in statements if isinstance(s, ir.Define)}
    expander = _Expander(frontend, macros or load_macros(), phrases)
    for definition in phrases.values():  # a phrase that uses itself is wrong even if unused
        expander.phrase(ir.UsePhrase(definition.name, definition.span), 0, False)
    return _measured_first(expander.statements(tuple(statements), 0, False), set())


def _measured_first(statements, measured: set[str]) -> list[ir.Statement]:
    """A choice that tests a stored sensor value nothing measured before it, in the text's order,
    measures it first ("pan the camera left. if the left distance is greater than 30 inches, …"
    would test a value never read, 0). `measured` collects what the statements so far measure."""
    out: list[ir.Statement] = []
    for s in statements:
        if isinstance(s, ir.Get):
            measured.add(s.var.name)
        elif isinstance(s, ir.If):
            prelude = tuple(_measured_first(s.prelude, measured))
            unread = sorted({n for b in s.branches if b.condition is not None for n in remeasured(b.condition)}
                            - measured)
            measured.update(unread)
            prelude = tuple(ir.Get(ir.Var(n, s.span), span=s.span) for n in unread) + prelude
            branches = tuple(dataclasses.replace(b, body=tuple(_measured_first(b.body, measured))) for b in s.branches)
            s = dataclasses.replace(s, prelude=prelude, branches=branches)
        elif isinstance(s, ir.Loop):
            prelude = tuple(_measured_first(s.prelude, measured))
            s = dataclasses.replace(s, prelude=prelude, body=tuple(_measured_first(s.body, measured)))
        elif isinstance(s, (ir.Repeat, ir.Timed, ir.MacroUse)):
            s = dataclasses.replace(s, body=tuple(_measured_first(s.body, measured)))
        out.append(s)
    return out
