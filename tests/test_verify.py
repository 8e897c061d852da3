"""The verifier: every corpus mission verifies; each check has a graph that fails it; mutations
of valid graphs are caught."""

import copy

import pytest
from hypothesis import given, settings, strategies as st

from nlgraph.compiler import compile_mission
from nlgraph.verify import verify_instructions
from nlgraph.verify.cfg import END, build_cfg

from conftest import CORPUS


def codes(instructions):
    return [d.code for d in verify_instructions(instructions)]


def errors(instructions):
    return [d.code for d in verify_instructions(instructions) if d.severity == "error"]


def program(text):
    result = compile_mission(text)
    assert result.ok
    return result.instructions


def run(i, nxt, tier=0, **node):
    node = node or {"movement": {"direction": "forward"}}
    return {"tier": tier, "inst_type": "run", "inst_count": i, "inst_next": nxt, "inst_fail_next": nxt,
            "parameters": {"count": 0}, **node}


def test_graph_keeps_true_and_false_edges_apart():
    out = program("if the forward distance is less than 30 inches, stop")
    graph = build_cfg(out)
    assert END in graph and sorted(d["kind"] for _, _, d in graph.out_edges(0, data=True)) == ["false", "true"]
    same = build_cfg([{**out[0], "inst_next": -1, "inst_fail_next": -1}])
    assert same.number_of_edges(0, END) == 2  # a check whose both edges hit END keeps both


@pytest.mark.parametrize("mission", CORPUS, ids=lambda p: p.stem)
def test_corpus_verifies_without_errors(mission):
    assert errors(program(mission.read_text(encoding="utf-8"))) == []


def test_fields(): assert "V101" in codes([{"tier": 0, "inst_type": "jump", "inst_count": 0, "inst_next": -1,
                                            "inst_fail_next": -1, "parameters": {"count": 0}}])


@pytest.mark.parametrize("node", [{"movement": {"direction": "forward", "distnce": 10}},
                                  {"pan": {"direction": "left", "angle": 45}}, {"timer": {"inst_count": 0, "tme": 2}}])
def test_a_key_a_node_does_not_read_is_an_error(node):
    """Dropped, `"distnce": 10` ran as a move with no end (only V207 said anything, about its end)."""
    (finding,) = [d for d in verify_instructions([run(0, -1, **node)]) if d.severity == "error"]
    assert finding.code == "V101" and "has no key" in finding.message


@pytest.mark.parametrize(("params", "words"), [
    ({"count": 0, "param_1": "forward_distance", "param_2": 20, "equality": "greater", "forevr": True},
     "`parameters` has no key 'forevr'"),  # a loop meant to run for ever would end when its test fails
    ({"count": 0, "any": [{"param_1": "forward_distance", "param_2": 20, "equality": "greater", "unti": "in"},
                          {"param_1": "ball_seen", "param_2": False, "equality": "equal"}]},
     "a comparison has no key 'unti'")])
def test_a_parameter_the_verifier_does_not_know_is_an_error(params, words):
    loop = {"tier": 0, "inst_type": "loop", "inst_count": 0, "inst_next": 1, "inst_fail_next": -1, "parameters": params}
    (finding,) = [d for d in verify_instructions([loop, run(1, 0, tier=1)]) if d.severity == "error"]
    assert finding.code == "V101" and words in finding.message


def test_count_must_equal_position():
    assert "V102" in codes([{**run(0, -1), "inst_count": 3}])


def test_next_must_name_an_instruction():
    assert "V101" in codes([run(0, 7)])


def test_unreachable():
    assert "V105" in codes([run(0, -1), run(1, -1)])


def test_cannot_reach_end():
    assert "V106" in codes([run(0, 1), run(1, 0)])


def test_forever_is_allowed_when_said():
    looping = [run(0, 1), {**run(1, 0), "parameters": {"count": 0, "forever": True}}]
    assert "V106" not in codes(looping)


def test_body_must_be_one_tier_deeper():
    out = program("if the forward distance is less than 30 inches, stop")
    out[1]["tier"] = 0
    assert "V107" in codes(out)


