"""Semantic checks by data flow over the instruction graph: values read before they are measured,
loops that can never end, waits nothing can satisfy, the pan head facing the wrong way, wrong
units, always-true tests, programs that end with the rover moving."""

from __future__ import annotations

from collections import deque

from nlgraph.conditions import comparisons
from nlgraph.diagnostics import NO_SPAN, WARNING, Diagnostic, fail, warn
from nlgraph.vocabulary import DISTANCES, SENSED_DISTANCES, SENSOR_RANGE, has_default, is_live
from nlgraph.verify.cfg import instruction_span, loop_body, successor_lists

TESTS = {"check", "check_alt", "loop", "loop_wait"}


def _words(name: str) -> str:
    return "the " + name.replace("_", " ")


def _vars(ins: dict) -> list[str]:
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


def _effects(ins: dict) -> tuple[str | None, frozenset | None, frozenset | None]:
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
            bounded = movement.get("direction") == "stop" or any(k in movement for k in ("angle", "distance", "then_stop"))
            motion = STOPPED if bounded else MOVING
    return stores, pan, motion


def _flow(instructions, succ, effects):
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
        out_defined = defined[node] | {stores} if stores else defined[node]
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


def check_semantics(instructions: list[dict], spans, succ=None) -> list[Diagnostic]:
    succ = succ if succ is not None else successor_lists(instructions)
    effects = [_effects(ins) for ins in instructions]
    defined, pan, motion = _flow(instructions, succ, effects)
    def span(i: int):
        return instruction_span(instructions[i], spans[i] if spans else NO_SPAN)
    out: list[Diagnostic] = []
    ended_moving = False
    for index, ins in enumerate(instructions):
        if defined[index] is None:
            continue  # unreachable: reported by the structural checks
        kind = ins["inst_type"]
        params = ins["parameters"]
        for name in _vars(ins):
            if not is_live(name) and name not in defined[index] and not has_default(name):
                how = f"get {_words(name)}" if name != "measurement_value" else "set the measurement value to …"
                out.append(warn("V201", f"{_words(name)} may be used before it is measured (on some path nothing "
                                f"stores it first)", span(index), f"add `{how}` before this sentence"))
        if kind == "get" and params["get_param"] in ("left_distance", "right_distance"):
            side = params["get_param"].split("_")[0]
            if side not in pan[index]:
                faces = " or ".join(sorted(pan[index]))
                out.append(warn("V204", f"the pan head faces {faces} on every path here, so this reads the "
                                f"{faces} distance, not the {side} distance", span(index),
                                f"pan the camera {side} before `get the {side} distance`"))
        for comparison in comparisons(params) if kind in TESTS else ():
            first = comparison["param_1"]
            unit = comparison.get("unit")
            second = comparison["param_2"]
            if first == "ball_seen" and not isinstance(second, bool):
                out.append(fail("V205", "`ball_seen` is compared with a number; it is true or false", span(index),
                                "compare `ball_seen` with true or false"))
            elif isinstance(second, bool) and comparison["equality"] not in ("equal", "not_equal"):
                out.append(fail("V205", f"a true/false value cannot be `{comparison['equality']}`", span(index),
                                "compare true/false values with `equal` or `not_equal`"))
            elif first in DISTANCES and unit in ("s", "deg", "percent"):
                shown = {"s": "seconds", "deg": "degrees", "percent": "percent"}[unit]
                out.append(fail("V205", f"{_words(first)} is a distance in inches but is compared with {shown}",
                                span(index), "compare distances with inches, e.g. `less than 30 inches`"))
            elif first == "speed" and unit in ("in", "s", "deg"):
                out.append(fail("V205", "the speed is a percentage but is compared with a distance, time or angle",
                                span(index), "compare the speed with a number from 0 to 100"))
            elif first in SENSED_DISTANCES and isinstance(second, (int, float)) \
                    and not isinstance(second, bool):
                always = _always(comparison["equality"], float(second))
                if always is not None:
                    lo, hi = SENSOR_RANGE
                    out.append(warn("V206", f"this test is always {str(always).lower()}: the sensors read "
                                    f"{lo:g}–{hi:g} inches", span(index),
                                    f"use a distance between {lo:g} and {hi:g} inches"))
        if kind == "loop":
            stored = [v for v in _vars(ins) if not is_live(v)]
            if stored and len(stored) == len(_vars(ins)):
                body = loop_body(index, instructions, succ)
                writes = {instructions[b]["parameters"].get("get_param") or instructions[b]["parameters"].get("set_param")
                          for b in body if instructions[b]["inst_type"] in ("get", "set")}
                if not writes & set(stored):
                    path = " → ".join(str(i) for i in [index, *body, index])
                    names = " or ".join(f"`{_words(v)}`" for v in stored)
                    out.append(Diagnostic(
                        "V202", WARNING, f"this loop's condition can never change: nothing in its body measures {names}",
                        span(index), f"measure it inside the loop, e.g. `…, get {_words(stored[0])}, move forward`",
                        (f"the loop's path: {path}",)))
        if kind == "loop_wait":
            names = _vars(ins)
            if all(not is_live(v) for v in names):
                out.append(warn("V203", f"this wait can never end: {_words(names[0])} is a stored value and "
                                f"nothing measures it while waiting", span(index),
                                "wait on a live reading (the forward distance, the camera) or use a `while` loop "
                                "that measures the value"))
            elif "stopped" in motion[index]:
                out.append(warn("V203", "nothing is moving while this waits, so its condition may never come true",
                                span(index), "start an action before it, e.g. `move forward. when the car is 30 "
                                "inches from the wall, stop`"))
        if not ended_moving and any(t < 0 for t, _ in succ[index]):
            if "moving" in (effects[index][2] or motion[index]):
                ended_moving = True
                out.append(warn("V207", "the program can end with the rover still moving (the message broker "
                                "then stops it)", span(index), "end the mission with `stop`"))
    return out

