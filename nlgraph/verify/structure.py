"""Structural checks of an instruction graph (errors): fields, counts, edges, reachability,
tiers, check chains, loops. Every finding points at the sentence that made the instruction."""

from __future__ import annotations

from nlgraph.instruction import InstructionLike
from nlgraph.conditions import shape_problems
from nlgraph.diagnostics import Diagnostic, NO_SPAN, fail
from nlgraph.kinds import Severity
from nlgraph.vocabulary import TIMER_PREFIX, VARIABLES
from nlgraph.verify.cfg import BASIC, CONDITIONAL, TYPES, ProgramGraph, closure
from nlgraph.verify.rules import Findings, run_rules, rule

EQUALITIES = {"less", "greater", "equal", "not_equal", "less_equal", "greater_equal"}
VALUE = (int, float, str)  # a number or a name as JSON gives them (true/false are ints); numbers.Number is 10x slower
HEADERS = {"check", "check_alt"}
MAX_FIELD_REPORTS = 20
MAX_TIER = 64  # the compiler's nesting limit too; it keeps every check below linear in the array
# what a run sends each node (docs/instructions.md): a key the node does not read would be dropped,
# and `"distnce": 10` run as a move with no end
NODE_KEYS = {"movement": ("direction", "distance", "angle", "speed", "then_stop"), "pan": ("direction",),
             "timer": ("time", "inst_count")}
COMPARISON_KEYS = ("param_1", "param_2", "equality", "unit")
PARAMETER_KEYS: dict[str, tuple[str, ...]] = {
    "get": ("count", "node", "get_param"), "set": ("count", "node", "set_param", "value"), "check_fin": ("count",),
    **{str(t): ("count", *COMPARISON_KEYS, "all", "any", "forever") for t in CONDITIONAL}}


def _known(name) -> bool:
    return name in VARIABLES or (isinstance(name, str) and name.startswith(TIMER_PREFIX)
                                 and name[len(TIMER_PREFIX):].isdigit())


def _unknown(name: str) -> str:
    return f"`{name}` is not a variable nlgraph knows ({', '.join(sorted(VARIABLES))}, or timer_N)"


def _comparison(inst_type: str, params: dict, nested: bool) -> list[str]:
    problems = []
    stray = [key for key in params if key not in COMPARISON_KEYS] if nested else []  # (the top level's: _fields)
    if stray:
        problems.append(f"a comparison has no key {stray[0]!r}; it has " + ", ".join(f"`{k}`" for k in COMPARISON_KEYS))
    if not isinstance(params.get("param_1"), str):
        problems.append(f"a {inst_type} instruction needs `parameters.param_1` (a variable name)")
    elif not _known(params["param_1"]):
        problems.append(_unknown(params["param_1"]))
    if "param_2" not in params or not isinstance(params["param_2"], VALUE):
        problems.append(f"a {inst_type} instruction needs `parameters.param_2` (a number or a name)")
    elif isinstance(params["param_2"], str) and not _known(params["param_2"]):
        problems.append(_unknown(params["param_2"]))
    if not isinstance(params.get("equality"), str) or params["equality"] not in EQUALITIES:
        problems.append(f"`parameters.equality` must be one of {', '.join(sorted(EQUALITIES))}")
    return problems


def _fields(index: int, ins: InstructionLike, n: int) -> list[str]:
    """What is wrong with the fields of one instruction (empty when nothing)."""
    problems = []
    inst_type = ins.get("inst_type")
    if not isinstance(inst_type, str) or inst_type not in TYPES:
        return [f"`inst_type` is {inst_type!r}; it must be one of {', '.join(sorted(TYPES))}"]
    tier = ins.get("tier")
    if type(tier) is not int or not 0 <= tier <= MAX_TIER:
        problems.append(f"`tier` must be a whole number from 0 to {MAX_TIER} (docs/limits.md)")
    for key in ("inst_next", "inst_fail_next"):
        value = ins.get(key)
        if type(value) is not int or not -1 <= value < n:
            problems.append(f"`{key}` is {value!r}; it must name an instruction (0…{n - 1}) or be -1 for END")
    params = ins.get("parameters")
    if type(params) is not dict or type(params.get("count")) is not int:
        problems.append("`parameters` must be an object with a whole-number `count`")
        return problems
    unknown = [key for key in params if key not in PARAMETER_KEYS[inst_type]] if inst_type != "run" else []
    if unknown:  # (a run's are the nodes it waits on, checked below)
        problems.append(f"`parameters` has no key {unknown[0]!r}; a {inst_type} instruction's are "
                        + ", ".join(f"`{k}`" for k in PARAMETER_KEYS[inst_type]))
    if inst_type in ("get", "set"):
        for key in ("node", "get_param") if inst_type == "get" else ("node", "set_param"):
            if not isinstance(params.get(key), str):
                problems.append(f"a {inst_type} instruction needs `parameters.{key}` (a name)")
        if inst_type == "set" and not isinstance(params.get("value"), VALUE):
            problems.append("a set instruction needs `parameters.value` (a number or a variable name)")
        elif inst_type == "set" and isinstance(params["value"], str) and not _known(params["value"]):
            problems.append(_unknown(params["value"]))
        name = params.get("get_param" if inst_type == "get" else "set_param")
        if isinstance(name, str) and not _known(name):
            problems.append(_unknown(name))
    if inst_type in CONDITIONAL:
        problems.extend(shape_problems(params, lambda comparison: _comparison(inst_type, comparison,
                                                                               nested=comparison is not params)))
    if inst_type == "run":
        active = 0
        for node, entry in params.items():
            if node == "count":
                continue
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
        for node, keys in NODE_KEYS.items():
            data = ins.get(node)
            unknown = [key for key in data if key not in keys] if isinstance(data, dict) else []
            if unknown:
                problems.append(f"`{node}` has no key {unknown[0]!r}; the {node} node reads "
                                + ", ".join(f"`{k}`" for k in keys))
    if inst_type in BASIC and ins.get("inst_fail_next") != ins.get("inst_next"):
        problems.append("a basic instruction's `inst_fail_next` must copy its `inst_next`")
    if inst_type == "loop_wait" and ins.get("inst_next") != index:
        problems.append(f"a loop_wait waits on itself: its `inst_next` must be {index}")
    return problems


