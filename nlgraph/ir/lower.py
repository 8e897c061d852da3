"""IR → the thesis's instruction dicts (Chapter 3), routed as in figures 4.4 and 4.5.

Each block is emitted with a list of *exits* — (instruction, edge) pairs still waiting for their
target — which are patched to whatever is emitted next, or to -1 (END) at the end of the program.
"""

from __future__ import annotations

from typing import Any, cast

from nlgraph.diagnostics import Source, Span
from nlgraph.instruction import Instruction
from nlgraph.ir import nodes as ir
from nlgraph.vocabulary import TIMER_PREFIX, owner

DEFAULT_TURN_DEGREES = 90.0
END = -1

Exit = tuple[int, str]  # (inst_count, "next" | "fail" | "both")


def _active() -> dict:
    return {"status": "active", "achieved": False}


class _Lowerer:
    def __init__(self, source: Source | None):
        self.source = source
        self.out: list[dict[str, Any]] = []  # Instructions once every exit is patched
        self.using: tuple[Span, str] | None = None  # the outermost macro use being lowered

    # ---- emission helpers
    def _source(self, node, macro: str | None = None) -> dict | None:
        span: Span = node.span
        if self.using is not None:  # made by a macro or phrase: the sentence that used it
            span, macro = self.using
        if self.source is None:
            data = span.to_json()
        else:
            data = span.to_json(self.source.text)
        macro = macro or getattr(node, "macro", None)
        if macro:
            data["macro"] = macro
        return data

    def _emit(self, tier: int, inst_type: str, parameters: dict, node, extra: dict | None = None,
              macro: str | None = None) -> int:
        index = len(self.out)
        instruction = {"tier": tier, "inst_type": inst_type, "inst_count": index,
                       "inst_next": None, "inst_fail_next": None}
        instruction.update(extra or {})
        instruction["parameters"] = {"count": 0, **parameters}
        instruction["source"] = self._source(node, macro)
        self.out.append(instruction)
        return index

    def _patch(self, exits: list[Exit], target: int) -> None:
        for index, edge in exits:
            if edge in ("next", "both"):
                self.out[index]["inst_next"] = target
            if edge in ("fail", "both"):
                self.out[index]["inst_fail_next"] = target

    def _basic(self, tier: int, inst_type: str, parameters: dict, node, extra: dict | None, incoming: list[Exit]) -> list[Exit]:
        index = self._emit(tier, inst_type, parameters, node, extra)
        self._patch(incoming, index)
        return [(index, "both")]

    # ---- conditions
    @classmethod
    def condition(cls, condition: ir.Condition) -> dict:
        if isinstance(condition, (ir.AllOf, ir.AnyOf)):  # our extension: nlgraph/conditions.py
            kind = "all" if isinstance(condition, ir.AllOf) else "any"
            return {kind: [cls.condition(term) for term in condition.terms]}
        if isinstance(condition, ir.BallSeen):
            return {"param_1": "ball_seen", "param_2": condition.seen, "equality": "equal"}
        assert isinstance(condition, ir.Compare), "macro conditions are expanded before lowering"
        right = condition.right
        params = {"param_1": condition.left.name,
                  "param_2": right.name if isinstance(right, ir.Var) else right.value,
                  "equality": condition.op}
        if isinstance(right, ir.Number) and right.unit:
            params["unit"] = right.unit
        return params

    # ---- statements
    def action(self, node, tier: int, incoming: list[Exit]) -> list[Exit]:
        index = len(self.out)
        if isinstance(node, ir.Get):
            return self._basic(tier, "get", {"node": owner(node.var.name), "get_param": node.var.name}, node, None,
                               incoming)
        if isinstance(node, ir.SetVar):
            value = node.value.name if isinstance(node.value, ir.Var) else node.value.value
            return self._basic(tier, "set", {"node": owner(node.var.name), "set_param": node.var.name, "value": value},
                               node, None, incoming)
        if isinstance(node, ir.Pan):
            return self._basic(tier, "run", {"count": 1, "pan": _active()}, node,
                               {"pan": {"direction": node.direction}}, incoming)
        if isinstance(node, ir.Stop):
            if node.seconds is not None:  # stopped, and kept so for the time
                return self._basic(tier, "run", {"count": 2, "movement": _active(), "timer": _active()}, node,
                                   {"movement": {"direction": "stop"}, "timer": {"inst_count": index, "time": node.seconds}},
                                   incoming)
            return self._basic(tier, "run", {"count": 1, "movement": _active()}, node,
                               {"movement": {"direction": "stop"}}, incoming)
        if isinstance(node, ir.Veer):
            data = {"movement": self._motion("veer_" + node.direction, node)}
            if node.seconds is not None:
                return self._timed(tier, node, data, node.seconds, incoming)
            return self._basic(tier, "run", {}, node, data, incoming)
        if isinstance(node, ir.Wait):
            return self._basic(tier, "run", {"count": 1, "timer": _active()}, node,
                               {"timer": {"inst_count": index, "time": node.seconds}}, incoming)
        if isinstance(node, ir.Move):
            data = {"movement": self._motion(node.direction, node)}
            if node.inches is not None:
                data["movement"]["distance"] = node.inches
                return self._basic(tier, "run", {"count": 1, "movement": _active()}, node, data, incoming)
            if node.seconds is not None:
                return self._timed(tier, node, data, node.seconds, incoming)
            return self._basic(tier, "run", {}, node, data, incoming)
        if isinstance(node, ir.Turn):
            data = {"movement": self._motion(node.direction, node)}
            if node.seconds is not None:
                return self._timed(tier, node, data, node.seconds, incoming)
            if node.continuous:  # turns until a later instruction stops it
                return self._basic(tier, "run", {}, node, data, incoming)
            data["movement"]["angle"] = node.degrees if node.degrees is not None else DEFAULT_TURN_DEGREES
            return self._basic(tier, "run", {"count": 1, "movement": _active()}, node, data, incoming)
        raise TypeError(f"cannot lower {type(node).__name__}")  # the expand stage removed all others

    @staticmethod
    def _motion(direction: str, node) -> dict:
        """Movement node data; a speed given with the motion ("slowly") holds for it alone."""
        data: dict = {"direction": direction}
        if node.speed is not None:
            data["speed"] = node.speed
        return data

    def _timed(self, tier, node, data, seconds, incoming):
        index = len(self.out)
        data["movement"]["then_stop"] = True
        data["timer"] = {"inst_count": index, "time": seconds}
        return self._basic(tier, "run", {"count": 1, "timer": _active()}, node, data, incoming)

    def sequence(self, statements, tier: int, incoming: list[Exit]) -> list[Exit]:
        exits = incoming
        for node in statements:
            if isinstance(node, ir.If):
                exits = self.if_(node, tier, exits)
            elif isinstance(node, ir.Loop):
                exits = self.loop(node, tier, exits)
            elif isinstance(node, ir.Timed):
                exits = self.timed(node, tier, exits)
            elif isinstance(node, ir.MacroUse):
                exits = self.macro_use(node, tier, exits)
            elif isinstance(node, ir.Repeat):  # unrolled: the thesis's instructions have no counter
                for _ in range(node.count):
                    exits = self.sequence(node.body, tier, exits)
            elif isinstance(node, ir.WaitWhile):
                test = self.condition(node.condition)
                if node.within is not None:
                    exits, test = self._within(node, node.within, tier, exits, test)
                index = self._emit(tier, "loop_wait", test, node)
                self._patch(exits, index)
                self.out[index]["inst_next"] = index
                exits = [(index, "fail")]
            else:
                exits = self.action(node, tier, exits)
        return exits

    def if_(self, node: ir.If, tier: int, incoming: list[Exit]) -> list[Exit]:
        exits = self.sequence(node.prelude, tier, incoming)
        block_exits: list[Exit] = []
        for k, branch in enumerate(node.branches):
            if branch.condition is None:
                header = self._emit(tier, "check_fin", {}, branch, macro=node.macro)
                self._patch(exits, header)
                block_exits += self.sequence(branch.body, tier + 1, [(header, "both")])
                exits = []
                break
            header = self._emit(tier, "check" if k == 0 else "check_alt", self.condition(branch.condition), branch,
                                macro=node.macro)
            self._patch(exits, header)
            block_exits += self.sequence(branch.body, tier + 1, [(header, "next")])
            exits = [(header, "fail")]
        return block_exits + exits

    def macro_use(self, node: ir.MacroUse, tier: int, incoming: list[Exit]) -> list[Exit]:
        if self.using is not None:  # a macro inside a macro belongs to the outer one
            return self.sequence(node.body, tier, incoming)
        self.using = (node.span, node.macro or "")
        try:
            return self.sequence(node.body, tier, incoming)
        finally:
            self.using = None

    def timed(self, node: ir.Timed, tier: int, incoming: list[Exit]) -> list[Exit]:
        """A timer started without waiting for it (an inactive run parameter), then a loop while
        that timer runs (the live value `timer_N`, N the starting instruction), then a stop when
        the body moves the rover."""
        exits, running = self._within(node, node.seconds, tier, incoming)
        exits = self.loop(node, tier, exits, running)
        if _moves(node.body):
            exits = self.action(ir.Stop(span=node.span, macro=node.macro), tier, exits)
        return exits

    def _within(self, node, seconds: float, tier: int, incoming: list[Exit], test: dict | None = None
                ) -> tuple[list[Exit], dict]:
        """A timer started without waiting for it, and the test "it has not run out" (and `test`)."""
        start = self._emit(tier, "run", {"timer": {"status": "inactive", "achieved": False}}, node,
                           {"timer": {"inst_count": len(self.out), "time": seconds}})
        self._patch(incoming, start)
        running = {"param_1": f"{TIMER_PREFIX}{start}", "param_2": False, "equality": "equal"}  # not yet expired
        if test is not None:
            running = {"all": [running, *test["all"]] if "all" in test else [running, test]}
        return [(start, "both")], running

    def loop(self, node: ir.Loop | ir.Timed, tier: int, incoming: list[Exit], test: dict | None = None) -> list[Exit]:
        """The prelude (measurements the condition needs) runs before the loop and again at the
        end of every pass, so the back edge always returns to the loop header itself. A loop
        `within` a time starts its timer before the prelude."""
        prelude = getattr(node, "prelude", ())
        if test is None:
            assert isinstance(node, ir.Loop), "a timed loop's test is the timer's"
            test = self.condition(node.condition)
            if node.within is not None:
                incoming, test = self._within(node, node.within, tier, incoming, test)
        exits = self.sequence(prelude, tier, incoming)
        header = self._emit(tier, "loop", test, node)
        self._patch(exits, header)
        body_exits = self.sequence(node.body + prelude, tier + 1, [(header, "next")])
        self._patch(body_exits, header)
        return [(header, "fail")]


def _moves(statements) -> bool:
    """Whether any statement (at any depth) can set the rover moving."""
    for node in statements:
        if isinstance(node, (ir.Move, ir.Turn, ir.Veer)):
            return True
        inner = [s for b in node.branches for s in b.body] if isinstance(node, ir.If) else \
            list(getattr(node, "body", ())) + list(getattr(node, "prelude", ()))
        if inner and _moves(inner):
            return True
    return False


def lower(program: ir.Program, source: Source | None = None) -> list[Instruction]:
    """The instruction array: index = inst_count, -1 = END."""
    lowerer = _Lowerer(source)
    exits = lowerer.sequence(program.statements, 0, [])
    lowerer._patch(exits, END)
    assert all(i["inst_next"] is not None and i["inst_fail_next"] is not None for i in lowerer.out), "unrouted exit"
    return cast(list[Instruction], lowerer.out)
