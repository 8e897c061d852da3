"""Semantic checks by data flow over the instruction graph: values read before they are measured,
loops that can never end, waits nothing can satisfy, the pan head facing the wrong way, wrong
units, always-true tests, programs that end with the rover moving."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from nlgraph.instruction import InstructionLike, awaited, source_of, stops_by_itself
from nlgraph.conditions import comparisons, compound_kind
from nlgraph.diagnostics import WARNING, Diagnostic, fail, warn
from nlgraph.kinds import Severity
from nlgraph.vocabulary import (DEFAULT_SPEED, DISTANCES, DRIVE_PER_TICK, SENSED_DISTANCES, SENSOR_RANGE, TIMER_PREFIX,
                                has_default, is_live)
from nlgraph.verify.cfg import Edges, ProgramGraph
from nlgraph.verify.dot import describe_instruction
from nlgraph.verify.rules import Findings, rule, run_rules

TESTS = {"check", "check_alt", "loop", "loop_wait"}


def _words(name: str) -> str:
    return "the " + name.replace("_", " ")


def _vars(ins: InstructionLike) -> list[str]:
    params = ins["parameters"]
    names = []
    if ins["inst_type"] in TESTS:
        for comparison in comparisons(params):
            names.append(comparison["param_1"])
            if isinstance(comparison["param_2"], str):
                names.append(comparison["param_2"])
    elif ins["inst_type"] == "set" and isinstance(params.get("value"), str):
        names.append(params["value"])
    return names


MOVING, STOPPED = frozenset({"moving"}), frozenset({"stopped"})


Effects = tuple[str | None, frozenset | None, frozenset | None]  # (variable stored, pan facing, motion)


def _effects(ins: InstructionLike) -> Effects:
    """What one instruction does to the flow facts: (variable it stores, pan facing, motion)."""
    kind = ins["inst_type"]
    params = ins["parameters"]
    stores = params.get("get_param") if kind == "get" else params.get("set_param") if kind == "set" else None
    pan = motion = None
    if kind == "run":
        head = ins.get("pan")
        if isinstance(head, dict) and isinstance(head.get("direction"), str):
            pan = frozenset({head["direction"]})
        movement = ins.get("movement")
        if isinstance(movement, dict):
            bounded = movement.get("direction") == "stop" or stops_by_itself(movement)
            motion = STOPPED if bounded else MOVING
    return stores, pan, motion


def _flow(instructions: Sequence[InstructionLike], succ: Edges, effects: list[Effects]
          ) -> tuple[list[frozenset | None], list[frozenset], list[frozenset]]:
    """Facts at the entry of every instruction: (defined on every path, pan may face, may be moving)."""
    n = len(instructions)
    defined: list[frozenset | None] = [None] * n
    pan: list[frozenset] = [frozenset()] * n
    motion: list[frozenset] = [frozenset()] * n
    defined[0], pan[0], motion[0] = frozenset(), frozenset({"center"}), STOPPED
    queue = deque([0])
    queued = [False] * n
    queued[0] = True
    while queue:
        node = queue.popleft()
        queued[node] = False
        stores, facing, moving = effects[node]
        here = defined[node]
        assert here is not None, "only reached instructions are queued"
        out_defined = here | {stores} if stores else here
        out_pan = facing or pan[node]
        out_motion = moving or motion[node]
        for target, _ in succ[node]:
            if target < 0:
                continue
            changed = False
            old = defined[target]
            new_defined = out_defined if old is None else old & out_defined
            if new_defined != old:
                defined[target] = new_defined
                changed = True
            if not out_pan <= pan[target]:
                pan[target] = pan[target] | out_pan
                changed = True
            if not out_motion <= motion[target]:
                motion[target] = motion[target] | out_motion
                changed = True
            if changed and not queued[target]:
                queued[target] = True
                queue.append(target)
    return defined, pan, motion


def _always(op: str, c: float) -> bool | None:
    lo, hi = SENSOR_RANGE
    results = {"less": (lo < c, hi < c), "greater": (lo > c, hi > c),
               "less_equal": (lo <= c, hi <= c), "greater_equal": (lo >= c, hi >= c)}.get(op)
    if results is None or results[0] != results[1]:
        return None
    return results[0]


@dataclass(frozen=True, slots=True)
class AtOnce:
    """What a motion without an end meets before any time passes, over every path from it."""

    replacing: int | None  # the first other motion some path reaches
    ends: bool  # some path reaches the program's end
    lasts: bool  # some path reaches something that takes time, or the same motion again


def _at_once(graph: ProgramGraph, start: int, around: int | None = None) -> AtOnce:
    """Follow every path from the motion at `start` through GETs, SETs and tests, up to what takes
    time (a RUN that waits, a `loop_wait`, a loop, whose test may hold for a while). Back at the
    head of a loop the motion is in, the next pass follows at once: if every path through it
    replaces the motion ("while C, turn left 90 degrees and move forward"), so does the loop; if
    one lets it go on, the passes that replace it come only once a test has turned, which takes
    time ("while C, if the front distance is less than 20 inches, turn left, otherwise move
    forward"). `around`: the head of the pass being followed (its own next pass lets the motion on)."""
    instructions = graph.instructions
    direction = instructions[start]["movement"].get("direction")
    replacing, ends, lasts = None, False, False
    seen = {start}
    queue = deque(target for target, kind in graph.succ[start if around is None else around]
                  if around is None or kind == "true")  # (from a loop's head: into its body)
    while queue and not (lasts and replacing is not None):  # then V208 is all there is to say
        node = queue.popleft()
        if node < 0:
            ends = True
            continue
        if node == start or node == around:
            lasts = True  # the same motion again, or a pass that left it on
            continue
        if node in seen:
            continue
        seen.add(node)
        ins = instructions[node]
        kind = ins["inst_type"]
        movement = ins.get("movement") if kind == "run" else None
        if isinstance(movement, dict) and movement.get("direction") != direction:
            replacing = node if replacing is None else replacing
        elif kind == "loop" and around is None and node < start and start in graph.body(node):
            next_pass = _at_once(graph, start, around=node)
            lasts = lasts or next_pass.lasts
            if not next_pass.lasts:
                replacing = next_pass.replacing if replacing is None else replacing
                ends = ends or next_pass.ends
        elif isinstance(movement, dict) or kind in ("loop", "loop_wait") or (kind == "run" and awaited(ins["parameters"])):
            lasts = True
        else:
            queue.extend(target for target, _ in graph.succ[node])
    return AtOnce(replacing, ends, lasts)


@dataclass(frozen=True, slots=True)
class Flow:
    """The graph with its data-flow facts at the entry of every instruction."""

    graph: ProgramGraph
    effects: list[Effects]
    defined: list[frozenset | None]  # None: unreachable
    pan: list[frozenset]
    motion: list[frozenset]
    reached: list[tuple[int, InstructionLike]]  # what some path reaches (the structural rules report the rest)
    unended: list[tuple[int, AtOnce]]  # each reached motion without an end, and what it meets at once
    by_kind: dict[str, list[tuple[int, InstructionLike]]]  # `reached` by inst_type: most rules read one or two kinds
    tests: list[tuple[int, dict]]  # (instruction, comparison) for every comparison a reached test makes

    @classmethod
    def of(cls, graph: ProgramGraph) -> Flow:
        effects = [_effects(ins) for ins in graph.instructions]
        defined, pan, motion = _flow(graph.instructions, graph.succ, effects)
        reached = [(i, ins) for i, ins in enumerate(graph.instructions) if defined[i] is not None]
        unended = [(i, _at_once(graph, i)) for i, _ in reached if effects[i][2] is MOVING]
        by_kind: dict[str, list[tuple[int, InstructionLike]]] = {}
        for index, ins in reached:
            by_kind.setdefault(ins["inst_type"], []).append((index, ins))
        tests = [(index, comparison) for index, ins in reached if ins["inst_type"] in TESTS
                 for comparison in comparisons(ins["parameters"])]
        return cls(graph, effects, defined, pan, motion, reached, unended, by_kind, tests)

    def reached_of(self, *kinds: str) -> list[tuple[int, InstructionLike]]:
        """The reached instructions of these kinds, in order."""
        if len(kinds) == 1:
            return self.by_kind.get(kinds[0], [])
        return sorted(item for kind in kinds for item in self.by_kind.get(kind, []))


W, E = Severity.WARNING, Severity.ERROR


@rule("V201", W, "a stored value is read before anything stores it, on some path")
def measured_before_read(flow: Flow) -> Findings:
    for index, ins in flow.reached_of(*TESTS, "set"):  # the kinds that read a value
        stored = flow.defined[index] or frozenset()  # reached: never None
        for name in _vars(ins):
            if not is_live(name) and name not in stored and not has_default(name):
                how = f"get {_words(name)}" if name != "measurement_value" else "set the measurement value to …"
                yield index, warn("V201", f"{_words(name)} may be used before it is measured (on some path nothing "
                                  f"stores it first)", flow.graph.span(index), f"add `{how}` before this sentence")


@rule("V204", W, "a GET of the left/right distance while the pan head faces elsewhere on every path")
def pan_faces_the_side_read(flow: Flow) -> Findings:
    for index, ins in flow.reached_of("get"):
        if ins["parameters"]["get_param"] in ("left_distance", "right_distance"):
            side = ins["parameters"]["get_param"].split("_")[0]
            if side not in flow.pan[index]:
                faces = " or ".join(sorted(flow.pan[index]))
                yield index, warn("V204", f"the pan head faces {faces} on every path here, so this reads the "
                                  f"{faces} distance, not the {side} distance", flow.graph.span(index),
                                  f"pan the camera {side} before `get the {side} distance`")


def _unit_problem(comparison: dict) -> tuple[str, str] | None:
    """(what is wrong, how to fix it) when a comparison mixes kinds of quantity."""
    first, unit, second = comparison["param_1"], comparison.get("unit"), comparison["param_2"]
    if first == "ball_seen" and not isinstance(second, bool):
        return "`ball_seen` is compared with a number; it is true or false", "compare `ball_seen` with true or false"
    if isinstance(second, bool) and comparison["equality"] not in ("equal", "not_equal"):
        return (f"a true/false value cannot be `{comparison['equality']}`",
                "compare true/false values with `equal` or `not_equal`")
    if first in DISTANCES and unit in ("s", "deg", "percent"):
        shown = {"s": "seconds", "deg": "degrees", "percent": "percent"}[unit]
        return (f"{_words(first)} is a distance in inches but is compared with {shown}",
                "compare distances with inches, e.g. `less than 30 inches`")
    if first == "speed" and unit in ("in", "s", "deg"):
        return ("the speed is a percentage but is compared with a distance, time or angle",
                "compare the speed with a number from 0 to 100")
    return None


@rule("V205", E, "a comparison in the wrong unit, or of true/false with an ordering")
def units_match(flow: Flow) -> Findings:
    for index, comparison in flow.tests:
        problem = _unit_problem(comparison)
        if problem:
            yield index, fail("V205", problem[0], flow.graph.span(index), problem[1])


@rule("V206", W, "a test that is always true or always false for the ultrasonic sensors' range")
def tests_can_differ(flow: Flow) -> Findings:
    for index, comparison in flow.tests:
        second = comparison["param_2"]
        if comparison["param_1"] in SENSED_DISTANCES and isinstance(second, (int, float)) \
                and not isinstance(second, bool) and _unit_problem(comparison) is None:
            always = _always(comparison["equality"], float(second))
            if always is not None:
                lo, hi = SENSOR_RANGE
                ins = flow.graph.instructions[index]
                alone = "param_1" in ins["parameters"]  # (not one part of an `and`/`or`)
                effect = _ALWAYS_MEANS.get((ins["inst_type"], always)) if alone else None
                said = effect or f"this test is always {str(always).lower()}"
                yield index, warn("V206", f"{said}: the sensors read {lo:g}–{hi:g} inches", flow.graph.span(index),
                                  f"use a distance between {lo:g} and {hi:g} inches")


# what a test that is always true or always false does, said without its true or false, which an
# `until` turns round (`until the forward distance is less than -5 inches` waits while it is at least -5)
_ALWAYS_MEANS = {("loop_wait", True): "this wait never ends", ("loop_wait", False): "this wait is over at once",
                 ("loop", True): "this loop never ends by its test", ("loop", False): "this loop's body never runs",
                 ("check", True): "this test always passes", ("check", False): "this test never passes",
                 ("check_alt", True): "this test always passes", ("check_alt", False): "this test never passes"}


@rule("V202", W, "a loop's condition reads only stored values that nothing in its body measures")
def loop_conditions_change(flow: Flow) -> Findings:
    instructions = flow.graph.instructions
    for index, ins in flow.reached_of("loop"):
        stored = [v for v in _vars(ins) if not is_live(v)]
        if stored and len(stored) == len(_vars(ins)):
            body = flow.graph.body(index)
            writes = {instructions[b]["parameters"].get("get_param") or instructions[b]["parameters"].get("set_param")
                      for b in body if instructions[b]["inst_type"] in ("get", "set")}
            if not writes & set(stored):
                path = " → ".join(str(i) for i in [index, *body, index])
                names = " or ".join(f"`{_words(v)}`" for v in stored)
                yield index, Diagnostic(
                    "V202", WARNING, f"this loop's condition can never change: nothing in its body measures {names}",
                    flow.graph.span(index), f"measure it inside the loop, e.g. `…, get {_words(stored[0])}, move forward`",
                    (f"the loop's path: {path}",))


@rule("V210", W, "a loop whose condition reads what only motion changes, with the rover stopped and nothing moving in it")
def loops_can_end(flow: Flow) -> Findings:
    instructions = flow.graph.instructions
    for index, ins in flow.reached_of("loop"):
        names = set(_vars(ins))
        # a side's distance too: a pan only points the sensor at that side's wall, which motion alone moves
        if not names or not names <= {"forward_distance", "back_distance", "left_distance", "right_distance", "ball_seen"} \
                or flow.motion[index] != STOPPED:
            continue
        body = [instructions[b] for b in flow.graph.body(index) if instructions[b]["inst_type"] == "run"]
        drives = any(isinstance(b.get("movement"), dict) and b["movement"].get("direction") != "stop" for b in body)
        pans = any(isinstance(b.get("pan"), dict) for b in body)  # what the camera sees turns with the head
        if not drives and not ("ball_seen" in names and pans):
            yield index, warn("V210", "nothing moves while this loop runs: the rover is stopped and its body does not "
                              "drive it, so its condition may never change and the loop never end",
                              flow.graph.span(index), "drive the rover in the loop (`…, turn right 5 degrees`) or "
                              "before it (`move forward. while the forward distance is greater than 20 inches, …`)")


def _from_a_macro(ins: InstructionLike) -> bool:
    return "macro" in source_of(ins)


@rule("V212", W, "a wait in a loop's body, during which the loop's own condition is not tested")
def waits_in_loops(flow: Flow) -> Findings:
    instructions = flow.graph.instructions
    for index, ins in flow.reached_of("loop"):
        if _from_a_macro(ins):
            continue
        for inner in flow.graph.body(index):
            wait = instructions[inner]
            if wait["inst_type"] == "loop_wait" and not _from_a_macro(wait) and not _timed_wait(wait):
                yield inner, warn("V212", "this wait is inside a loop: while it waits, the loop's own condition is "
                                  "not tested, so the loop cannot end until the wait does", flow.graph.span(inner),
                                  "to stop at whichever comes first, test both in one condition, e.g. `move forward "
                                  "until the forward distance is less than 10 inches or the camera sees the ball`")


def _timed_wait(ins: InstructionLike) -> bool:
    """A wait that a timer also ends ("… for 5 seconds or until C": it waits while the timer runs
    and C does not hold), so it cannot outlast its time. A timer only `or`-ed in ends nothing."""
    params = ins["parameters"]
    held = params["all"] if "all" in params else [params]
    return any(isinstance(part, dict) and str(part.get("param_1", "")).startswith(TIMER_PREFIX) for part in held)


@rule("V203", W, "a loop_wait that nothing can end")
def waits_can_end(flow: Flow) -> Findings:
    for index, ins in flow.reached_of("loop_wait"):
        names = _vars(ins)
        if all(not is_live(v) for v in names):
            yield index, warn("V203", f"this wait can never end: {_words(names[0])} is a stored value and "
                              f"nothing measures it while waiting", flow.graph.span(index),
                              "wait on a live reading (the forward distance, the camera) or use a `while` loop "
                              "that measures the value")
        elif "stopped" in flow.motion[index] and not _timed_wait(ins) and not _left_by_its_loop(flow, index, ins):
            yield index, warn("V203", "nothing is moving while this waits, so its condition may never come true",
                              flow.graph.span(index), "start an action before it that goes on while this waits, "
                              "e.g. `move forward. when the car is 30 inches from the wall, stop`, or put the "
                              "condition on the motion before it: `turn left until the camera sees the ball`, "
                              "`follow the left wall until the camera sees the ball`")


def _left_by_its_loop(flow: Flow, index: int, wait: InstructionLike) -> bool:
    """Every way into the wait is the exit of a loop on the very test the wait makes: the loop left
    when that test stopped holding, and the wait waits only while it holds, so it ends at once
    ("follow the maze. stop when you see the ball")."""
    comes_from = [(p, kind) for p, kind in flow.graph.preds[index] if p != index and flow.defined[p] is not None]
    instructions = flow.graph.instructions
    return bool(comes_from) and all(
        kind == "false" and instructions[p]["inst_type"] == "loop"
        and _condition(instructions[p]) == _condition(wait) for p, kind in comes_from)


def _condition(ins: InstructionLike) -> dict:
    return {k: v for k, v in ins["parameters"].items() if k != "count"}


def _said(ins: InstructionLike) -> str:
    return describe_instruction({**ins, "movement": {k: v for k, v in ins["movement"].items() if k != "speed"}})


@rule("V207", W, "the program can end with the rover still moving")
def ends_stopped(flow: Flow) -> Findings:
    for index, at_once in flow.unended:
        if at_once.ends and at_once.replacing is None and not at_once.lasts:
            what = _said(flow.graph.instructions[index])
            yield index, warn("V207", f"`{what}` has no end, and the program ends right after it: the message broker "
                              f"then stops the rover at once, so it does not {what}", flow.graph.span(index),
                              _fix(what))
            return  # one report is enough
    if any(not at_once.lasts for _, at_once in flow.unended):
        return  # V211 says it: the rover never made that motion
    for index in flow.graph.ends:
        if flow.defined[index] is not None and "moving" in (flow.effects[index][2] or flow.motion[index]):
            yield index, warn("V207", "the program can end with the rover still moving (the message broker "
                              "then stops it)", flow.graph.span(index), "end the mission with `stop`")
            return


def _facing(what: str) -> str:
    """The distance an example `until` for the motion `what` should watch: the one it drives toward."""
    return "back distance" if what.startswith("move backward") else "forward distance"


def _fix(what: str) -> str:
    if what.startswith("turn"):  # a turn goes by an angle, and ends on what the camera sees rather than a distance
        return (f"say how far, how long or until when, e.g. `{what} 45 degrees`, `{what} for 2 seconds` or "
                f"`{what} until the camera sees the ball`")
    far = "" if what.startswith("veer") else f"`{what} 10 inches`, "
    return (f"say how far, how long or until when, e.g. {far}`{what} for 2 seconds` or "
            f"`{what} until the {_facing(what)} is less than 20 inches`")


def _macro(ins: InstructionLike) -> str | None:
    """The user's words of the macro this instruction came from (`follow the left wall`), if any."""
    source = source_of(ins)
    return source.get("text") if source.get("macro") else None


def _replaced(flow: Flow, index: int, replacing: int, code: str, severity: Severity, every_path: bool) -> Diagnostic:
    ins = flow.graph.instructions[index]
    what, macro = _said(ins), _macro(ins)
    then = describe_instruction(flow.graph.instructions[replacing])
    line = flow.graph.span(replacing).line
    how = "at once" if every_path else "at once on some paths"
    there = "" if every_path else " there"
    next_pass = replacing < index  # reached back round the loop
    replaces = f"on the loop's next pass `{then}` (line {line}) replaces it {how}" if next_pass \
        else f"`{then}` (line {line}) replaces it {how}"
    if macro:  # the user wrote the macro's words, not its veer: say it in theirs
        return Diagnostic(code, severity, f"`{macro}` steers by `{what}`, which has no end, and {replaces}: the rover "
                          f"does not {macro}{there}", flow.graph.span(index),
                          f"let `{macro}` be the loop's only motion (take `{then}` out of the loop)" if next_pass else
                          f"make `{macro}` the last action of the loop's body, so that it goes on until the loop's "
                          "next pass")
    notes: tuple[str, ...] = ()
    if not next_pass and flow.graph.tier(replacing) == flow.graph.tier(index) > 0 and line == flow.graph.span(index).line:
        notes = (f"a loop's or an `if`'s body runs to the end of its sentence (thesis §4.2.1), so `{then}` "
                 f"is part of it; to {then} after it, start a new sentence: `…, {what}. {then}`",)
    elif not next_pass and flow.graph.tier(replacing) > flow.graph.tier(index) and all(
            flow.graph.instructions[j]["inst_type"] in _TESTS for j in range(index + 1, replacing)):
        notes = (f"an `if` tests its condition once, as soon as it is reached, and that is right after `{what}` "
                 f"began: to {then} when the condition comes true, say `when` or `until`, e.g. `{what} until the "
                 f"{_facing(what)} is less than 10 inches`",)
    return Diagnostic(code, severity, f"`{what}` has no end, and {replaces}: the rover does not {what}{there}",
                      flow.graph.span(index), _fix(what), notes)


_TESTS = frozenset({"check", "check_alt", "check_fin", "get"})  # what runs at once, before an `if`'s body


def _lost(flow: Flow, every_path: bool) -> Iterator[tuple[int, int]]:
    """(motion, the motion replacing it) where a motion is replaced at once on every path (or on
    some paths only), once per use of a macro (its veers left and right are one sentence's)."""
    reported = set()
    for index, at_once in flow.unended:
        if at_once.replacing is None or at_once.lasts == every_path:
            continue
        key = flow.graph.span(index) if _macro(flow.graph.instructions[index]) else index
        if key not in reported:
            reported.add(key)
            yield index, at_once.replacing


@rule("V211", E, "a motion without an end that, on every path, the next motion (or the program's end) replaces before any time passes")
def motions_happen(flow: Flow) -> Findings:
    for index, replacing in _lost(flow, every_path=True):
        yield index, _replaced(flow, index, replacing, "V211", E, every_path=True)


@rule("V208", W, "a motion without an end that the next motion replaces before any time passes, on some paths")
def motions_last(flow: Flow) -> Findings:
    for index, replacing in _lost(flow, every_path=False):
        yield index, _replaced(flow, index, replacing, "V208", W, every_path=False)


def _speeds(graph: ProgramGraph) -> list[frozenset]:
    """The speed settings each instruction may start with, over every path (None: a speed read from
    a variable); before any `set the speed to …`, the movement node's default."""
    n = len(graph.instructions)
    speeds: list[frozenset] = [frozenset()] * n
    speeds[0] = frozenset({DEFAULT_SPEED})
    queue = deque([0])
    while queue:
        node = queue.popleft()
        ins = graph.instructions[node]
        out = speeds[node]
        if ins["inst_type"] == "set" and ins["parameters"]["set_param"] == "speed":
            value = ins["parameters"]["value"]
            out = frozenset({float(value) if isinstance(value, (int, float)) else None})
        for target, _ in graph.succ[node]:
            if target >= 0 and not out <= speeds[target]:
                speeds[target] = speeds[target] | out
                queue.append(target)
    return speeds


@rule("V213", W, "a motion that a speed of 0, set on every path before it, keeps from moving")
def motions_have_speed(flow: Flow) -> Findings:
    if not any(ins["parameters"]["set_param"] == "speed" and ins["parameters"]["value"] == 0
               for _, ins in flow.reached_of("set")):
        return  # (the flow below only for the programs that can stop the rover so)
    speeds = _speeds(flow.graph)
    for index, ins in flow.reached_of("run"):
        movement = ins.get("movement")
        if isinstance(movement, dict) and movement.get("direction") != "stop" and "speed" not in movement \
                and speeds[index] == {0.0}:
            ends = "it waits for ever for a distance or an angle the rover never covers" if awaited(ins["parameters"]) \
                and ("distance" in movement or "angle" in movement) else "the rover stands still"
            yield index, warn("V213", f"the speed is 0 on every path here, so `{_said(ins)}` does not move the "
                              f"rover: {ends}", flow.graph.span(index),
                              "set the speed above 0 before it, e.g. `set the speed to 50`, or give the motion its "
                              "own, e.g. `move forward 2 feet at 30 percent`")


def _moved_since_measured(flow: Flow, name: str) -> list[bool]:
    """Whether, on some path to each instruction, the rover has moved since `name` was last
    measured: a motion (not a stop) after the last GET of it makes it an earlier place's reading."""
    succ, effects, instructions = flow.graph.succ, flow.effects, flow.graph.instructions
    stale: list[bool | None] = [None] * len(effects)  # None: not reached yet
    stale[0] = False
    queue = deque([0])
    while queue:  # (each instruction is queued at most twice: reached, then found stale)
        node = queue.popleft()
        stores, _, motion = effects[node]  # (a GET or a SET stores: only a GET measures a held reading)
        moves = motion is MOVING or (motion is STOPPED and instructions[node]["movement"].get("direction") != "stop")
        out = (bool(stale[node]) and stores != name) or moves
        for target, _ in succ[node]:
            if target >= 0 and (stale[target] is None or (out and not stale[target])):
                stale[target] = out
                queue.append(target)
    return [bool(fact) for fact in stale]


_HELD_READINGS = frozenset(name for name in SENSED_DISTANCES if not is_live(name))  # what only a GET measures


@rule("V214", W, "a SET that copies a distance measured before the rover last moved, on some path")
def set_copies_a_reading_of_here(flow: Flow) -> Findings:
    sets = [(index, ins) for index, ins in flow.reached_of("set") if ins["parameters"].get("value") in _HELD_READINGS]
    if not sets:
        return  # (the flow below only for the programs that copy a reading)
    stale = {name: _moved_since_measured(flow, name) for name in {ins["parameters"]["value"] for _, ins in sets}}
    for index, ins in sets:
        name = ins["parameters"]["value"]
        if stale[name][index] and name in (flow.defined[index] or ()):
            yield index, warn("V214", f"on some path here the rover has moved since {_words(name)} was last "
                              f"measured, so this copies that earlier reading, not {_words(name)} here",
                              flow.graph.span(index), f"measure it here first: `get {_words(name)}` before this "
                              "sentence")


@rule("V209", W, "a wait for a sensed distance to equal a number, which the rover can pass between two pings")
def waits_for_equal(flow: Flow) -> Findings:
    for index, ins in flow.reached_of("loop_wait"):
        for comparison in comparisons(ins["parameters"]):
            if comparison["equality"] == "not_equal" and comparison["param_1"] in SENSED_DISTANCES \
                    and isinstance(comparison["param_2"], (int, float)) and not isinstance(comparison["param_2"], bool):
                yield index, warn(
                    "V209", f"this waits for {_words(comparison['param_1'])} to be {comparison['param_2']:g} in, within "
                    f"the half inch `equal` allows, but the sonar reads every 60 ms and the rover covers up to "
                    f"{DRIVE_PER_TICK:g} in between readings, so it can pass {comparison['param_2']:g} in unseen and drive on",
                    flow.graph.span(index), f"wait for `less than {comparison['param_2']:g} inches` (or `greater than`) "
                    "instead")
                break


# how a straight drive changes what each end sensor reads: nearer ahead, farther behind
_TREND = {"forward": {"forward_distance": -1, "back_distance": 1}, "backward": {"forward_distance": 1, "back_distance": -1}}
_DRIVES = {"forward": "forward", "veer_left": "forward", "veer_right": "forward", "backward": "backward"}


def _drive_into(flow: Flow, index: int) -> str | None:
    """`forward` or `backward` when every way into instruction `index` (but its own wait) is the
    start of a straight drive with no end of its own: the rover drives on that way as it begins."""
    drives = set()
    for source, _ in flow.graph.preds[index]:
        if source == index:
            continue
        movement = flow.graph.instructions[source].get("movement")
        if flow.graph.instructions[source]["inst_type"] != "run" or not isinstance(movement, dict) \
                or movement.get("direction") not in _DRIVES or stops_by_itself(movement):
            return None
        drives.add(_DRIVES[movement["direction"]])
    return drives.pop() if len(drives) == 1 else None


@rule("V215", W, "a wait, right after a drive starts, for an end sensor's distance to change the way that drive does not change it")
def waits_the_drive_can_end(flow: Flow) -> Findings:
    for index, ins in flow.reached_of("loop_wait"):
        params = ins["parameters"]
        if compound_kind(params) is not None or _timed_wait(ins):
            continue  # (a condition with several parts can end by another)
        name, op, bound = params.get("param_1"), params.get("equality"), params.get("param_2")
        drive = _drive_into(flow, index) if name in _TREND["forward"] and op in ("less", "less_equal", "greater",
                                                                                 "greater_equal") else None
        if drive is None or not isinstance(bound, (int, float)) or isinstance(bound, bool):
            continue
        trend = _TREND[drive][name]
        if (trend > 0) == op.startswith("greater"):  # it waits while the distance is past the bound the drive leaves
            change, sensor = ("grows", "farther") if trend > 0 else ("shrinks", "nearer")
            wanted, chance = ("fall", "something coming into") if trend > 0 else ("rise", "what it hears leaving")
            other = "forward" if name == "back_distance" else "back"
            yield index, warn("V215", f"driving {drive}, {_words(name)} only {change} (what it measures gets "
                              f"{sensor}), so this wait for it to {wanted} to {bound:g} in ends at once, or by "
                              f"chance ({chance} the sensor's cone)",
                              flow.graph.span(index), f"wait on the {other} distance, or drive the other way: "
                              f"`move {'backward' if drive == 'forward' else 'forward'} until {_words(name)} is "
                              f"{'less' if trend > 0 else 'greater'} than {bound:g} inches`")


SEMANTIC_RULES = (measured_before_read, pan_faces_the_side_read, units_match, tests_can_differ,
                  loop_conditions_change, loops_can_end, waits_in_loops, waits_can_end, ends_stopped, motions_happen,
                  motions_last, motions_have_speed, waits_for_equal, set_copies_a_reading_of_here,
                  waits_the_drive_can_end)


def check_semantics(graph: ProgramGraph) -> list[Diagnostic]:
    """Every semantic finding, sorted by instruction (run only on a structurally sound graph)."""
    return run_rules(SEMANTIC_RULES, Flow.of(graph), by_instruction=True)