def test_check_fin_must_follow_a_check():
    out = program("if the forward distance is less than 30 inches, stop\notherwise, turn left")
    out[0], out[2] = out[2], out[0]  # put check_fin before its check
    for i, ins in enumerate(out):
        ins["inst_count"] = i
    assert "V108" in errors(out) or "V107" in errors(out)


def test_check_alt_only_after_check():
    bad = [{"tier": 0, "inst_type": "check_alt", "inst_count": 0, "inst_next": 1, "inst_fail_next": -1,
            "parameters": {"count": 0, "param_1": "forward_distance", "param_2": 30, "equality": "less"}},
           run(1, -1, tier=1)]
    assert "V108" in codes(bad)


def test_loop_needs_a_back_edge():
    out = program("while the forward distance is greater than 30 inches, move forward\nstop")
    out[1]["inst_next"] = out[1]["inst_fail_next"] = 2
    assert "V109" in codes(out) or "V107" in codes(out)


def test_loop_wait_waits_on_itself():
    out = program("move forward\nwhen the car is 30 inches from the wall, stop")
    out[1]["inst_next"] = 2
    assert "V101" in codes(out)


def test_read_before_measured():
    """Measured on one path only; a choice that nothing measured for before measures first."""
    assert "V201" in codes(program("if the camera sees the ball, get the right distance\n"
                                   "if the right distance is greater than 30 inches, stop"))
    first = program("if the right distance is greater than 30 inches, stop")
    assert first[0]["inst_type"] == "get" and "V201" not in codes(first)
    assert "V201" not in codes(program("pan the camera right\nget the right distance\n"
                                       "if the right distance is greater than 30 inches, stop"))


def test_loop_condition_that_never_changes_shows_the_path():
    diagnostics = verify_instructions(program("set the measurement value to 10 inches\n"
                                              "while the measurement value is less than 40 units, move forward"))
    finding = next(d for d in diagnostics if d.code == "V202")
    assert finding.notes == ("the loop's path: 1 → 2 → 1",)
    assert "V202" not in codes(program("pan the camera left\nget the left distance\nwhile the left distance is less "
                                       "than 40 units, get the left distance, move forward"))
    # a sensor's stored reading is measured before every test when the body does not measure it
    assert "V202" not in codes(program("pan the camera left\nwhile the left distance is less than 40 units, "
                                       "move forward"))


@pytest.mark.parametrize("mission, warned", [
    ("while the camera can not see the ball, stop", True),
    ("while the forward distance is greater than 20 inches, pan the camera left", True),
    ("while the camera can not see the ball, pan the camera left", False),  # the head turns what it sees
    ("while the camera can not see the ball, turn right 5 degrees", False),
    ("move forward. while the forward distance is greater than 20 inches, pan the camera left", False),
    ("while the forward distance is greater than 20 inches, move forward", False),
    ("turn left when you can", True),  # the can_turn wait pans and measures, and the wall to the left stays put
    ("move forward. turn left when you can", False),
    ("pan the camera left. get the left distance. while the left distance is less than 40 units, get the left "
     "distance, move forward", False),
])
def test_a_loop_that_nothing_moves_in(mission, warned):
    assert ("V210" in codes(program(mission))) == warned


@pytest.mark.parametrize("mission, warned_lines", [
    ("set the speed to 0\nmove forward 2 feet\nturn left\nmove forward for 2 seconds", [2, 3, 4]),
    ("move forward\nwhen the front distance is less than 20 inches, set the speed to 0", []),  # halts a motion
    ("set the speed to 0\nmove forward 2 feet at 30 percent", []),  # its own speed
    ("set the speed to 0\nset the speed to 40\nmove forward 2 feet", []),
    ("set the speed to 0\nif the forward distance is more than 30 inches, set the speed to 40\nmove forward 2 feet", []),
    ("set the speed to 0\nrepeat 2 times, move forward 1 foot, set the speed to 30", [2]),  # only the first pass: warned
])
def test_a_motion_the_speed_set_to_0_keeps_from_moving(mission, warned_lines):
    """`set the speed to 0. move forward 2 feet` ran to the time limit with the rover standing still."""
    found = [d for d in verify_instructions(program(mission)) if d.code == "V213"]
    assert [d.span.line for d in found] == warned_lines
    assert all("set the speed to 50" in d.help for d in found)