ERROR = Severity.ERROR


@rule("V100", ERROR, "the array is not empty")
def not_empty(graph: ProgramGraph) -> Findings:
    if not graph.instructions:
        yield 0, fail("V100", "the instruction array is empty", NO_SPAN, "a mission needs at least one instruction")


@rule("V102", ERROR, "`inst_count` is unique and equals the position")
def counts_are_positions(graph: ProgramGraph) -> Findings:
    for index, ins in enumerate(graph.instructions):
        if ins.get("inst_count") != index:
            yield index, fail("V102", f"instruction {index} has `inst_count` {ins.get('inst_count')!r}",
                              graph.span(index), f"`inst_count` must be unique and equal to the position, here {index}")


@rule("V101", ERROR, "each instruction has the fields of its `inst_type`, and names only known variables")
def fields_are_complete(graph: ProgramGraph) -> Findings:
    n = len(graph.instructions)
    for index, ins in enumerate(graph.instructions):
        for problem in _fields(index, ins, n):
            yield index, fail("V101", f"instruction {index} ({ins.get('inst_type')}): {problem}", graph.span(index),
                              "see docs/instructions.md for the fields of each instruction type")


@rule("V105", ERROR, "every instruction is reachable from instruction 0")
def all_reachable(graph: ProgramGraph) -> Findings:
    for index in range(len(graph.instructions)):
        if index not in graph.reachable:
            yield index, fail("V105", f"instruction {index} can never run: no path from instruction 0 reaches it",
                              graph.span(index), "remove it, or route an earlier instruction's next to it")


@rule("V106", ERROR, "every reachable instruction can reach END (or a loop marked to run forever)")
def all_can_end(graph: ProgramGraph) -> Findings:
    # what can reach END, or a loop marked to run forever: one backward search each, from them
    can_end = closure(graph.ends, graph.preds)
    forever = [i for i, ins in enumerate(graph.instructions) if ins.get("parameters", {}).get("forever") is True]
    can_run_on = closure(forever, graph.preds)
    for index in sorted(graph.reachable - can_end):
        if index not in can_run_on:
            yield index, fail("V106", f"instruction {index} can never reach the end of the program", graph.span(index),
                              "give every loop a way out; mark a loop meant to run forever with "
                              "`\"forever\": true` in its parameters")
            return  # one report per stuck region is enough


@rule("V107", ERROR, "the program starts at tier 0")
def starts_at_tier_zero(graph: ProgramGraph) -> Findings:
    if graph.tier(0) != 0:
        yield 0, fail("V107", f"the program starts at tier {graph.tier(0)}; instruction 0 must be at tier 0",
                      graph.span(0), "set the first instruction's tier to 0")


@rule("V107", ERROR, "a body is entered one tier deeper, and only by a check's, loop's or check_fin's edge")
def tiers_nest(graph: ProgramGraph) -> Findings:
    tiers, kinds = [ins["tier"] for ins in graph.instructions], graph.kinds
    for index, out in enumerate(graph.succ):
        kind_type, tier = kinds[index], tiers[index]
        for target, kind in out:
            if target < 0 or (kind_type == "loop_wait" and kind == "true"):
                continue
            into_body = (kind == "true" and kind_type in ("check", "check_alt", "loop")) or kind_type == "check_fin"
            if into_body and tiers[target] != tier + 1:
                yield index, fail("V107", f"instruction {index} ({kind_type}) starts a body at tier {tiers[target]}; "
                                  f"a body must be one tier deeper ({tier + 1})", graph.span(index),
                                  f"set the tier of instruction {target} to {tier + 1}")
            elif not into_body and tiers[target] > tier:
                yield index, fail("V107", f"instruction {index} jumps from tier {tier} into tier "
                                  f"{tiers[target]} (instruction {target}) without a check or loop",
                                  graph.span(index), "only a check's or loop's true edge may enter a deeper tier")


