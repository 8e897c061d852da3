"""Structural checks of an instruction graph (errors): fields, counts, edges, reachability,
tiers, check chains, loops. Every finding points at the sentence that made the instruction."""

from __future__ import annotations

from collections import deque
from numbers import Number

from nlgraph.conditions import shape_problems
from nlgraph.diagnostics import Diagnostic, NO_SPAN, fail
from nlgraph.vocabulary import TIMER_PREFIX, VARIABLES
from nlgraph.verify.cfg import BASIC, CONDITIONAL, TYPES, instruction_span, loop_body, scc_ids, successor_lists

EQUALITIES = {"less", "greater", "equal", "not_equal", "less_equal", "greater_equal"}
HEADERS = {"check", "check_alt"}
MAX_FIELD_REPORTS = 20
MAX_TIER = 64  # the compiler's nesting limit too; it keeps every check below linear in the array


def _is_int(value) -> bool:
    return type(value) is int


def _known(name) -> bool:
    return name in VARIABLES or (isinstance(name, str) and name.startswith(TIMER_PREFIX)
                                 and name[len(TIMER_PREFIX):].isdigit())


def _unknown(name: str) -> str:
    return f"`{name}` is not a variable nlgraph knows ({', '.join(sorted(VARIABLES))}, or timer_N)"


def _comparison(inst_type: str, params: dict) -> list[str]:
    problems = []
    if not isinstance(params.get("param_1"), str):
        problems.append(f"a {inst_type} instruction needs `parameters.param_1` (a variable name)")
    elif not _known(params["param_1"]):
        problems.append(_unknown(params["param_1"]))
    if "param_2" not in params or not isinstance(params["param_2"], (Number, str)):
        problems.append(f"a {inst_type} instruction needs `parameters.param_2` (a number or a name)")
    elif isinstance(params["param_2"], str) and not _known(params["param_2"]):
        problems.append(_unknown(params["param_2"]))
    if not isinstance(params.get("equality"), str) or params["equality"] not in EQUALITIES:
        problems.append(f"`parameters.equality` must be one of {', '.join(sorted(EQUALITIES))}")
    return problems


def _fields(index: int, ins: dict, n: int) -> list[str]:
    """What is wrong with the fields of one instruction (empty when nothing)."""
    problems = []
    inst_type = ins.get("inst_type")
    if not isinstance(inst_type, str) or inst_type not in TYPES:
        return [f"`inst_type` is {inst_type!r}; it must be one of {', '.join(sorted(TYPES))}"]
    if not _is_int(ins.get("tier")) or not 0 <= ins["tier"] <= MAX_TIER:
        problems.append(f"`tier` must be a whole number from 0 to {MAX_TIER} (docs/limits.md)")
    for key in ("inst_next", "inst_fail_next"):
        value = ins.get(key)
        if not _is_int(value) or not (value == -1 or 0 <= value < n):
            problems.append(f"`{key}` is {value!r}; it must name an instruction (0…{n - 1}) or be -1 for END")
    params = ins.get("parameters")
    if not isinstance(params, dict) or not _is_int(params.get("count")):
        problems.append("`parameters` must be an object with a whole-number `count`")
        return problems
    if inst_type in ("get", "set"):
        for key in ("node", "get_param") if inst_type == "get" else ("node", "set_param"):
            if not isinstance(params.get(key), str):
                problems.append(f"a {inst_type} instruction needs `parameters.{key}` (a name)")
        if inst_type == "set" and not isinstance(params.get("value"), (Number, str)):
            problems.append("a set instruction needs `parameters.value` (a number or a variable name)")
        elif inst_type == "set" and isinstance(params["value"], str) and not _known(params["value"]):
            problems.append(_unknown(params["value"]))
        name = params.get("get_param" if inst_type == "get" else "set_param")
        if isinstance(name, str) and not _known(name):
            problems.append(_unknown(name))
    if inst_type in CONDITIONAL:
        problems.extend(shape_problems(params, lambda comparison: _comparison(inst_type, comparison)))
    if inst_type == "run":
        tracked = {k: v for k, v in params.items() if k != "count"}
        active = 0
        for node, entry in tracked.items():
            if not isinstance(entry, dict) or entry.get("status") not in ("active", "inactive"):
                problems.append(f"`parameters.{node}` must be {{\"status\": \"active\"|\"inactive\", \"achieved\": false}}")
                continue
            active += entry["status"] == "active"
            if not isinstance(ins.get(node), dict):
                problems.append(f"the run waits on `{node}` but sends it no data (no top-level `{node}` object)")
        if params["count"] != active:
            problems.append(f"`parameters.count` is {params['count']} but {active} parameter(s) are active")
        if not any(isinstance(ins.get(node), dict) for node in ("movement", "pan", "timer")):
            problems.append("a run instruction must send data to a node (`movement`, `pan` or `timer`)")
    if inst_type in BASIC and ins.get("inst_fail_next") != ins.get("inst_next"):
        problems.append("a basic instruction's `inst_fail_next` must copy its `inst_next`")
    if inst_type == "loop_wait" and ins.get("inst_next") != index:
        problems.append(f"a loop_wait waits on itself: its `inst_next` must be {index}")
    return problems