@pytest.mark.parametrize("mission, warned_lines", [
    ("pan the camera left\nget the left distance\nset the measurement value to the left distance", []),
    ("pan the camera left\nget the left distance\nmove forward 2 feet\nset the measurement value to the left distance",
     [4]),
    ("pan the camera left\nget the left distance\nturn left\nget the left distance\n"
     "set the measurement value to the left distance", []),  # measured afresh after the turn
    ("pan the camera left\nget the left distance\nstop\nset the measurement value to the left distance", []),
    ("pan the camera left\nget the left distance\nif the forward distance is less than 20 inches, turn left\n"
     "set the measurement value to the left distance", [4]),  # on the path that turned
    # table 6.9's: the loop measured, then drove on; the stop after it moved nothing new, the drive did
    ("pan the camera left\nget the left distance\nwhile the left distance is greater than 30 inches, get the left "
     "distance, move forward\nstop\nset the measurement value to the left distance", [5]),
])
def test_a_set_that_copies_a_reading_taken_before_the_rover_moved(mission, warned_lines):
    """Table 6.9 in corridors 25 % narrower set its wall-following distance from the reading its
    loop took as the wall resumed, the cone catching the wall's end at a slant 25 in off, not from
    the 17 in the rover stopped at: it drifted 11 in off the corridor's middle and a pivot stopped."""
    found = [d for d in verify_instructions(program(mission)) if d.code == "V214"]
    assert [d.span.line for d in found] == warned_lines
    assert all("`get the left distance` before this sentence" in d.help for d in found)


def test_wait_with_nothing_moving():
    assert "V203" in codes(program("when the car is 30 inches from the wall, stop"))
    assert "V203" not in codes(program("move forward\nwhen the car is 30 inches from the wall, stop"))


@pytest.mark.parametrize("mission, warned", [
    ("follow the maze. stop when you see the ball", False),  # the loop ran until it saw the ball
    ("while the camera can not see the ball, turn right 5 degrees\nwhen the camera sees the ball, stop", False),
    ("while the camera can not see the ball, follow the maze. when the forward distance is less than 5 inches, stop",
     True),  # another condition
    # a follow with no end of its own goes on until the `when`: no wait at rest
    ("follow the maze. when the forward distance is less than 5 inches, stop", False),
    ("while the forward distance is greater than 20 inches, move forward 1 foot\n"
     "when the camera sees the ball, stop", True),
])
def test_a_wait_for_what_the_loop_before_it_ran_until_holds_at_once(mission, warned):
    """A loop's exit is where its condition stopped holding; a wait right there for that very
    condition ends at once, so V203's "may never come true" would be false."""
    assert ("V203" in codes(program(mission))) is warned


@pytest.mark.parametrize("mission, warned", [
    ("move forward until the back distance is less than 10 inches", "the back distance only grows"),
    ("veer right until the back distance is at most 10 inches", "the back distance only grows"),
    ("move backward until the forward distance is less than 10 inches", "the forward distance only grows"),
    ("move forward until the forward distance is greater than 40 inches", "the forward distance only shrinks"),
    ("move forward\nwhen the back distance is less than 10 inches, stop", "the back distance only grows"),
    # the drive makes the wait come true: nothing to say
    ("move forward until the forward distance is less than 10 inches", None),
    ("move backward until the back distance is less than 10 inches", None),
    ("move backward until the forward distance is greater than 40 inches", None),
    # another part of the condition, a time, or a turn can end it
    ("move forward until the back distance is less than 10 inches or the camera sees the ball", None),
    ("move forward for 5 seconds or until the back distance is less than 10 inches", None),
    ("turn left\nmove forward 10 inches\nwhen the back distance is less than 10 inches, stop", None),
])
def test_a_wait_for_an_end_sensor_the_drive_moves_the_other_way(mission, warned):
    found = [d for d in verify_instructions(program(mission)) if d.code == "V215"]
    assert [warned in d.message for d in found] == ([True] if warned else [])
    assert all("ends at once, or by chance" in d.message and "drive the other way" in d.help for d in found)