@rule("V108", ERROR, "a check_alt/check_fin is reached only by the failed test of a check or check_alt of its tier")
def alternatives_follow_checks(graph: ProgramGraph) -> Findings:
    for index, kind_type in enumerate(graph.kinds):
        if kind_type not in ("check_alt", "check_fin"):
            continue
        feeders = graph.preds[index]
        good = [s for s, kind in feeders if kind == "false" and graph.kind(s) in HEADERS and graph.tier(s) == graph.tier(index)]
        if not good or len(good) != len(feeders):
            yield index, fail("V108", f"instruction {index} ({graph.kind(index)}) must follow the failed test of a "
                              f"check or check_alt of the same tier (tier {graph.tier(index)})", graph.span(index),
                              "an `otherwise` belongs after an `if`, and nothing of the choice after its final `otherwise`")


@rule("V110", ERROR, "only the end of a loop's body jumps backwards, and only to its loop instruction")
def back_edges_reach_loops(graph: ProgramGraph) -> Findings:
    kinds = graph.kinds
    for index, out in enumerate(graph.succ):
        for target, _ in out:
            if 0 <= target <= index and kinds[target] != "loop" and not (
                    target == index and kinds[index] == "loop_wait"):
                yield index, fail("V110", f"instruction {index} jumps back to instruction {target}, which is "
                                  f"not a loop", graph.span(index), "only the end of a loop's body may jump back, "
                                  "and only to its loop instruction")


@rule("V109", ERROR, "every loop has a back edge and an exit, and nothing leaves its body but back to the loop")
def loops_are_closed(graph: ProgramGraph) -> Findings:
    succ = graph.succ
    for index, ins in enumerate(graph.instructions):
        if ins["inst_type"] != "loop":
            continue
        body_start = ins["inst_next"]
        body = set(graph.body(index)) if body_start not in (index, -1) else set()
        # a path back from the body: mostly its own edge; else (a body that leaks) any path at all
        returns = any(t == index for b in body for t, _ in succ[b]) or (
            bool(body) and index in closure([body_start], succ))
        if not returns:
            yield index, fail("V109", f"loop {index} has no back edge: its body never returns to it", graph.span(index),
                              "end the loop's body with a jump back to the loop instruction")
        else:
            leaks = [(b, t) for b in sorted(body) for t, _ in succ[b] if t != index and t not in body]
            if leaks:
                b, t = leaks[0]
                where = "END" if t < 0 else f"instruction {t}"
                yield b, fail("V109", f"instruction {b} leaves the body of loop {index} for {where} "
                              f"instead of returning to the loop", graph.span(b),
                              f"route the end of the loop's body back to instruction {index}")
        if ins["inst_fail_next"] == index:
            yield index, fail("V109", f"loop {index} has no exit: its false edge returns to itself", graph.span(index),
                              "route `inst_fail_next` past the loop")


@rule("V108", ERROR, "no instruction belongs to two branches of a choice, and all branches continue at one instruction")
def branches_rejoin(graph: ProgramGraph) -> Findings:
    instructions, succ = graph.instructions, graph.succ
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
            body = set(graph.body(header, instructions[header]["inst_next"]))
            shared = body & bodies
            if shared:
                yield min(shared), fail("V108", f"instruction {min(shared)} belongs to two branches of the choice "
                                        f"at instruction {index}", graph.span(min(shared)),
                                        "a branch must not jump into another branch of the same choice")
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
            yield index, fail("V108", f"the branches of the choice at instruction {index} do not meet again "
                              f"(they continue at {where})", graph.span(index),
                              "every branch of an if/otherwise choice must continue at the same instruction")


FIELD_RULES = (not_empty, counts_are_positions, fields_are_complete)
GRAPH_RULES = (all_reachable, all_can_end, starts_at_tier_zero, tiers_nest, alternatives_follow_checks,
               back_edges_reach_loops, branches_rejoin, loops_are_closed)


def check_structure(graph: ProgramGraph) -> list[Diagnostic]:
    """The fields first (graph rules on malformed instructions would only repeat them), then the
    graph rules in order."""
    diagnostics = run_rules(FIELD_RULES, graph, by_instruction=True)
    if any(d.code in ("V100", "V101") for d in diagnostics):
        if len(diagnostics) > MAX_FIELD_REPORTS:  # the first ones show the pattern; do not flood
            more = len(diagnostics) - MAX_FIELD_REPORTS
            diagnostics = diagnostics[:MAX_FIELD_REPORTS] + [fail(
                "V101", f"and {more} more problems of the same kind", diagnostics[MAX_FIELD_REPORTS].span,
                "fix the ones above first")]
        return diagnostics
    return diagnostics + run_rules(GRAPH_RULES, graph, by_instruction=False)