def _closure(starts, adjacency) -> set[int]:
    """Every instruction reachable from `starts` (included) along `adjacency` (successor lists
    for what can be reached, predecessor lists for what can reach them); END is not a node."""
    seen = set(starts)
    queue = deque(starts)
    while queue:
        node = queue.popleft()
        for other, _ in adjacency[node]:
            if other >= 0 and other not in seen:
                seen.add(other)
                queue.append(other)
    return seen


def check_structure(instructions: list[dict], spans, succ=None) -> list[Diagnostic]:
    n = len(instructions)
    def span(i: int):
        return instruction_span(instructions[i], spans[i] if spans else NO_SPAN)
    diagnostics: list[Diagnostic] = []
    if n == 0:
        return [fail("V100", "the instruction array is empty", NO_SPAN, "a mission needs at least one instruction")]
    broken = set()
    for index, ins in enumerate(instructions):
        if ins.get("inst_count") != index:
            diagnostics.append(fail("V102", f"instruction {index} has `inst_count` {ins.get('inst_count')!r}",
                                    span(index), f"`inst_count` must be unique and equal to the position, here {index}"))
        for problem in _fields(index, ins, n):
            broken.add(index)
            diagnostics.append(fail("V101", f"instruction {index} ({ins.get('inst_type')}): {problem}", span(index),
                                    "see docs/instructions.md for the fields of each instruction type"))
    if broken:
        if len(diagnostics) > MAX_FIELD_REPORTS:  # the first ones show the pattern; do not flood
            more = len(diagnostics) - MAX_FIELD_REPORTS
            diagnostics = diagnostics[:MAX_FIELD_REPORTS] + [fail(
                "V101", f"and {more} more problems of the same kind", diagnostics[MAX_FIELD_REPORTS].span,
                "fix the ones above first")]
        return diagnostics  # graph checks on malformed instructions would only repeat these
    succ = succ if succ is not None else successor_lists(instructions)
    preds: list[list[tuple[int, str]]] = [[] for _ in range(n)]
    reaches_end = []
    for source, out in enumerate(succ):
        for target, kind in out:
            if target >= 0:
                preds[target].append((source, kind))
            else:
                reaches_end.append(source)
    forward = _closure([0], succ)
    for index in range(n):
        if index not in forward:
            diagnostics.append(fail("V105", f"instruction {index} can never run: no path from instruction 0 reaches it",
                                    span(index), "remove it, or route an earlier instruction's next to it"))
    # what can reach END, or a loop marked to run forever: one backward search each, from them
    can_end = _closure(reaches_end, preds)
    forever = [i for i, ins in enumerate(instructions) if ins.get("parameters", {}).get("forever") is True]
    can_run_on = _closure(forever, preds)
    for index in sorted(forward - can_end):
        if index not in can_run_on:
            diagnostics.append(fail("V106", f"instruction {index} can never reach the end of the program", span(index),
                                    "give every loop a way out; mark a loop meant to run forever with "
                                    "`\"forever\": true` in its parameters"))
            break  # one report per stuck region is enough
    tier = [ins["tier"] for ins in instructions]
    if tier[0] != 0:
        diagnostics.append(fail("V107", f"the program starts at tier {tier[0]}; instruction 0 must be at tier 0",
                                span(0), "set the first instruction's tier to 0"))
    for index, ins in enumerate(instructions):
        kind_type = ins["inst_type"]
        for target, kind in succ[index]:
            if target < 0 or (kind_type == "loop_wait" and kind == "true"):
                continue
            into_body = (kind == "true" and kind_type in ("check", "check_alt", "loop")) or kind_type == "check_fin"
            if into_body and tier[target] != tier[index] + 1:
                diagnostics.append(fail("V107", f"instruction {index} ({kind_type}) starts a body at tier {tier[target]}; "
                                        f"a body must be one tier deeper ({tier[index] + 1})", span(index),
                                        f"set the tier of instruction {target} to {tier[index] + 1}"))
            elif not into_body and tier[target] > tier[index]:
                diagnostics.append(fail("V107", f"instruction {index} jumps from tier {tier[index]} into tier "
                                        f"{tier[target]} (instruction {target}) without a check or loop",
                                        span(index), "only a check's or loop's true edge may enter a deeper tier"))
    for index, ins in enumerate(instructions):
        if ins["inst_type"] not in ("check_alt", "check_fin"):
            continue
        feeders = preds[index]
        good = [s for s, kind in feeders
                if kind == "false" and instructions[s]["inst_type"] in HEADERS and tier[s] == tier[index]]
        if not good or len(good) != len(feeders):
            diagnostics.append(fail("V108", f"instruction {index} ({ins['inst_type']}) must follow the failed test of a "
                                    f"check or check_alt of the same tier (tier {tier[index]})", span(index),
                                    "an `otherwise` belongs after an `if`, and nothing of the choice after its final `otherwise`"))
    for index in range(n):
        for target, _ in succ[index]:
            if 0 <= target <= index and instructions[target]["inst_type"] != "loop" and not (
                    target == index and instructions[index]["inst_type"] == "loop_wait"):
                diagnostics.append(fail("V110", f"instruction {index} jumps back to instruction {target}, which is "
                                        f"not a loop", span(index), "only the end of a loop's body may jump back, "
                                        "and only to its loop instruction"))
    diagnostics.extend(_check_chains(instructions, succ, span))
    component = scc_ids(succ)
    for index, ins in enumerate(instructions):
        if ins["inst_type"] != "loop":
            continue
        body_start = ins["inst_next"]
        exit_target = ins["inst_fail_next"]
        if body_start in (index, -1) or component[body_start] != component[index]:
            diagnostics.append(fail("V109", f"loop {index} has no back edge: its body never returns to it", span(index),
                                    "end the loop's body with a jump back to the loop instruction"))
        else:
            body = set(loop_body(index, instructions, succ))
            leaks = [(b, t) for b in sorted(body) for t, _ in succ[b] if t != index and t not in body]
            if leaks:
                b, t = leaks[0]
                where = "END" if t < 0 else f"instruction {t}"
                diagnostics.append(fail("V109", f"instruction {b} leaves the body of loop {index} for {where} "
                                        f"instead of returning to the loop", span(b),
                                        f"route the end of the loop's body back to instruction {index}"))
        if exit_target == index:
            diagnostics.append(fail("V109", f"loop {index} has no exit: its false edge returns to itself", span(index),
                                    "route `inst_fail_next` past the loop"))
    return diagnostics