def test_get_while_pan_faces_elsewhere():
    assert "V204" in codes(program("pan the camera right\nget the left distance\nstop"))
    assert "V204" not in codes(program("pan the camera left\nget the left distance\nstop"))
    # a wait measures first and again as it waits: two reads of one sentence, one warning
    assert codes(program("move forward until the left distance is more than 30 inches")).count("V204") == 1


def test_wrong_unit():
    assert "V205" in errors(program("if the forward distance is less than 5 degrees, stop"))


def test_always_false():
    assert "V206" in codes(program("while the forward distance is greater than 500 inches, move forward\nstop"))


@pytest.mark.parametrize("text,said", [
    ("while the forward distance is greater than 500 inches, move forward\nstop", "this loop's body never runs"),
    # an `until` waits while its condition does not hold: the message says what happens, not "always true"
    ("move forward until the forward distance is less than -5 inches\nstop", "this wait never ends"),
    ("if the forward distance is greater than -10 inches, stop", "this test always passes"),
    ("if the forward distance is less than 500 inches or the camera sees the ball, stop", "this test is always true"),
])
def test_an_always_test_says_what_it_does(text, said):
    found = [d.message for d in verify_instructions(program(text)) if d.code == "V206"]
    assert found and found[0].startswith(said + ":"), found


def test_ends_moving():
    assert "V207" in codes(program("move forward. wait 2 seconds"))
    assert "V207" not in codes(program("move forward for 2 seconds"))


def test_a_motion_the_program_ends_at_once_says_the_rover_does_not_make_it():
    # the thesis's RUN example ("The car should move forward") stays a program; the warning says what it does
    found = verify_instructions(program("the car should move forward"))
    assert [(d.code, d.severity) for d in found] == [("V207", "warning")]
    assert "the program ends right after it: the message broker then stops the rover at once, so it does not " \
           "move forward" in found[0].message


@pytest.mark.parametrize("text", ["move forward. turn left. stop", "move forward then back. stop",
                                  "move forward. get the left distance. stop",
                                  "move forward. if the left distance is greater than 30 inches, turn left. stop",
                                  "while the forward distance is greater than 20 inches, move forward, turn left 10 "
                                  "degrees. stop"])
def test_motion_replaced_at_once(text):
    # the rover would not move at all, on every path: an error, the program does not run
    found = [d for d in verify_instructions(program(text)) if d.code == "V211"]
    assert found and found[0].severity == "error"
    assert "replaces it at once: the rover does not move forward" in found[0].message


def test_motion_replaced_at_once_on_some_paths_is_a_warning():
    text = "move forward. if the left distance is greater than 30 inches, wait 2 seconds. turn left"
    found = [(d.code, d.severity, d.message) for d in verify_instructions(program(text)) if d.code in ("V208", "V211")]
    assert found == [("V208", "warning", "`move forward` has no end, and `turn left 90°` (line 1) replaces it at once "
                      "on some paths: the rover does not move forward there")]


def test_waiting_for_a_distance_to_equal_a_number_can_miss_it():
    assert "V209" in codes(program("move forward until the forward distance equals 10 inches"))
    assert "V209" not in codes(program("move forward until the forward distance is less than 10 inches"))


def test_motion_replaced_inside_the_sentence_of_a_loop_says_where_the_body_ends():
    found = [d for d in verify_instructions(program("while the forward distance is greater than 20 inches, move "
                                                    "forward, then stop")) if d.code == "V211"]
    assert found and "runs to the end of its sentence" in found[0].notes[0]


@pytest.mark.parametrize("text, noted", [
    ("move forward. if you see the ball, stop", True),  # meant `when`: the `if` tests once, at once
    ("keep moving forward. if there is a wall ahead, turn right", True),
    ("move forward. if the left distance is greater than 30 inches, wait 2 seconds. turn left", False),
    ("if the forward distance is less than 20 inches, move forward, turn left", False),  # its own note
])
def test_a_motion_an_if_replaces_at_once_says_the_if_tests_once(text, noted):
    found = [d for d in verify_instructions(program(text)) if d.code in ("V208", "V211")]
    assert found and any("tests its condition once" in note for note in found[0].notes) == noted


@pytest.mark.parametrize("text", ["move forward. pan the camera left. stop", "move forward. wait 2 seconds. stop",
                                  "move forward. move forward 10 inches. stop",
                                  "move forward\nwhen the car is 30 inches from the wall, stop",
                                  "while the forward distance is greater than 20 inches, move forward\nstop"])
def test_motion_that_lasts(text):
    assert "V208" not in codes(program(text))


# ---- mutations of valid graphs are caught
VALID = [program(p.read_text(encoding="utf-8")) for p in CORPUS if "6_" in p.name]


def mutate(instructions, choice, a, b):
    out = copy.deepcopy(instructions)
    n = len(out)
    i, j = a % n, b % n
    if choice == "redirect":
        key = "inst_fail_next" if out[i]["inst_type"] in ("check", "check_alt", "loop") else "inst_next"
        old = out[i][key]
        out[i][key] = j if j != old else (j + 1) % n
        if out[i]["inst_type"] in ("get", "set", "run", "check_fin"):
            out[i]["inst_fail_next"] = out[i]["inst_next"]
        return out, old != out[i][key]
    if choice == "tier":
        out[i]["tier"] += 1 + b % 2
        return out, True
    if choice == "delete":
        del out[i]
        return out, True
    if choice == "fin_before_alt":
        alts = [k for k, ins in enumerate(out) if ins["inst_type"] == "check_alt"]
        if not alts:
            return out, False
        out[alts[a % len(alts)]]["inst_type"] = "check_fin"
        out[alts[a % len(alts)]]["parameters"] = {"count": 0}
        out[alts[a % len(alts)]]["inst_fail_next"] = out[alts[a % len(alts)]]["inst_next"]
        return out, True
    raise AssertionError(choice)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(range(len(VALID))), st.sampled_from(["redirect", "tier", "delete", "fin_before_alt"]),
       st.integers(0, 1000), st.integers(0, 1000))
def test_single_mutations_are_caught(which, choice, a, b):
    mutated, changed = mutate(VALID[which], choice, a, b)
    if not changed or mutated == VALID[which]:
        return
    baseline = {(d.code, d.message) for d in verify_instructions(VALID[which])}
    assert not any(d.severity == "error" for d in verify_instructions(VALID[which]))
    new_errors = [d for d in verify_instructions(mutated) if d.severity == "error" and (d.code, d.message) not in baseline]
    assert new_errors, (choice, a, b)


json_values = st.recursive(st.none() | st.booleans() | st.integers(-3, 30) | st.floats(allow_nan=False) |
                           st.sampled_from(["run", "check", "loop", "get", "set", "check_fin", "check_alt",
                                            "loop_wait", "left_distance", "less", "active", "movement"]),
                           lambda inner: st.lists(inner, max_size=3) | st.dictionaries(
                               st.sampled_from(["tier", "inst_type", "inst_count", "inst_next", "inst_fail_next",
                                                "parameters", "count", "movement", "pan", "timer", "param_1",
                                                "param_2", "equality", "status", "source", "line", "column"]),
                               inner, max_size=6), max_leaves=20)


@settings(max_examples=300, deadline=None)
@given(st.lists(json_values, min_size=1, max_size=6))
def test_any_json_array_is_verified_without_raising(elements):
    import json

    from nlgraph.diagnostics import Source
    from nlgraph.verify.cfg import parse_instruction_json

    text = json.dumps(elements)
    instructions, diagnostics = parse_instruction_json(text, Source("i.json", text))
    if instructions is not None:
        verify_instructions(instructions)


# --- the rules are registered, documented, and read graph facts networkx agrees with ---