def _check_chains(instructions, succ, span) -> list[Diagnostic]:
    """Every branch of an if / otherwise-if / otherwise choice must rejoin at one instruction."""
    found = []
    for index, ins in enumerate(instructions):
        if ins["inst_type"] != "check":
            continue
        tier = ins["tier"]
        exits: set[int] = set()
        bodies: set[int] = set()
        visited: set[int] = set()
        header = index
        while True:
            kind = instructions[header]["inst_type"]
            body = set(loop_body(header, instructions, succ, instructions[header]["inst_next"]))
            shared = body & bodies
            if shared:
                found.append(fail("V108", f"instruction {min(shared)} belongs to two branches of the choice at "
                                  f"instruction {index}", span(min(shared)),
                                  "a branch must not jump into another branch of the same choice"))
            bodies |= body
            for b in body:
                exits.update(t for t, _ in succ[b] if t not in body and (t < 0 or instructions[t]["tier"] <= tier))
            if kind == "check_fin":
                break
            nxt = instructions[header]["inst_fail_next"]
            visited.add(header)
            if nxt >= 0 and nxt not in visited and instructions[nxt]["inst_type"] in ("check_alt", "check_fin") \
                    and instructions[nxt]["tier"] == tier:
                header = nxt
                continue
            exits.add(nxt)
            break
        if len(exits) > 1:
            where = ", ".join("END" if t < 0 else str(t) for t in sorted(exits))
            found.append(fail("V108", f"the branches of the choice at instruction {index} do not meet again "
                              f"(they continue at {where})", span(index),
                              "every branch of an if/otherwise choice must continue at the same instruction"))
    return found