def _documented_rules():
    """(code, severity) of every row of docs/verify.md's check tables."""
    import re
    from conftest import ROOT
    rows = {}
    section = None
    for line in (ROOT / "docs" / "verify.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("## "):
            section = "error" if "Structural" in line else "semantic" if "Semantic" in line else None
        match = re.match(r"\| (V\d{3}) \|(?: (error|warning) \|)?", line)
        if match and section:
            rows[match.group(1)] = match.group(2) or "error"
    return rows


def test_every_rule_is_documented_with_its_severity_and_every_documented_check_is_a_rule():
    from nlgraph.verify import RULES
    registered = {rule.code: str(rule.severity) for rule in RULES}
    assert len({rule.check for rule in RULES}) == len(RULES)
    assert _documented_rules() == registered


edges_of = st.integers(min_value=2, max_value=14).flatmap(lambda n: st.lists(
    st.tuples(st.integers(-1, n - 1), st.integers(-1, n - 1), st.booleans()), min_size=n, max_size=n))


@settings(max_examples=150, deadline=None)
@given(edges_of)
def test_reachability_and_loops_that_return_match_networkx(spec):
    """The lists give networkx's reachability and END edges, and V109 says a loop has no back
    edge exactly when its body's first instruction lies outside the loop's strongly connected
    component (nothing from it leads back)."""
    import networkx as nx
    from nlgraph.verify.cfg import ProgramGraph
    from nlgraph.verify.structure import loops_are_closed
    instructions = [{"tier": 0, "inst_type": "loop" if conditional else "run", "inst_count": i, "inst_next": a,
                     "inst_fail_next": b if conditional else a, "parameters": {"count": 0}}
                    for i, (a, b, conditional) in enumerate(spec)]
    graph = ProgramGraph(instructions)
    reference = build_cfg(instructions)
    assert graph.reachable == ({0} | nx.descendants(reference, 0)) - {END}
    assert sorted(graph.ends) == sorted(reference.predecessors(END))
    reference.remove_node(END)
    component = {node: k for k, members in enumerate(nx.strongly_connected_components(reference)) for node in members}
    unreturned = sorted(index for index, (a, _, conditional) in enumerate(spec)
                        if conditional and (a in (index, -1) or component[a] != component[index]))
    found = sorted(index for index, d in loops_are_closed.check(graph) if "has no back edge" in d.message)
    assert found == unreturned


def test_a_wait_in_a_loop_says_the_loop_is_not_tested_meanwhile():
    """`while the front distance is more than 10 inches, move forward and when you see the ball
    stop` waits for the ball inside the loop: the rover drives on past 10 in (V212 says so); a wait
    outside a loop, or inside a macro's steps, is quiet."""
    assert "V212" in codes(program("while the front distance is more than 10 inches, move forward and when you see "
                                   "the ball stop"))
    assert "V212" not in codes(program("move forward until the forward distance is less than 10 inches"))
    assert "V212" not in codes(program("while the camera can not see the orange ball, follow the maze"))


def test_a_source_that_is_not_an_object_does_not_break_the_wait_in_a_loop_rule():
    """An array edited by hand may give `source` any JSON value (the fuzzing campaign found a
    loop whose source was a number): the rules read it as no source, never raise."""
    instructions = program("while the front distance is more than 10 inches, move forward and when you see the ball stop")
    for odd in (3.5, True, "text", None, [1]):
        edited = [{**ins, "source": odd} for ins in instructions]
        assert "V212" in codes(edited)


def test_a_wait_a_timer_also_ends_can_end_while_nothing_moves():
    """`wait 5 seconds or until the camera sees the ball` waits while its timer runs and the ball is
    unseen: the timer ends it, so V203 says nothing; a timer only `or`-ed into the test ends nothing."""
    instructions = program("wait 5 seconds or until the camera sees the ball")
    assert "V203" not in codes(instructions)
    edited = [{**ins, "parameters": {"count": 0, "any": ins["parameters"]["all"]}} if ins["inst_type"] == "loop_wait"
              else ins for ins in instructions]
    assert "V203" in codes(edited)
